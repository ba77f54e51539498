//! The model card (`card.json` in a model folder): what the model is, how it was made, and
//! what it scored. `ftcpg export` writes it, `ftcpg eval --update-card` adds evaluations, the
//! server registers models from it and lists their figures.

use ftcpg_robot::Leg;
use serde::{Deserialize, Serialize};

use crate::eval::{DiscriminatorReport, EvalReport};
use crate::job::ModelFigures;
use crate::kind::{FaultOutputs, ModelKind};

/// A model card.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelCard {
    pub name: String,
    pub kind: ModelKind,
    /// The leg a fault policy or discriminator of one leg was trained for.
    #[serde(default)]
    pub leg: Option<Leg>,
    pub input_dim: usize,
    pub output_dim: usize,
    /// What the network's inputs and outputs hold, in words (discriminators).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layout: Option<String>,
    /// (role, file) of the folder's files: `nnef`, `onnx`, `interface`.
    #[serde(default)]
    pub files: Vec<(String, String)>,
    /// The repository's revision it was exported at (`-dirty` with uncommitted changes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub git_revision: Option<String>,
    /// How the trainer made it (absent for an upload).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub training: Option<Training>,
    /// A fault policy's parts of a^f, when one was removed in training (the paper's
    /// ablations); the exported network puts out 0 there, and evaluations name it.
    #[serde(default, skip_serializing_if = "FaultOutputs::is_all")]
    pub fault_outputs: FaultOutputs,
    /// The run's config, resolved (TOML as JSON).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub config: Option<serde_json::Value>,
    /// The snapshots whose uniform average this policy is (`ftcpg export --average`), the
    /// run's checkpoint last; empty for a policy exported as trained.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub averaged: Vec<AveragedSnapshot>,
    /// One per distinct command of `ftcpg eval --update-card` (policies).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub evaluations: Vec<Evaluation>,
    /// A discriminator's figures on its validation recording after the last epoch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<DiscriminatorReport>,
    /// How a model uploaded to the server came (absent for the trainer's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uploaded: Option<Upload>,
}

/// How a model was trained.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Training {
    /// Every `ftcpg train` invocation that made the run (a first one, then each --resume).
    pub commands: Vec<String>,
    pub seed: u64,
    #[serde(flatten)]
    pub length: TrainingLength,
    /// Training seconds over every chunk.
    pub wall_seconds: f64,
    /// Cores and CPU model of the machine that exported it.
    pub machine: String,
}

/// How long a run trained, by the kind of trainer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TrainingLength {
    /// PPO (π^h, π^f).
    Ppo { iterations: u64, samples: u64 },
    /// Supervised (the discriminator): epochs over recorded windows.
    Discriminator {
        epochs: u32,
        updates: u64,
        train_steps: usize,
        validation_steps: usize,
    },
}

/// A snapshot that went into an averaged policy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AveragedSnapshot {
    pub checkpoint: String,
    pub iteration: u64,
}

/// One `ftcpg eval --update-card`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The command line that produced it.
    pub command: String,
    pub report: EvalReport,
    /// Wall-clock seconds the evaluation took.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seconds: Option<f64>,
}

/// A model uploaded to the server.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Upload {
    /// Seconds since the Unix epoch.
    pub at: u64,
    /// The format it came in ("nnef", or ONNX converted).
    pub format: String,
}

impl ModelCard {
    /// A card from `card.json`'s bytes, with what is wrong in a clear message.
    pub fn from_json(bytes: &[u8]) -> Result<Self, serde_json::Error> {
        serde_json::from_slice(bytes)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("cards serialise")
    }

    /// Adds `evaluation`, replacing one of the same command.
    pub fn record_evaluation(&mut self, evaluation: Evaluation) {
        self.evaluations.retain(|e| e.command != evaluation.command);
        self.evaluations.push(evaluation);
    }

    /// The evaluations the figures come from: the widest of the nominal robot's (most leg
    /// states; then the newest protocol, then the latest), or for a π^f of any leg the widest
    /// of each leg evaluated.
    fn widest_evaluations(&self) -> Vec<&Evaluation> {
        let widest_of = |leg: Option<Leg>| {
            self.evaluations
                .iter()
                .enumerate()
                .filter(|(_, e)| leg.is_none_or(|l| e.report.leg == l))
                // The nominal robot first (the paper's protocol), then the most states, then
                // the newest protocol's draws.
                .max_by_key(|(i, e)| {
                    let r = &e.report;
                    (!r.randomized, r.states.len(), r.protocol.unwrap_or(1), *i)
                })
                .map(|(_, e)| e)
        };
        if self.kind == ModelKind::FaultAnyLeg {
            Leg::ALL
                .into_iter()
                .filter_map(|leg| widest_of(Some(leg)))
                .collect()
        } else {
            widest_of(None).into_iter().collect()
        }
    }

    /// Survival and RMSE over the states of the widest evaluation (for a π^f of any leg,
    /// over the states of each leg's widest, pooled: the mean of the legs when each has the
    /// same states, as the server's `--states all` gives), accuracy from a discriminator's
    /// validation; absent figures stay `None`.
    pub fn figures(&self) -> ModelFigures {
        let mut figures = ModelFigures::default();
        let evaluations = self.widest_evaluations();
        if let Some(last) = evaluations.last() {
            let states = || evaluations.iter().flat_map(|e| &e.report.states);
            figures.survival_pct = mean(states().map(|s| s.figures.survival_pct));
            figures.rmse_avg = mean(states().map(|s| s.figures.rmse_avg));
            figures.command = Some(last.command.clone());
        }
        if let Some(validation) = &self.validation {
            figures.joint_accuracy = validation.mean_settled_joint_accuracy().map(round);
            figures.command = self
                .training
                .as_ref()
                .and_then(|t| t.commands.first().cloned());
        }
        figures
    }
}

/// The mean to 9 significant digits (see [`round`]).
fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
    (count > 0).then(|| round(sum / count as f64))
}

/// `x` to 9 significant digits. Figures are stored as JSON, and serde_json parses a 17-digit
/// float up to one unit in the last place off (a restart changed 96.85185185185185 to …183);
/// numbers of at most 15 digits parse back exactly.
fn round(x: f64) -> f64 {
    format!("{x:.8e}").parse().unwrap_or(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped(name: &str) -> ModelCard {
        let path = format!(
            "{}/../../models/{name}/card.json",
            env!("CARGO_MANIFEST_DIR")
        );
        let bytes = std::fs::read(&path).unwrap();
        ModelCard::from_json(&bytes).unwrap_or_else(|e| panic!("{path}: {e}"))
    }

    /// That `written` holds every value of `original` (numbers to f32 precision), and adds
    /// only defaults (`null`, `[]`, 0, `false`: fields of a card older than the field).
    fn assert_kept(original: &serde_json::Value, written: &serde_json::Value, at: &str) {
        use serde_json::Value;
        match (original, written) {
            (Value::Object(o), Value::Object(w)) => {
                for (key, value) in o {
                    let Some(w_value) = w.get(key) else {
                        panic!("{at}.{key} lost");
                    };
                    assert_kept(value, w_value, &format!("{at}.{key}"));
                }
                for (key, value) in w {
                    let empty = value.is_null()
                        || value.as_array().is_some_and(Vec::is_empty)
                        || value.as_f64() == Some(0.0)
                        || value.as_bool() == Some(false);
                    assert!(o.contains_key(key) || empty, "{at}.{key} added: {value}");
                }
            }
            (Value::Array(o), Value::Array(w)) => {
                assert_eq!(o.len(), w.len(), "{at}");
                for (i, (o, w)) in o.iter().zip(w).enumerate() {
                    assert_kept(o, w, &format!("{at}[{i}]"));
                }
            }
            // f32 fields (a fall's time) read back to the nearest f32.
            (Value::Number(o), Value::Number(w)) => {
                let (o, w) = (o.as_f64().unwrap(), w.as_f64().unwrap());
                assert!((o - w).abs() <= 1e-6 * o.abs().max(1.0), "{at}: {o} vs {w}");
            }
            _ => assert_eq!(original, written, "{at}"),
        }
    }

    /// Every shipped card reads as a typed card and writes back what it held, so a card
    /// rewritten by `--update-card` keeps every field it had.
    #[test]
    fn shipped_cards_read_and_keep_every_field() {
        for name in [
            "healthy",
            "fault_FL",
            "fault_HR",
            "fault_any_leg",
            "discriminator_FL",
            "discriminator_HR",
            "discriminator_any_leg",
        ] {
            let path = format!(
                "{}/../../models/{name}/card.json",
                env!("CARGO_MANIFEST_DIR")
            );
            let original: serde_json::Value =
                serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
            let written: serde_json::Value =
                serde_json::from_str(&shipped(name).to_json()).unwrap();
            assert_kept(&original, &written, name);
        }
    }

    #[test]
    fn figures_come_from_the_widest_evaluation_and_the_validation() {
        let fault = shipped("fault_FL").figures();
        assert!(fault.survival_pct.is_some_and(|s| s > 90.0), "{fault:?}");
        assert!(fault.rmse_avg.is_some() && fault.joint_accuracy.is_none());
        let discriminator = shipped("discriminator_FL").figures();
        assert!(
            discriminator
                .joint_accuracy
                .is_some_and(|a| (0.5..=1.0).contains(&a))
        );
        assert!(discriminator.command.is_some_and(|c| c.contains("train")));
    }

    #[test]
    fn a_randomised_evaluation_never_heads_the_figures_and_protocol_2_wins_a_tie() {
        let mut card = shipped("fault_FL");
        // Whatever protocol the shipped card's evaluations ran: the tie below is 1 against 2.
        for e in &mut card.evaluations {
            e.report.protocol = Some(1);
        }
        let widest = card.widest_evaluations()[0].clone();
        let mut randomised = widest.clone();
        randomised.command.push_str(" --randomize");
        randomised.report.randomized = true;
        randomised.report.total.survival_pct = 1.0;
        card.evaluations.push(randomised);
        assert_eq!(card.widest_evaluations()[0], &widest);
        let mut newer = widest.clone();
        newer.command.push_str(" --seed 2027");
        newer.report.protocol = Some(2);
        card.evaluations.insert(0, newer.clone());
        assert_eq!(card.widest_evaluations()[0], &newer);
    }

    #[test]
    fn a_recorded_evaluation_replaces_one_of_the_same_command() {
        let mut card = shipped("fault_FL");
        let first = card.evaluations[0].clone();
        let count = card.evaluations.len();
        card.record_evaluation(first.clone());
        assert_eq!(card.evaluations.len(), count);
        assert_eq!(card.evaluations.last(), Some(&first));
    }

    #[test]
    fn a_card_with_a_wrong_kind_is_refused_with_the_reason() {
        let e =
            ModelCard::from_json(br#"{"name":"x","kind":"policy","input_dim":1,"output_dim":1}"#)
                .unwrap_err();
        assert!(e.to_string().contains("unknown variant `policy`"), "{e}");
    }

    #[test]
    fn figures_survive_a_json_round_trip() {
        // The mean of these 27 survival rates is 96.85185185185185, which serde_json read
        // back as 96.85185185185183 after a server restart.
        let rates = [100.0; 22]
            .into_iter()
            .chain([95.0, 70.0, 75.0, 90.0, 85.0]);
        let m = mean(rates).unwrap();
        assert!((m - 96.851_851_851_851_85).abs() < 1e-6);
        let back: f64 = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(back.to_bits(), m.to_bits());
    }

    #[test]
    fn figures_of_a_policy_for_any_leg_average_its_legs() {
        let template = shipped("fault_FL").evaluations[0].clone();
        let evaluation = |leg: Leg, survival: &[f64]| {
            let mut e = template.clone();
            e.command = format!("eval --leg {leg}");
            e.report.leg = leg;
            let state = e.report.states[0].clone();
            e.report.states = survival
                .iter()
                .map(|&s| {
                    let mut state = state.clone();
                    state.figures.survival_pct = s;
                    state.figures.rmse_avg = 0.2;
                    state
                })
                .collect();
            e
        };
        let mut card = shipped("fault_any_leg");
        card.evaluations = vec![
            evaluation(Leg::FrontLeft, &[100.0, 100.0]),
            evaluation(Leg::FrontRight, &[100.0, 90.0]),
            // A narrower evaluation of FR does not replace the wider one.
            evaluation(Leg::FrontRight, &[0.0]),
            evaluation(Leg::HindLeft, &[80.0, 100.0]),
            evaluation(Leg::HindRight, &[100.0, 100.0]),
        ];
        let f = card.figures();
        assert_eq!(f.survival_pct, Some(96.25));
        assert_eq!(f.rmse_avg, Some(0.2));
        assert_eq!(f.command.as_deref(), Some("eval --leg HR"));
        // One leg's π^f: its widest evaluation, the latest of equals.
        card.kind = ModelKind::Fault;
        assert_eq!(card.figures().survival_pct, Some(100.0));
    }
}
