//! Model folders as the command line reads them: the network, and the leg its card names.

use std::path::Path;

use anyhow::{Context, Result, bail};
use ftcpg_nn::Network;
use ftcpg_robot::Leg;

use crate::export::{CARD_FILE, NNEF_FILE};

pub fn load_network(dir: &Path) -> Result<Network> {
    let path = dir.join(NNEF_FILE);
    let bytes = std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
    Network::from_nnef(&bytes).with_context(|| format!("bad model {}", path.display()))
}

/// The leg a model folder's card says it was trained for (none for a card without one).
fn trained_leg(dir: &Path) -> Result<Option<Leg>> {
    let path = dir.join(CARD_FILE);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(None);
    };
    let card: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("bad card {}", path.display()))?;
    match card.get("leg").and_then(|l| l.as_str()) {
        None => Ok(None),
        Some(code) => code
            .parse::<Leg>()
            .map(Some)
            .map_err(|e| anyhow::anyhow!("bad leg in {}: {e}", path.display())),
    }
}

/// Whether π^f (and the discriminator) serve `leg` through the sagittal mirror: a model
/// trained for FL serves FL directly and FR mirrored, and no other leg.
pub fn serves_mirrored(
    fault_dir: &Path,
    discriminator_dir: Option<&Path>,
    leg: Leg,
) -> Result<bool> {
    let Some(trained) = trained_leg(fault_dir)? else {
        return Ok(false);
    };
    if let Some(d) = discriminator_dir
        && let Some(other) = trained_leg(d)?
        && other != trained
    {
        bail!(
            "{} is trained for {trained} but {} for {other}",
            fault_dir.display(),
            d.display()
        );
    }
    if leg == trained {
        Ok(false)
    } else if leg == trained.mirror() {
        Ok(true)
    } else {
        bail!(
            "{} is trained for {trained}: it serves {trained} and, mirrored, {} — not {leg}",
            fault_dir.display(),
            trained.mirror()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(card: Option<&str>) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        if let Some(text) = card {
            std::fs::write(dir.path().join(CARD_FILE), text).unwrap();
        }
        dir
    }

    #[test]
    fn a_model_serves_its_leg_and_mirrored_the_other_side() {
        let fl = folder(Some(r#"{"leg": "FL"}"#));
        assert!(!serves_mirrored(fl.path(), None, Leg::FrontLeft).unwrap());
        assert!(serves_mirrored(fl.path(), None, Leg::FrontRight).unwrap());
        let err = serves_mirrored(fl.path(), None, Leg::HindLeft)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("trained for FL") && err.contains("not HL"),
            "{err}"
        );

        let hr = folder(Some(r#"{"leg": "HR"}"#));
        let err = serves_mirrored(fl.path(), Some(hr.path()), Leg::FrontLeft)
            .unwrap_err()
            .to_string();
        assert!(err.contains("HR"), "{err}");
        // A folder without a card (or a card without a leg) is taken as it is asked.
        let bare = folder(None);
        assert!(!serves_mirrored(bare.path(), Some(fl.path()), Leg::HindLeft).unwrap());
        let bad = folder(Some(r#"{"leg": "XX"}"#));
        assert!(serves_mirrored(bad.path(), None, Leg::FrontLeft).is_err());
        let corrupt = folder(Some("{"));
        assert!(serves_mirrored(corrupt.path(), None, Leg::FrontLeft).is_err());
    }
}
