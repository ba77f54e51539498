//! Amending a resumed run's config: which keys may change between chunks, and the check.

use crate::config::{ConfigError, TrainConfig};

/// What a resumed run may change: how long it trains, what it is shown (commands included), its step sizes (to
/// fine-tune with smaller steps; the critic's own) and how many samples an iteration collects
/// and learns from in how many minibatches (to fine-tune with less noisy gradients), the
/// penalty for a fall and the tracking kernel's width (to fine-tune for safety or for tighter
/// tracking), whether robots see the discriminator's estimate and whether faults arrive
/// mid-episode (to fine-tune a π^f for sudden faults); not its networks, its discounting
/// (γ, λ), its epochs or its other rewards.
pub const AMENDABLE: [&str; 17] = [
    "run.iterations",
    "run.num_envs",
    "ppo.steps_per_env",
    "ppo.minibatches",
    "curriculum",
    "env.commands.single_axis_probability",
    "env.commands.single_axis_min_fraction",
    "env.commands.resample_seconds",
    "ppo.learning_rate",
    "ppo.schedule",
    "ppo.desired_kl",
    "critic",
    "env.rewards.termination",
    "env.rewards.tracking_sigma",
    "env.rewards.tracking_sigma_yaw_rate",
    "estimated_leg_state",
    "env.sudden_faults",
];

/// Dotted keys whose values differ between two TOML trees.
fn differing_keys(a: &toml::Value, b: &toml::Value, prefix: &str) -> Vec<String> {
    match (a, b) {
        (toml::Value::Table(ta), toml::Value::Table(tb)) => {
            let mut keys: Vec<&String> = ta.keys().chain(tb.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter()
                .flat_map(|k| {
                    let path = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    match (ta.get(k), tb.get(k)) {
                        (Some(x), Some(y)) => differing_keys(x, y, &path),
                        _ => vec![path],
                    }
                })
                .collect()
        }
        _ if a == b => Vec::new(),
        _ => vec![prefix.to_owned()],
    }
}

impl TrainConfig {
    /// `amended`, if it differs from this config only in [`AMENDABLE`] keys.
    pub fn amend(&self, amended: &TrainConfig) -> Result<TrainConfig, ConfigError> {
        let differ: Vec<String> = differing_keys(
            &toml::Value::try_from(self).expect("configs always serialise"),
            &toml::Value::try_from(amended).expect("configs always serialise"),
            "",
        )
        .into_iter()
        .filter(|key| {
            !AMENDABLE
                .iter()
                .any(|a| key == a || key.starts_with(&format!("{a}.")))
        })
        .collect();
        if !differ.is_empty() {
            return Err(ConfigError::Amendment {
                amendable: &AMENDABLE,
                differ,
            });
        }
        amended.validate()?;
        Ok(amended.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_resumed_run_takes_only_the_amendable_keys() {
        let phase_two = "[run]\nhealthy_model = \"h.nnef.tar\"\n[env]\nfaults = { leg = \"HR\" }\n";
        let stored = TrainConfig::from_toml(phase_two).unwrap();
        let with = format!("{phase_two}[curriculum]\nstart_iteration = 7\n");
        let mut amended = TrainConfig::from_toml(&with).unwrap();
        amended.run.iterations = 9;
        amended.env.commands.single_axis_probability = 0.3;
        amended.env.commands.single_axis_min_fraction = 0.5;
        amended.env.commands.resample_seconds = 5.0;
        let next = stored.amend(&amended).unwrap();
        assert_eq!(next.run.iterations, 9);
        assert_eq!(next.env.commands.single_axis_probability, 0.3);
        assert_eq!(next.env.commands.single_axis_min_fraction, 0.5);
        assert_eq!(next.env.commands.resample_seconds, 5.0);
        assert_eq!(next.curriculum.unwrap().start_iteration, 7);

        amended.ppo.learning_rate = 5e-6;
        amended.ppo.schedule = ftcpg_learn::ppo::Schedule::Fixed;
        amended.ppo.desired_kl = 0.002;
        assert_eq!(stored.amend(&amended).unwrap().ppo, amended.ppo);

        amended.run.num_envs = 512;
        amended.ppo.steps_per_env = 48;
        amended.ppo.minibatches = 8;
        let next = stored.amend(&amended).unwrap();
        assert_eq!(
            (
                next.run.num_envs,
                next.ppo.steps_per_env,
                next.ppo.minibatches
            ),
            (512, 48, 8)
        );

        amended.env.rewards.termination = -5.0;
        amended.env.rewards.tracking_sigma = 0.1;
        amended.env.rewards.tracking_sigma_yaw_rate = Some(0.25);
        let rewards = stored.amend(&amended).unwrap().env.rewards;
        assert_eq!(
            (
                rewards.termination,
                rewards.tracking_sigma,
                rewards.tracking_sigma_yaw_rate
            ),
            (-5.0, 0.1, Some(0.25))
        );
        assert!(!stored.to_toml().contains("tracking_sigma_yaw_rate"));

        let sudden = ftcpg_env::SuddenFaults::default();
        amended.env.sudden_faults = Some(sudden);
        assert_eq!(
            stored.amend(&amended).unwrap().env.sudden_faults,
            Some(sudden)
        );
        let from_toml =
            TrainConfig::from_toml(&format!("{phase_two}[env.sudden_faults]\nshare = 0.3\n"))
                .unwrap();
        assert_eq!(from_toml.env.sudden_faults.unwrap().share, 0.3);
        assert_eq!(
            TrainConfig::from_toml(&from_toml.to_toml()).unwrap(),
            from_toml
        );

        amended.ppo.epochs = 2;
        amended.env.decimation = 2;
        amended.env.rewards.tracking_vx = 1.5;
        let err = stored.amend(&amended).unwrap_err().to_string();
        assert!(
            err.ends_with("these differ: env.decimation, env.rewards.tracking_vx, ppo.epochs"),
            "{err}"
        );

        let err = TrainConfig::from_toml("[curriculum]\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("curriculum") && err.contains("phase 2"),
            "{err}"
        );
        let err =
            TrainConfig::from_toml(&format!("{phase_two}[curriculum]\nuniform_share = 2.0\n"))
                .unwrap_err()
                .to_string();
        assert!(err.contains("curriculum.uniform_share"), "{err}");
    }
}
