//! The models bundled into the playground — π^h, and π^f with the discriminator for the FL
//! leg — and where a replay finds the models its scenario names.

use ftcpg_robot::Leg;
use ftcpg_scenario::reference::{NamedModels, SHIPPED_FL_MODELS};
pub use ftcpg_scenario::{FaultScope, ModelRole, Models};
use ftcpg_scenario::{ModelRef, ModelSource, Session};

/// The bundled models, by the names scenarios give them.
const BUNDLED: NamedModels<'static> = SHIPPED_FL_MODELS;
/// `models/healthy/`'s card, for the summary line.
const HEALTHY_CARD: &str = include_str!("../../../models/healthy/card.json");

/// The bundled models, each checked for its shape; one line in `problems` per model that
/// does not load.
pub fn bundled() -> Models {
    let fl = FaultScope::Leg(Leg::FrontLeft);
    let mut models = Models::none();
    let roles = [
        ModelRole::Healthy,
        ModelRole::Fault(fl),
        ModelRole::Discriminator(fl),
    ];
    for (role, &(name, bytes)) in roles.into_iter().zip(BUNDLED.0) {
        let model = ModelRef::Bundled(name.to_owned());
        if let Err(e) = models.install(role, bytes, "bundled", model) {
            models.problems.push(e);
        }
    }
    models
}

/// The bundled models' summary line when the healthy one in use is bundled.
pub fn healthy_summary(models: &Models) -> Option<String> {
    (models.refs.healthy == Some(ModelRef::Bundled("healthy".into())))
        .then(|| card_summary(HEALTHY_CARD))
        .flatten()
}

/// What the page has: the bundled models, and those a session installed from the server.
#[derive(Clone, Copy, Debug)]
pub struct PageModels<'a>(pub Option<&'a Session>);

impl ModelSource for PageModels<'_> {
    fn nnef(&self, model: &ModelRef) -> Result<Vec<u8>, String> {
        match model {
            ModelRef::Bundled(_) => BUNDLED.nnef(model),
            ModelRef::Sha256(_) => self
                .0
                .and_then(|s| s.model_nnef(model))
                .map(<[u8]>::to_vec)
                .ok_or_else(|| {
                    "a server's model this page has not loaded (load it from the server \
                     panel, then open the link again)"
                        .to_owned()
                }),
        }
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
    use ftcpg_control::DISCRIMINATOR_HISTORY;
    use ftcpg_env::layout::{ANY_LEG_FAULT_OBS_DIM, FAULT_ACTION_DIM, HEALTHY_OBS_DIM};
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

    const HEALTHY_NNEF: &[u8] = BUNDLED.0[0].1;
    const FAULT_FL_NNEF: &[u8] = BUNDLED.0[1].1;
    const DISCRIMINATOR_FL_NNEF: &[u8] = BUNDLED.0[2].1;

    fn sha(bytes: &[u8]) -> ModelRef {
        ModelRef::of_nnef(bytes)
    }

    #[test]
    fn every_bundled_model_loads() {
        let models = bundled();
        assert!(models.problems.is_empty(), "{:?}", models.problems);
        assert!(models.has_ft_cpg());
    }

    #[test]
    fn installing_checks_sizes_and_legs() {
        let hr = FaultScope::Leg(Leg::HindRight);
        let mut models = bundled();
        let e = models
            .install(ModelRole::Fault(hr), HEALTHY_NNEF, "x", sha(HEALTHY_NNEF))
            .unwrap_err();
        assert!(e.contains("fault policy"), "{e}");
        assert_eq!(models.ft_cpg_scope(), Some(FaultScope::Leg(Leg::FrontLeft)));
        models
            .install(
                ModelRole::Fault(hr),
                FAULT_FL_NNEF,
                "hr",
                sha(FAULT_FL_NNEF),
            )
            .unwrap();
        assert_eq!(
            models.ft_cpg_scope(),
            None,
            "a HR policy with the FL discriminator"
        );
        models
            .install(
                ModelRole::Discriminator(hr),
                DISCRIMINATOR_FL_NNEF,
                "hr-d",
                sha(DISCRIMINATOR_FL_NNEF),
            )
            .unwrap();
        assert_eq!(models.ft_cpg_scope(), Some(hr));
        assert!(
            models
                .install(ModelRole::Healthy, b"junk", "junk", sha(b"junk"))
                .is_err()
        );
        assert_eq!(models.names.healthy, "bundled");
    }

    #[test]
    fn models_for_any_leg_need_their_own_sizes_and_each_other() {
        let any = FaultScope::AnyLeg;
        let mut models = bundled();
        for role in [ModelRole::Fault(any), ModelRole::Discriminator(any)] {
            let one_leg = match role {
                ModelRole::Fault(_) => FAULT_FL_NNEF,
                _ => DISCRIMINATOR_FL_NNEF,
            };
            let e = models
                .install(role, one_leg, "x", sha(one_leg))
                .unwrap_err();
            assert!(e.contains("133") || e.contains("36"), "{e}");
        }
        assert_eq!(models.ft_cpg_scope(), Some(FaultScope::Leg(Leg::FrontLeft)));
        models
            .install(
                ModelRole::Fault(any),
                &any_leg_fault_nnef(),
                "any",
                sha(b"any"),
            )
            .unwrap();
        assert_eq!(models.ft_cpg_scope(), None, "with one leg's discriminator");
        models
            .install(
                ModelRole::Discriminator(any),
                &any_leg_discriminator_nnef(),
                "any-d",
                sha(b"any-d"),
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
