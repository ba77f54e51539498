//! The models bundled into the playground: whatever `models/` held when it was built.

use ftcpg_control::check_shape;
use ftcpg_env::layout::{HEALTHY_ACTION_DIM, HEALTHY_OBS_DIM};
use ftcpg_nn::Network;

/// `models/healthy/policy.nnef.tar`, the shipped π^h.
const HEALTHY_NNEF: &[u8] = include_bytes!("../../../models/healthy/policy.nnef.tar");
const HEALTHY_CARD: &str = include_str!("../../../models/healthy/card.json");

/// Loaded networks, each checked for its shape; `None` where a model is missing or broken.
#[derive(Clone, Debug, Default)]
pub struct Models {
    pub healthy: Option<Network>,
    /// One line per model that could not be loaded.
    pub problems: Vec<String>,
    /// The healthy model's card figures, for the UI.
    pub healthy_summary: Option<String>,
}

impl Models {
    pub fn bundled() -> Self {
        let mut models = Models::default();
        match Network::from_nnef(HEALTHY_NNEF)
            .map_err(|e| e.to_string())
            .and_then(|n| {
                check_shape(&n, "healthy policy", HEALTHY_OBS_DIM, HEALTHY_ACTION_DIM)
                    .map(|()| n)
                    .map_err(|e| e.to_string())
            }) {
            Ok(net) => {
                models.healthy = Some(net);
                models.healthy_summary = card_summary(HEALTHY_CARD);
            }
            Err(e) => models.problems.push(format!("models/healthy: {e}")),
        }
        models
    }

    /// No models: the playground with only the open-loop CPG.
    pub fn none() -> Self {
        Models::default()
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
    fn the_bundled_card_summary_carries_the_eval_figures() {
        let summary = card_summary(HEALTHY_CARD).expect("the shipped card has training figures");
        assert!(summary.contains("eval: survival"), "{summary}");
    }
}
