//! The models bundled into the playground: π^h, and π^f with the discriminator for the FL leg.

use ftcpg_control::{DISCRIMINATOR_HISTORY, check_shape};
use ftcpg_env::layout::{FAULT_ACTION_DIM, FAULT_OBS_DIM, HEALTHY_ACTION_DIM, HEALTHY_OBS_DIM};
use ftcpg_nn::Network;
use ftcpg_robot::Leg;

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
    /// π^f and the leg it was trained for.
    pub fault: Option<(Leg, Network)>,
    /// The leg-state discriminator (10 × s^h → 3 × 3 logits) and its leg.
    pub discriminator: Option<(Leg, Network)>,
    /// Where each came from: "bundled" or the server's model name.
    pub names: ModelNames,
    /// One line per model that could not be loaded.
    pub problems: Vec<String>,
    /// The healthy model's card figures, for the UI.
    pub healthy_summary: Option<String>,
}

#[derive(Clone, Debug, Default)]
pub struct ModelNames {
    pub healthy: String,
    pub fault: String,
    pub discriminator: String,
}

/// Which network a model replaces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelRole {
    Healthy,
    Fault(Leg),
    Discriminator(Leg),
}

fn load(
    bytes: &[u8],
    role: &'static str,
    inputs: usize,
    outputs: usize,
    problems: &mut Vec<String>,
) -> Option<Network> {
    checked(bytes, role, inputs, outputs)
        .map_err(|e| problems.push(e))
        .ok()
}

fn checked(
    bytes: &[u8],
    role: &'static str,
    inputs: usize,
    outputs: usize,
) -> Result<Network, String> {
    Network::from_nnef(bytes)
        .map_err(|e| e.to_string())
        .and_then(|n| {
            check_shape(&n, role, inputs, outputs)
                .map(|()| n)
                .map_err(|e| e.to_string())
        })
        .map_err(|e| format!("{role}: {e}"))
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
        let fault = load(
            FAULT_FL_NNEF,
            "FL fault policy",
            FAULT_OBS_DIM,
            FAULT_ACTION_DIM,
            &mut problems,
        );
        let discriminator = load(
            DISCRIMINATOR_FL_NNEF,
            "FL discriminator",
            DISCRIMINATOR_HISTORY * HEALTHY_OBS_DIM,
            9,
            &mut problems,
        );
        let bundled = || "bundled".to_owned();
        Models {
            healthy_summary: healthy.as_ref().and_then(|_| card_summary(HEALTHY_CARD)),
            healthy,
            fault: fault.map(|n| (Leg::FrontLeft, n)),
            discriminator: discriminator.map(|n| (Leg::FrontLeft, n)),
            names: ModelNames {
                healthy: bundled(),
                fault: bundled(),
                discriminator: bundled(),
            },
            problems,
        }
    }

    /// Replaces one network with an NNEF archive (from the server), checked for its role's
    /// sizes; on error nothing changes.
    pub fn install(&mut self, role: ModelRole, bytes: &[u8], name: &str) -> Result<(), String> {
        match role {
            ModelRole::Healthy => {
                let n = checked(bytes, "healthy policy", HEALTHY_OBS_DIM, HEALTHY_ACTION_DIM)?;
                self.healthy = Some(n);
                self.healthy_summary = None;
                self.names.healthy = name.to_owned();
            }
            ModelRole::Fault(leg) => {
                let n = checked(bytes, "fault policy", FAULT_OBS_DIM, FAULT_ACTION_DIM)?;
                self.fault = Some((leg, n));
                self.names.fault = name.to_owned();
            }
            ModelRole::Discriminator(leg) => {
                let n = checked(
                    bytes,
                    "discriminator",
                    DISCRIMINATOR_HISTORY * HEALTHY_OBS_DIM,
                    9,
                )?;
                self.discriminator = Some((leg, n));
                self.names.discriminator = name.to_owned();
            }
        }
        Ok(())
    }

    /// The leg FT-CPG protects: the fault policy's, when the discriminator is of that leg too.
    pub fn ft_cpg_leg(&self) -> Option<Leg> {
        match (&self.healthy, &self.fault, &self.discriminator) {
            (Some(_), Some((a, _)), Some((b, _))) if a == b => Some(*a),
            _ => None,
        }
    }

    /// No models: the playground with only the open-loop CPG.
    pub fn none() -> Self {
        Models::default()
    }

    /// Whether FT-CPG can run: π^h, and π^f and a discriminator of the same leg.
    pub fn has_ft_cpg(&self) -> bool {
        self.ft_cpg_leg().is_some()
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
    fn installing_checks_sizes_and_legs() {
        let mut models = Models::bundled();
        let e = models
            .install(ModelRole::Fault(Leg::HindRight), HEALTHY_NNEF, "x")
            .unwrap_err();
        assert!(e.contains("fault policy"), "{e}");
        assert_eq!(models.ft_cpg_leg(), Some(Leg::FrontLeft));
        models
            .install(ModelRole::Fault(Leg::HindRight), FAULT_FL_NNEF, "hr")
            .unwrap();
        assert_eq!(
            models.ft_cpg_leg(),
            None,
            "a HR policy with the FL discriminator"
        );
        models
            .install(
                ModelRole::Discriminator(Leg::HindRight),
                DISCRIMINATOR_FL_NNEF,
                "hr-d",
            )
            .unwrap();
        assert_eq!(models.ft_cpg_leg(), Some(Leg::HindRight));
        assert!(models.install(ModelRole::Healthy, b"junk", "junk").is_err());
        assert_eq!(models.names.healthy, "bundled");
    }

    #[test]
    fn the_bundled_card_summary_carries_the_eval_figures() {
        let summary = card_summary(HEALTHY_CARD).expect("the shipped card has training figures");
        assert!(summary.contains("eval: survival"), "{summary}");
    }
}
