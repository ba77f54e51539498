//! PPO hyper-parameters, rsl_rl's defaults.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PpoConfig {
    /// Hidden layer sizes of actor and critic.
    pub hidden: Vec<usize>,
    pub init_noise_std: f32,
    /// Policy steps collected per environment per iteration.
    pub steps_per_env: usize,
    pub epochs: usize,
    pub minibatches: usize,
    pub gamma: f32,
    pub lambda: f32,
    pub learning_rate: f32,
    /// "adaptive" (towards `desired_kl`) or "fixed".
    pub schedule: Schedule,
    pub desired_kl: f32,
    pub clip: f32,
    pub value_coef: f32,
    pub entropy_coef: f32,
    pub clipped_value_loss: bool,
    pub max_grad_norm: f32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Schedule {
    Adaptive,
    Fixed,
}

impl Default for PpoConfig {
    fn default() -> Self {
        Self {
            hidden: vec![256, 128, 64],
            init_noise_std: 1.0,
            steps_per_env: 24,
            epochs: 5,
            minibatches: 4,
            gamma: 0.99,
            lambda: 0.95,
            learning_rate: 1e-3,
            schedule: Schedule::Adaptive,
            desired_kl: 0.01,
            clip: 0.2,
            value_coef: 1.0,
            entropy_coef: 0.01,
            clipped_value_loss: true,
            max_grad_norm: 1.0,
        }
    }
}

/// A hyper-parameter that cannot work.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("ppo setting {name} = {value} is out of range: {reason}")]
pub struct PpoConfigError {
    pub name: &'static str,
    pub value: String,
    pub reason: &'static str,
}

impl PpoConfig {
    pub fn validate(&self) -> Result<(), PpoConfigError> {
        let bad = |name, value: String, reason| {
            Err(PpoConfigError {
                name,
                value,
                reason,
            })
        };
        if self.hidden.is_empty() || self.hidden.iter().any(|h| !(1..=4096).contains(h)) {
            return bad(
                "hidden",
                format!("{:?}", self.hidden),
                "needs 1+ layers of 1–4096 units",
            );
        }
        let unit = |name, v: f32, lo: f32, hi: f32| -> Result<(), PpoConfigError> {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                bad(name, v.to_string(), "outside its sensible range")
            }
        };
        unit("init_noise_std", self.init_noise_std, 1e-3, 10.0)?;
        unit("gamma", self.gamma, 0.0, 1.0)?;
        unit("lambda", self.lambda, 0.0, 1.0)?;
        unit("learning_rate", self.learning_rate, 1e-7, 1.0)?;
        unit("desired_kl", self.desired_kl, 1e-6, 1.0)?;
        unit("clip", self.clip, 1e-3, 1.0)?;
        unit("value_coef", self.value_coef, 0.0, 100.0)?;
        unit("entropy_coef", self.entropy_coef, 0.0, 1.0)?;
        unit("max_grad_norm", self.max_grad_norm, 1e-6, 1e6)?;
        for (name, v) in [
            ("steps_per_env", self.steps_per_env),
            ("epochs", self.epochs),
            ("minibatches", self.minibatches),
        ] {
            if !(1..=10_000).contains(&v) {
                return bad(name, v.to_string(), "must be within 1–10000");
            }
        }
        Ok(())
    }
}
