//! The discriminator's TOML config: which policies make the data, how much, the encoder's size
//! and the optimiser.

use ftcpg_env::{EnvConfig, FaultSampling};
use serde::{Deserialize, Serialize};

use crate::config::{ConfigError, check_run_name};

/// Which run this is and which frozen policies walk the robot while data is recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DiscriminatorRun {
    pub name: String,
    pub seed: u64,
    /// π^h as NNEF (73 → 12).
    pub healthy_model: String,
    /// π^f of the same leg as NNEF (106 → 24); it sees the true Z while data is recorded, as
    /// in phase 2. With `env.joint_masking`: the joint-masking policy of [8] (85 → 12), which
    /// walks alone on the true joint status (`healthy_model` is not read).
    pub fault_model: String,
}

impl Default for DiscriminatorRun {
    fn default() -> Self {
        Self {
            name: "discriminator".into(),
            seed: 1,
            healthy_model: "models/healthy/policy.nnef.tar".into(),
            fault_model: "models/fault_FL/policy.nnef.tar".into(),
        }
    }
}

/// Data, encoder and optimiser settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DiscriminatorSettings {
    /// Environments recorded in parallel.
    pub num_envs: usize,
    /// Policy steps (50 Hz) recorded for training and for validation (other seeds).
    pub train_steps: usize,
    pub validation_steps: usize,
    /// Share of episodes that start healthy and get their leg state at a random time, so the
    /// windows also cover the moment a fault appears. 0 with `[env.sudden_faults]`, whose
    /// onsets (and the commands steered around them) record the sudden faults instead.
    pub sudden_fraction: f32,
    /// Each epoch shows every step within `onset_steps` of its leg state taking effect (the
    /// episode's start or a sudden fault) `onset_repeats` times: those windows decide whether
    /// the robot survives, yet they are a few percent of the recorded steps. 1: once, like
    /// every other step.
    pub onset_steps: u32,
    pub onset_repeats: u32,
    /// After this many epochs, record more data with the encoder itself in the loop (π^f sees
    /// its ẑ and the mask follows it, as in FT-CPG) and train on both from then on; 0: never.
    /// Oracle-masked data alone never shows the states a wrong ẑ leads to.
    pub on_policy_after_epochs: u32,
    pub on_policy_train_steps: usize,
    pub on_policy_validation_steps: usize,
    pub width: usize,
    pub heads: usize,
    pub feed_forward: usize,
    pub epochs: u32,
    pub batch_size: usize,
    pub learning_rate: f32,
    pub max_grad_norm: f32,
}

impl Default for DiscriminatorSettings {
    fn default() -> Self {
        Self {
            num_envs: 64,
            train_steps: 400_000,
            validation_steps: 60_000,
            sudden_fraction: 0.5,
            onset_steps: 50,
            onset_repeats: 1,
            on_policy_after_epochs: 0,
            on_policy_train_steps: 0,
            on_policy_validation_steps: 0,
            width: 64,
            heads: 4,
            feed_forward: 128,
            epochs: 8,
            batch_size: 256,
            learning_rate: 1e-3,
            max_grad_norm: 1.0,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DiscriminatorConfig {
    pub run: DiscriminatorRun,
    pub discriminator: DiscriminatorSettings,
    pub env: EnvConfig,
}

fn bad(key: &'static str, value: &str, reason: &'static str) -> ConfigError {
    ConfigError::Discriminator {
        key,
        value: value.to_owned(),
        reason,
    }
}

impl DiscriminatorConfig {
    /// Whether TOML text is a discriminator config (it has a `[discriminator]` table).
    pub fn is_discriminator(text: &str) -> bool {
        toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("discriminator"))
    }

    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let config: Self = toml::from_str(text).map_err(|e| {
            crate::config_file::extends_needs_a_file(text)
                .unwrap_or_else(|| ConfigError::Toml(crate::config_error::one_line(text, &e)))
        })?;
        config.validate()?;
        Ok(config)
    }

    /// Reads a config file, resolving `extends` ([`crate::config_file::read_config`]).
    pub fn load(path: &std::path::Path) -> Result<Self, ConfigError> {
        Self::from_toml(&crate::config_file::read_config(path)?)
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("configs always serialise")
    }

    /// Whether this is [8]'s joint-state estimator (`env.joint_masking`): s^pd windows of a
    /// joint-masking policy's walking, every joint named.
    pub fn joint_status(&self) -> bool {
        self.env.joint_masking.is_some()
    }

    /// How many joints it names: one leg's 3, or all 12 (any leg, or the joint-state estimator).
    pub fn joints(&self) -> usize {
        if self.joint_status() || self.env.faults == FaultSampling::AnyLeg {
            ftcpg_robot::NUM_JOINTS
        } else {
            ftcpg_robot::JointKind::ALL.len()
        }
    }

    /// The size of each observation of its window: s^h, or s^pd for the joint-state estimator.
    pub fn features(&self) -> usize {
        if self.joint_status() {
            ftcpg_env::layout::JOINT_PD_OBS_DIM
        } else {
            ftcpg_env::layout::HEALTHY_OBS_DIM
        }
    }

    /// The kind of model it trains.
    pub fn kind(&self) -> ftcpg_schema::ModelKind {
        use ftcpg_schema::ModelKind;
        match self.env.faults {
            _ if self.joint_status() => ModelKind::JointStatusEstimator,
            FaultSampling::AnyLeg => ModelKind::DiscriminatorAnyLeg,
            FaultSampling::None | FaultSampling::Leg(_) => ModelKind::Discriminator,
        }
    }

    pub fn validate(&self) -> Result<(), ConfigError> {
        check_run_name(&self.run.name)?;
        self.env.validate()?;
        if self.env.faults == FaultSampling::None && !self.joint_status() {
            return Err(bad(
                "env.faults",
                "none",
                "the discriminator learns leg states: set env.faults = { leg = \"FL\" } (or \"any_leg\"; or [env.joint_masking] for the joint-state estimator of [8])",
            ));
        }
        let d = &self.discriminator;
        let checks = [
            (
                "discriminator.num_envs",
                d.num_envs.to_string(),
                (1..=4096).contains(&d.num_envs),
                "must be within 1–4096",
            ),
            (
                "discriminator.train_steps",
                d.train_steps.to_string(),
                d.train_steps >= d.num_envs && d.train_steps <= 20_000_000,
                "must be at least num_envs and at most 20 000 000",
            ),
            (
                "discriminator.validation_steps",
                d.validation_steps.to_string(),
                d.validation_steps >= d.num_envs && d.validation_steps <= 5_000_000,
                "must be at least num_envs and at most 5 000 000",
            ),
            (
                "discriminator.sudden_fraction",
                d.sudden_fraction.to_string(),
                (0.0..=1.0).contains(&d.sudden_fraction),
                "must be within 0–1",
            ),
            (
                "discriminator.sudden_fraction",
                d.sudden_fraction.to_string(),
                self.env.sudden_faults.is_none() || d.sudden_fraction == 0.0,
                "must be 0 with [env.sudden_faults], which draws the episodes' sudden faults itself",
            ),
            (
                "discriminator.onset_steps",
                d.onset_steps.to_string(),
                (1..=10_000).contains(&d.onset_steps),
                "must be within 1–10000 policy steps",
            ),
            (
                "discriminator.onset_repeats",
                d.onset_repeats.to_string(),
                (1..=64).contains(&d.onset_repeats),
                "must be within 1–64",
            ),
            (
                "discriminator.on_policy_after_epochs",
                d.on_policy_after_epochs.to_string(),
                d.on_policy_after_epochs < d.epochs
                    && (d.on_policy_after_epochs == 0
                        || (d.on_policy_train_steps >= d.num_envs
                            && d.on_policy_validation_steps >= d.num_envs))
                    && d.on_policy_train_steps <= 20_000_000
                    && d.on_policy_validation_steps <= 5_000_000,
                "must be below epochs; with it, on_policy_train_steps and on_policy_validation_steps need at least num_envs each",
            ),
            (
                "discriminator.width",
                d.width.to_string(),
                (1..=1024).contains(&d.width),
                "must be within 1–1024",
            ),
            (
                "discriminator.heads",
                d.heads.to_string(),
                d.heads > 0 && d.width.is_multiple_of(d.heads),
                "must divide the width",
            ),
            (
                "discriminator.feed_forward",
                d.feed_forward.to_string(),
                (1..=4096).contains(&d.feed_forward),
                "must be within 1–4096",
            ),
            (
                "discriminator.epochs",
                d.epochs.to_string(),
                d.epochs > 0,
                "must be at least 1",
            ),
            (
                "discriminator.batch_size",
                d.batch_size.to_string(),
                (1..=65_536).contains(&d.batch_size),
                "must be within 1–65536",
            ),
            (
                "discriminator.learning_rate",
                d.learning_rate.to_string(),
                d.learning_rate.is_finite() && d.learning_rate > 0.0 && d.learning_rate < 1.0,
                "must be in (0, 1)",
            ),
            (
                "discriminator.max_grad_norm",
                d.max_grad_norm.to_string(),
                d.max_grad_norm.is_finite() && d.max_grad_norm > 0.0,
                "must be positive",
            ),
        ];
        if let Some((name, value, _, reason)) = checks.into_iter().find(|c| !c.2) {
            return Err(bad(name, &value, reason));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_discriminator_configs_name_the_key() {
        let base = "[discriminator]\n[env]\nfaults = { leg = \"FL\" }\n";
        assert!(DiscriminatorConfig::is_discriminator(base));
        assert!(DiscriminatorConfig::from_toml(base).is_ok());
        let err = DiscriminatorConfig::from_toml("[discriminator]\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("env.faults"), "{err}");
        let text = base.replace("[discriminator]", "[discriminator]\nheads = 5");
        let err = DiscriminatorConfig::from_toml(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("heads"), "{err}");
        let text = base.replace("[discriminator]", "[discriminator]\nepoch = 3");
        let err = DiscriminatorConfig::from_toml(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("epoch"), "{err}");
        assert!(!DiscriminatorConfig::is_discriminator(
            "[run]\nname = \"x\"\n"
        ));
    }

    /// Regression: the errors said `run.discriminator.heads`, a width out of range was reported
    /// as a bad `heads`, and `run.name` was not checked, so `name = "../x"` put the run's folder
    /// outside `runs/`.
    #[test]
    fn discriminator_errors_name_the_full_key_and_the_run_name_is_checked() {
        let base = "[discriminator]\n[env]\nfaults = { leg = \"FL\" }\n";
        let error = |text: String| {
            DiscriminatorConfig::from_toml(&text)
                .unwrap_err()
                .to_string()
        };
        let err = error(base.replace("[discriminator]", "[discriminator]\nheads = 5"));
        assert!(
            err.starts_with("bad config: discriminator.heads = 5:"),
            "{err}"
        );
        let err = error(base.replace("[discriminator]", "[discriminator]\nwidth = 2048"));
        assert!(
            err.starts_with("bad config: discriminator.width = 2048:"),
            "{err}"
        );
        let err = error(format!("[run]\nname = \"../x\"\n{base}"));
        assert!(err.starts_with("bad config: run.name = '../x':"), "{err}");
        let err = error(base.replace("[discriminator]", "[discriminator]\nonset_repeats = 0"));
        assert!(
            err.starts_with("bad config: discriminator.onset_repeats = 0:"),
            "{err}"
        );
        let err = error(base.replace("[env]", "[env.sudden_faults]\n[env]"));
        assert!(
            err.starts_with("bad config: discriminator.sudden_fraction = 0.5:"),
            "{err}"
        );
        let text = base.replace("[discriminator]", "[discriminator]\nsudden_fraction = 0");
        let text = format!("{text}[env.sudden_faults]\n");
        DiscriminatorConfig::from_toml(&text).expect("the env draws the sudden faults alone");
        let err = error("[discriminator]\n".into());
        assert!(err.starts_with("bad config: env.faults = none:"), "{err}");
    }
}
