//! Model folders as the command line reads them: the network, the leg its card names, and
//! the evaluations recorded on it.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use ftcpg_nn::Network;
use ftcpg_robot::Leg;
use ftcpg_schema::files::{CARD_FILE, NNEF_FILE, write_atomic};
use ftcpg_schema::{Evaluation, ModelCard};

pub fn load_network(dir: &Path) -> Result<Network> {
    let path = dir.join(NNEF_FILE);
    let bytes = std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
    Network::from_nnef(&bytes).with_context(|| format!("bad model {}", path.display()))
}

/// A model folder's card, or none if it has no card.
fn read_card(dir: &Path) -> Result<Option<ModelCard>> {
    let path = dir.join(CARD_FILE);
    let bytes = match std::fs::read(&path) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    let card =
        ModelCard::from_json(&bytes).with_context(|| format!("bad card {}", path.display()))?;
    Ok(Some(card))
}

/// The leg a model folder's card says it was trained for (none without a card or a leg).
fn trained_leg(dir: &Path) -> Result<Option<Leg>> {
    Ok(read_card(dir)?.and_then(|card| card.leg))
}

/// Adds `evaluation` to the card's, replacing one of the same command; returns the card's
/// path.
pub fn record_evaluation(dir: &Path, evaluation: Evaluation) -> Result<PathBuf> {
    let path = dir.join(CARD_FILE);
    let mut card = read_card(dir)?.with_context(|| format!("{} is missing", path.display()))?;
    card.record_evaluation(evaluation);
    write_atomic(&path, card.to_json().as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}

/// Whether π^f and the discriminator serve `leg` through the sagittal mirror: models trained
/// for FL serve FL directly and FR mirrored, and no other leg. The leg comes from whichever
/// card names one; two that disagree are refused.
pub fn serves_mirrored(
    fault_dir: &Path,
    discriminator_dir: Option<&Path>,
    leg: Leg,
) -> Result<bool> {
    let fault = trained_leg(fault_dir)?;
    let discriminator = discriminator_dir.map(trained_leg).transpose()?.flatten();
    let trained = match (fault, discriminator) {
        (Some(f), Some(d)) if f != d => bail!(
            "the fault policy is trained for {f} and the discriminator for {d} ({}, {})",
            fault_dir.display(),
            discriminator_dir.map_or_else(String::new, |d| d.display().to_string())
        ),
        (Some(l), _) | (None, Some(l)) => l,
        (None, None) => return Ok(false),
    };
    if leg == trained {
        Ok(false)
    } else if leg == trained.mirror() {
        Ok(true)
    } else {
        bail!(
            "the models are trained for {trained}: they serve {trained} and, mirrored, {} — \
             not {leg} ({})",
            trained.mirror(),
            fault_dir.display()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A card of a fault policy for `leg` (or of none), as `ftcpg export` writes one.
    fn card(leg: Option<&str>) -> String {
        let leg = leg.map_or("null".to_owned(), |l| format!("\"{l}\""));
        format!(
            r#"{{"name": "m", "kind": "fault", "leg": {leg}, "input_dim": 106, "output_dim": 24}}"#
        )
    }

    fn folder(card: Option<&str>) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        if let Some(text) = card {
            std::fs::write(dir.path().join(CARD_FILE), text).unwrap();
        }
        dir
    }

    #[test]
    fn a_model_serves_its_leg_and_mirrored_the_other_side() {
        let fl = folder(Some(&card(Some("FL"))));
        assert!(!serves_mirrored(fl.path(), None, Leg::FrontLeft).unwrap());
        assert!(serves_mirrored(fl.path(), None, Leg::FrontRight).unwrap());
        let err = serves_mirrored(fl.path(), None, Leg::HindLeft)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("trained for FL") && err.contains("not HL"),
            "{err}"
        );

        let hr = folder(Some(&card(Some("HR"))));
        let err = serves_mirrored(fl.path(), Some(hr.path()), Leg::FrontLeft)
            .unwrap_err()
            .to_string();
        assert!(err.contains("HR"), "{err}");
        // The leg comes from whichever card names one; with none, the models serve as asked.
        let bare = folder(None);
        assert!(serves_mirrored(bare.path(), Some(fl.path()), Leg::FrontRight).unwrap());
        assert!(serves_mirrored(bare.path(), Some(fl.path()), Leg::HindLeft).is_err());
        assert!(!serves_mirrored(bare.path(), None, Leg::HindLeft).unwrap());
        let legless = folder(Some(&card(None)));
        assert!(!serves_mirrored(legless.path(), Some(bare.path()), Leg::HindLeft).unwrap());
        let bad = folder(Some(&card(Some("XX"))));
        let err = serves_mirrored(bad.path(), None, Leg::FrontLeft).unwrap_err();
        assert!(format!("{err:#}").contains("XX"), "{err:#}");
        let corrupt = folder(Some("{"));
        assert!(serves_mirrored(corrupt.path(), None, Leg::FrontLeft).is_err());
        let not_a_card = folder(Some(r#"{"leg": "FL"}"#));
        let err = serves_mirrored(not_a_card.path(), None, Leg::FrontLeft).unwrap_err();
        assert!(format!("{err:#}").contains("missing field"), "{err:#}");
    }

    #[test]
    fn an_evaluation_replaces_the_one_with_its_command_and_keeps_the_rest() {
        let shipped = |name: &str| {
            let path = format!(
                "{}/../../models/{name}/{CARD_FILE}",
                env!("CARGO_MANIFEST_DIR")
            );
            ModelCard::from_json(&std::fs::read(path).unwrap()).unwrap()
        };
        let evaluation = shipped("fault_HR").evaluations[0].clone();
        let entry = |command: &str, seed: u64| {
            let mut e = evaluation.clone();
            e.command = command.into();
            e.report.seed = seed;
            e
        };
        let dir = folder(Some(&card(Some("HR"))));
        record_evaluation(dir.path(), entry("a", 1)).unwrap();
        record_evaluation(dir.path(), entry("b", 2)).unwrap();
        record_evaluation(dir.path(), entry("a", 3)).unwrap();
        let card = read_card(dir.path()).unwrap().unwrap();
        assert_eq!(card.leg, Some(Leg::HindRight));
        let kept: Vec<_> = card
            .evaluations
            .iter()
            .map(|e| (e.command.as_str(), e.report.seed))
            .collect();
        assert_eq!(kept, [("b", 2), ("a", 3)]);

        let bare = folder(None);
        let err = record_evaluation(bare.path(), entry("a", 1)).unwrap_err();
        assert!(err.to_string().contains("missing"), "{err}");
        let corrupt = folder(Some("{"));
        assert!(record_evaluation(corrupt.path(), entry("a", 1)).is_err());
        let text = std::fs::read_to_string(corrupt.path().join(CARD_FILE)).unwrap();
        assert_eq!(text, "{", "a corrupt card is left as it was");
    }
}
