//! Model folders as an evaluation reads them: the network, the leg its card names (and so
//! which legs its models serve, mirrored or not), and the evaluations recorded on its card.

use std::path::{Path, PathBuf};

use ftcpg_nn::Network;
use ftcpg_robot::Leg;
use ftcpg_schema::files::{CARD_FILE, NNEF_FILE, write_atomic};
use ftcpg_schema::{Evaluation, ModelCard};

/// A model folder that cannot be used as asked.
#[derive(Debug, thiserror::Error)]
pub enum ModelDirError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    #[error("cannot write {path}: {source}")]
    Write {
        path: String,
        source: std::io::Error,
    },
    #[error("bad model {path}: {reason}")]
    BadModel { path: String, reason: String },
    #[error("bad card {path}: {source}")]
    BadCard {
        path: String,
        source: serde_json::Error,
    },
    #[error("{path} is missing")]
    MissingCard { path: String },
    #[error(
        "the fault policy is trained for {fault} and the discriminator for {discriminator} ({fault_dir}, {discriminator_dir})"
    )]
    LegsDiffer {
        fault: Leg,
        discriminator: Leg,
        fault_dir: String,
        discriminator_dir: String,
    },
    #[error("the models are trained for {trained}: they serve {trained} and, mirrored, {mirror} — not {leg} ({dir})", mirror = trained.mirror())]
    NotServed { trained: Leg, leg: Leg, dir: String },
}

fn shown(path: &Path) -> String {
    path.display().to_string()
}

pub fn load_network(dir: &Path) -> Result<Network, ModelDirError> {
    let path = dir.join(NNEF_FILE);
    let bytes = std::fs::read(&path).map_err(|source| ModelDirError::Read {
        path: shown(&path),
        source,
    })?;
    Network::from_nnef(&bytes).map_err(|e| ModelDirError::BadModel {
        path: shown(&path),
        reason: e.to_string(),
    })
}

/// A model folder's card, or none if it has no card.
pub fn read_card(dir: &Path) -> Result<Option<ModelCard>, ModelDirError> {
    let path = dir.join(CARD_FILE);
    let bytes = match std::fs::read(&path) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => {
            return Err(ModelDirError::Read {
                path: shown(&path),
                source,
            });
        }
    };
    ModelCard::from_json(&bytes)
        .map(Some)
        .map_err(|source| ModelDirError::BadCard {
            path: shown(&path),
            source,
        })
}

/// The action scale of a joint-position baseline, from the training config on its card.
pub fn joint_action_scale(dir: &Path) -> Result<f32, ModelDirError> {
    let path = dir.join(CARD_FILE);
    let bad = |reason: String| ModelDirError::BadModel {
        path: shown(&path),
        reason,
    };
    let card = read_card(dir)?.ok_or_else(|| ModelDirError::MissingCard { path: shown(&path) })?;
    let env = card
        .config
        .as_ref()
        .and_then(|c| c.get("env"))
        .ok_or_else(|| bad("the card keeps no training config, so no action scale".into()))?;
    let env: ftcpg_env::EnvConfig =
        serde_json::from_value(env.clone()).map_err(|e| bad(format!("its env config: {e}")))?;
    match env.action {
        ftcpg_env::ActionSpace::JointTargets { scale } => Ok(scale),
        ftcpg_env::ActionSpace::Cpg => Err(bad(format!(
            "a {} model, trained to drive the CPG, not the joints",
            card.kind
        ))),
    }
}

/// The leg a model folder's card says it was trained for (none without a card or a leg).
fn trained_leg(dir: &Path) -> Result<Option<Leg>, ModelDirError> {
    Ok(read_card(dir)?.and_then(|card| card.leg))
}

/// Adds `evaluation` to the card's, replacing one of the same command; returns the card's
/// path.
pub fn record_evaluation(dir: &Path, evaluation: Evaluation) -> Result<PathBuf, ModelDirError> {
    let path = dir.join(CARD_FILE);
    let mut card =
        read_card(dir)?.ok_or_else(|| ModelDirError::MissingCard { path: shown(&path) })?;
    card.record_evaluation(evaluation);
    write_atomic(&path, card.to_json().as_bytes()).map_err(|source| ModelDirError::Write {
        path: shown(&path),
        source,
    })?;
    Ok(path)
}

/// Whether π^f and the discriminator serve `leg` through the sagittal mirror: models trained
/// for FL serve FL directly and FR mirrored, and no other leg. The leg comes from whichever
/// card names one; two that disagree are refused.
pub fn serves_mirrored(
    fault_dir: &Path,
    discriminator_dir: Option<&Path>,
    leg: Leg,
) -> Result<bool, ModelDirError> {
    let fault = trained_leg(fault_dir)?;
    let discriminator = discriminator_dir.map(trained_leg).transpose()?.flatten();
    let trained = match (fault, discriminator) {
        (Some(f), Some(d)) if f != d => {
            return Err(ModelDirError::LegsDiffer {
                fault: f,
                discriminator: d,
                fault_dir: shown(fault_dir),
                discriminator_dir: discriminator_dir.map_or_else(String::new, shown),
            });
        }
        (Some(l), _) | (None, Some(l)) => l,
        (None, None) => return Ok(false),
    };
    if leg == trained {
        Ok(false)
    } else if leg == trained.mirror() {
        Ok(true)
    } else {
        Err(ModelDirError::NotServed {
            trained,
            leg,
            dir: shown(fault_dir),
        })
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
        assert!(err.to_string().contains("XX"), "{err}");
        let corrupt = folder(Some("{"));
        assert!(serves_mirrored(corrupt.path(), None, Leg::FrontLeft).is_err());
        let not_a_card = folder(Some(r#"{"leg": "FL"}"#));
        let err = serves_mirrored(not_a_card.path(), None, Leg::FrontLeft).unwrap_err();
        assert!(err.to_string().contains("missing field"), "{err}");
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
