//! The models bundled into the playground: π^h, and π^f with the discriminator for the FL leg;
//! and the ones a server's models replace them with, of one leg or of any leg.

use ftcpg_control::{DISCRIMINATOR_HISTORY, check_shape};
use ftcpg_env::layout::{
    ANY_LEG_FAULT_OBS_DIM, FAULT_ACTION_DIM, FAULT_OBS_DIM, HEALTHY_ACTION_DIM, HEALTHY_OBS_DIM,
};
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
    /// π^f and the legs it was trained for.
    pub fault: Option<(FaultScope, Network)>,
    /// The leg-state discriminator (10 × s^h → 3 × 3 logits, or 12 × 3 for any leg) and its
    /// legs.
    pub discriminator: Option<(FaultScope, Network)>,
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

/// The faults a fault policy or discriminator was trained for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultScope {
    /// One leg's, as in the paper (and through the sagittal mirror the other side's).
    Leg(Leg),
    /// Any leg's (beyond the paper): π^f sees the whole robot's Z, the discriminator names 12
    /// joints.
    AnyLeg,
}

impl FaultScope {
    /// π^f's (inputs, outputs) and the discriminator's logits for this scope.
    fn sizes(self) -> (usize, usize) {
        match self {
            FaultScope::Leg(_) => (FAULT_OBS_DIM, 9),
            FaultScope::AnyLeg => (ANY_LEG_FAULT_OBS_DIM, 36),
        }
    }
}

impl std::fmt::Display for FaultScope {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FaultScope::Leg(leg) => write!(f, "{leg}"),
            FaultScope::AnyLeg => f.write_str("any leg"),
        }
    }
}

/// Which network a model replaces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelRole {
    Healthy,
    Fault(FaultScope),
    Discriminator(FaultScope),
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
            fault: fault.map(|n| (FaultScope::Leg(Leg::FrontLeft), n)),
            discriminator: discriminator.map(|n| (FaultScope::Leg(Leg::FrontLeft), n)),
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
            ModelRole::Fault(scope) => {
                let n = checked(bytes, "fault policy", scope.sizes().0, FAULT_ACTION_DIM)?;
                self.fault = Some((scope, n));
                self.names.fault = name.to_owned();
            }
            ModelRole::Discriminator(scope) => {
                let n = checked(
                    bytes,
                    "discriminator",
                    DISCRIMINATOR_HISTORY * HEALTHY_OBS_DIM,
                    scope.sizes().1,
                )?;
                self.discriminator = Some((scope, n));
                self.names.discriminator = name.to_owned();
            }
        }
        Ok(())
    }

    /// What FT-CPG protects: the fault policy's scope, when the discriminator's is the same.
    pub fn ft_cpg_scope(&self) -> Option<FaultScope> {
        match (&self.healthy, &self.fault, &self.discriminator) {
            (Some(_), Some((a, _)), Some((b, _))) if a == b => Some(*a),
            _ => None,
        }
    }

    /// No models: the playground with only the open-loop CPG.
    pub fn none() -> Self {
        Models::default()
    }

    /// Whether FT-CPG can run: π^h, and π^f and a discriminator of the same leg (or both of
    /// any leg).
    pub fn has_ft_cpg(&self) -> bool {
        self.ft_cpg_scope().is_some()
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
    use ftcpg_nn::{MlpWeights, write_nnef};

    fn single_layer(inputs: usize, outputs: usize) -> Vec<u8> {
        write_nnef(&MlpWeights::single_layer(inputs, 0.001, vec![0.0; outputs])).unwrap()
    }

    /// An untrained π^f for any leg (133 → 24).
    fn any_leg_fault_nnef() -> Vec<u8> {
        single_layer(ANY_LEG_FAULT_OBS_DIM, FAULT_ACTION_DIM)
    }

    /// A discriminator for any leg (730 → 36) that says every joint is healthy.
    fn any_leg_discriminator_nnef() -> Vec<u8> {
        let healthy = (0..36)
            .map(|i| if i % 3 == 0 { 10.0 } else { 0.0 })
            .collect();
        write_nnef(&MlpWeights::single_layer(
            DISCRIMINATOR_HISTORY * HEALTHY_OBS_DIM,
            0.0,
            healthy,
        ))
        .unwrap()
    }

    #[test]
    fn every_bundled_model_loads() {
        let models = Models::bundled();
        assert!(models.problems.is_empty(), "{:?}", models.problems);
        assert!(models.has_ft_cpg());
    }

    #[test]
    fn installing_checks_sizes_and_legs() {
        let hr = FaultScope::Leg(Leg::HindRight);
        let mut models = Models::bundled();
        let e = models
            .install(ModelRole::Fault(hr), HEALTHY_NNEF, "x")
            .unwrap_err();
        assert!(e.contains("fault policy"), "{e}");
        assert_eq!(models.ft_cpg_scope(), Some(FaultScope::Leg(Leg::FrontLeft)));
        models
            .install(ModelRole::Fault(hr), FAULT_FL_NNEF, "hr")
            .unwrap();
        assert_eq!(
            models.ft_cpg_scope(),
            None,
            "a HR policy with the FL discriminator"
        );
        models
            .install(ModelRole::Discriminator(hr), DISCRIMINATOR_FL_NNEF, "hr-d")
            .unwrap();
        assert_eq!(models.ft_cpg_scope(), Some(hr));
        assert!(models.install(ModelRole::Healthy, b"junk", "junk").is_err());
        assert_eq!(models.names.healthy, "bundled");
    }

    #[test]
    fn models_for_any_leg_need_their_own_sizes_and_each_other() {
        let any = FaultScope::AnyLeg;
        let mut models = Models::bundled();
        for role in [ModelRole::Fault(any), ModelRole::Discriminator(any)] {
            let one_leg = match role {
                ModelRole::Fault(_) => FAULT_FL_NNEF,
                _ => DISCRIMINATOR_FL_NNEF,
            };
            let e = models.install(role, one_leg, "x").unwrap_err();
            assert!(e.contains("133") || e.contains("36"), "{e}");
        }
        assert_eq!(models.ft_cpg_scope(), Some(FaultScope::Leg(Leg::FrontLeft)));
        models
            .install(ModelRole::Fault(any), &any_leg_fault_nnef(), "any")
            .unwrap();
        assert_eq!(models.ft_cpg_scope(), None, "with one leg's discriminator");
        models
            .install(
                ModelRole::Discriminator(any),
                &any_leg_discriminator_nnef(),
                "any-d",
            )
            .unwrap();
        assert_eq!(models.ft_cpg_scope(), Some(any));
    }

    #[test]
    fn the_bundled_card_summary_carries_the_eval_figures() {
        let summary = card_summary(HEALTHY_CARD).expect("the shipped card has training figures");
        assert!(summary.contains("eval: survival"), "{summary}");
    }
}
