//! The models bundled into the playground: π^h, and π^f with the discriminator for the FL leg.

use ftcpg_control::{DISCRIMINATOR_HISTORY, check_shape};
use ftcpg_env::layout::{FAULT_ACTION_DIM, FAULT_OBS_DIM, HEALTHY_ACTION_DIM, HEALTHY_OBS_DIM};
use ftcpg_nn::Network;

/// `models/healthy/`, the shipped π^h.
const HEALTHY_NNEF: &[u8] = include_bytes!("../../../models/healthy/policy.nnef.tar");
const HEALTHY_CARD: &str = include_str!("../../../models/healthy/card.json");
/// `models/fault_FL/` and `models/discriminator_FL/`: π^f and the discriminator for the FL leg.
const FAULT_FL_NNEF: &[u8] = include_bytes!("../../../models/fault_FL/policy.nnef.tar");
const DISCRIMINATOR_FL_NNEF: &[u8] =
    include_bytes!("../../../models/discriminator_FL/policy.nnef.tar");

/// Loaded networks, each checked for its shape; `None` where a model is missing or broken.
#[derive(Clone, Debug, Default)]
pub struct Models {
    pub healthy: Option<Network>,
    /// π^f for faults of the front-left leg.
    pub fault_fl: Option<Network>,
    /// The FL leg-state discriminator (10 × s^h → 3 × 3 logits).
    pub discriminator_fl: Option<Network>,
    /// One line per model that could not be loaded.
    pub problems: Vec<String>,
    /// The healthy model's card figures, for the UI.
    pub healthy_summary: Option<String>,
}

fn load(
    bytes: &[u8],
    role: &'static str,
    inputs: usize,
    outputs: usize,
    problems: &mut Vec<String>,
) -> Option<Network> {
    let loaded = Network::from_nnef(bytes)
        .map_err(|e| e.to_string())
        .and_then(|n| {
            check_shape(&n, role, inputs, outputs)
                .map(|()| n)
                .map_err(|e| e.to_string())
        });
    loaded
        .map_err(|e| problems.push(format!("{role}: {e}")))
        .ok()
}

impl Models {
    pub fn bundled() -> Self {
        let mut problems = Vec::new();
        let healthy = load(
            HEALTHY_NNEF,
            "healthy policy",
            HEALTHY_OBS_DIM,
            HEALTHY_ACTION_DIM,
            &mut problems,
        );
        let fault_fl = load(
            FAULT_FL_NNEF,
            "FL fault policy",
            FAULT_OBS_DIM,
            FAULT_ACTION_DIM,
            &mut problems,
        );
        let discriminator_fl = load(
            DISCRIMINATOR_FL_NNEF,
            "FL discriminator",
            DISCRIMINATOR_HISTORY * HEALTHY_OBS_DIM,
            9,
            &mut problems,
        );
        Models {
            healthy_summary: healthy.as_ref().and_then(|_| card_summary(HEALTHY_CARD)),
            healthy,
            fault_fl,
            discriminator_fl,
            problems,
        }
    }

    /// No models: the playground with only the open-loop CPG.
    pub fn none() -> Self {
        Models::default()
    }

    /// Whether FT-CPG for the FL leg can run (π^h, π^f and the discriminator are all here).
    pub fn has_ft_cpg(&self) -> bool {
        self.healthy.is_some() && self.fault_fl.is_some() && self.discriminator_fl.is_some()
    }
}

/// "iteration N, M samples, RMSE avg X" from a model card, if it has those figures.
fn card_summary(card: &str) -> Option<String> {
    let v: serde_json::Value = serde_json::from_str(card).ok()?;
    let training = v.get("training")?;
    let mut text = format!(
        "{} iterations, {:.1} M samples, {:.0} min",
        training.get("iterations")?.as_u64()?,
        training.get("samples")?.as_f64()? / 1e6,
        training.get("wall_seconds")?.as_f64()? / 60.0
    );
    let first_evaluation = v
        .get("evaluations")
        .and_then(serde_json::Value::as_array)
        .and_then(|list| list.first());
    if let Some(total) = first_evaluation.and_then(|e| e.pointer("/report/total")) {
        let survival = total
            .get("survival_pct")
            .and_then(serde_json::Value::as_f64);
        let rmse = total.get("rmse_avg").and_then(serde_json::Value::as_f64);
        if let (Some(s), Some(r)) = (survival, rmse) {
            text += &format!("; eval: survival {s:.0} %, RMSE avg {r:.3}");
        }
    }
    Some(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bundled_model_loads() {
        let models = Models::bundled();
        assert!(models.problems.is_empty(), "{:?}", models.problems);
        assert!(models.has_ft_cpg());
    }

    #[test]
    fn the_bundled_card_summary_carries_the_eval_figures() {
        let summary = card_summary(HEALTHY_CARD).expect("the shipped card has training figures");
        assert!(summary.contains("eval: survival"), "{summary}");
    }
}
