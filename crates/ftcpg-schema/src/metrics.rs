//! A run's `metrics.jsonl` (one line per PPO iteration or discriminator epoch, written by the
//! trainer, tailed by the server) and the events the server sends about a job over SSE
//! (`metrics` and `status`, read by the playground).

use serde::{Deserialize, Serialize};

use crate::eval::DiscriminatorReport;
use crate::job::JobStatus;

#[cfg(feature = "openapi")]
use utoipa::ToSchema;

/// What one PPO iteration measured.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct IterationStats {
    pub iteration: u64,
    pub samples: u64,
    /// Mean reward per policy step of the collected batch.
    pub mean_step_reward: f32,
    pub episodes: usize,
    pub mean_episode_reward: Option<f32>,
    pub mean_episode_steps: Option<f32>,
    pub fall_rate: Option<f32>,
    /// Mean RMS tracking error of v_x, v_y, ω_z over finished episodes.
    pub tracking_rmse: Option<[f32; 3]>,
    pub loss: LossStats,
    pub learning_rate: f32,
    #[serde(default)]
    pub mean_noise_std: f32,
    #[serde(default)]
    pub collect_seconds: f64,
    #[serde(default)]
    pub learn_seconds: f64,
}

/// PPO's losses, means over the minibatches.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LossStats {
    pub loss: f32,
    pub surrogate: f32,
    pub value: f32,
    pub entropy: f32,
    /// KL(old ‖ new), the adaptive learning rate's signal.
    pub kl: f32,
    /// Fraction of samples whose ratio was clipped.
    pub clip_fraction: f32,
}

/// A PPO run's metrics line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IterationLine {
    #[serde(flatten)]
    pub stats: IterationStats,
    /// Training seconds over every chunk so far.
    pub wall_seconds: f64,
    pub samples_per_second: f64,
}

/// A discriminator run's metrics line, one per finished epoch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochLine {
    pub epoch: u32,
    pub train_loss: f32,
    pub wall_seconds: f64,
    pub validation: DiscriminatorReport,
}

/// A line of `metrics.jsonl`, of either trainer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum MetricsLine {
    Iteration(Box<IterationLine>),
    Epoch(Box<EpochLine>),
}

impl MetricsLine {
    /// A line of `metrics.jsonl`; `None` for one that is neither trainer's (a line cut short
    /// by a crash, say).
    pub fn parse(line: &str) -> Option<Self> {
        serde_json::from_str(line).ok()
    }

    /// The iteration or epoch.
    pub fn step(&self) -> u64 {
        match self {
            MetricsLine::Iteration(l) => l.stats.iteration,
            MetricsLine::Epoch(l) => u64::from(l.epoch),
        }
    }

    pub fn wall_seconds(&self) -> f64 {
        match self {
            MetricsLine::Iteration(l) => l.wall_seconds,
            MetricsLine::Epoch(l) => l.wall_seconds,
        }
    }
}

/// The name of the SSE event that carries a [`MetricsPoint`].
pub const METRICS_EVENT: &str = "metrics";
/// The name of the SSE event that carries a [`StatusChange`].
pub const STATUS_EVENT: &str = "status";

/// One point of a job's training curve (the `metrics` event).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
pub struct MetricsPoint {
    /// PPO iteration or discriminator epoch.
    pub step: u64,
    pub total_steps: u64,
    /// Mean reward per policy step of the iteration's batch (PPO, every iteration).
    pub step_reward: Option<f64>,
    /// Mean episode reward (PPO, when an episode ended).
    pub reward: Option<f64>,
    /// RMS tracking error of v_x, v_y, ω_z (PPO).
    pub tracking_rmse: Option<[f64; 3]>,
    pub fall_rate: Option<f64>,
    /// Validation loss and mean settled joint accuracy (discriminator).
    pub loss: Option<f64>,
    pub accuracy: Option<f64>,
    /// Training seconds so far, and the estimate of the rest at the rate so far.
    pub wall_seconds: f64,
    pub eta_seconds: Option<f64>,
}

impl MetricsPoint {
    /// The point of a metrics line in a job of `total_steps`.
    pub fn of(line: &MetricsLine, total_steps: u64) -> Self {
        let (step, wall_seconds) = (line.step(), line.wall_seconds());
        let eta_seconds = (step > 0)
            .then(|| wall_seconds / step as f64 * total_steps.saturating_sub(step) as f64);
        let mut point = Self {
            step,
            total_steps,
            wall_seconds,
            eta_seconds,
            ..Self::default()
        };
        match line {
            MetricsLine::Iteration(l) => {
                let s = &l.stats;
                point.step_reward = Some(f64::from(s.mean_step_reward));
                point.reward = s.mean_episode_reward.map(f64::from);
                point.tracking_rmse = s.tracking_rmse.map(|r| r.map(f64::from));
                point.fall_rate = s.fall_rate.map(f64::from);
            }
            MetricsLine::Epoch(l) => {
                point.loss = Some(f64::from(l.validation.loss));
                point.accuracy = l.validation.mean_settled_joint_accuracy();
            }
        }
        point
    }

    /// The mean of the three tracking errors.
    pub fn mean_tracking_rmse(&self) -> Option<f64> {
        self.tracking_rmse.map(|r| r.iter().sum::<f64>() / 3.0)
    }
}

/// A job's status change (the `status` event), with the model a finished job registered or
/// why it failed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
pub struct StatusChange {
    pub status: JobStatus,
    pub model_id: Option<String>,
    pub error: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ppo_line_reads_back_and_gives_its_point() {
        let stats = IterationStats {
            iteration: 4,
            mean_step_reward: 0.5,
            tracking_rmse: Some([0.25, 0.5, 0.75]),
            ..IterationStats::default()
        };
        let line = MetricsLine::Iteration(Box::new(IterationLine {
            stats,
            wall_seconds: 8.0,
            samples_per_second: 100.0,
        }));
        let text = serde_json::to_string(&line).unwrap();
        assert!(
            text.contains("\"iteration\":4") && !text.contains("stats"),
            "{text}"
        );
        let back = MetricsLine::parse(&text).unwrap();
        assert_eq!(back, line);
        let point = MetricsPoint::of(&back, 10);
        assert_eq!((point.step, point.eta_seconds), (4, Some(12.0)));
        assert_eq!(point.mean_tracking_rmse(), Some(0.5));
        assert_eq!(point.step_reward, Some(0.5));
    }

    #[test]
    fn a_discriminator_line_gives_loss_and_accuracy() {
        let validation = DiscriminatorReport {
            windows: 2,
            loss: 0.25,
            joint_accuracy: vec![1.0; 3],
            settled_joint_accuracy: vec![1.0, 0.5, 0.75],
            settled_leg_accuracy: 0.5,
            settled_other_legs_faulty: 0.0,
            confusion: Vec::new(),
            sudden_faults: 0,
            sudden_detected: 0,
            detection_steps_mean: None,
            detection_steps_median: None,
            detection_steps_p95: None,
        };
        let text = serde_json::to_string(&EpochLine {
            epoch: 3,
            train_loss: 0.5,
            wall_seconds: 6.0,
            validation,
        })
        .unwrap();
        let point = MetricsPoint::of(&MetricsLine::parse(&text).unwrap(), 3);
        assert_eq!((point.step, point.eta_seconds), (3, Some(0.0)));
        assert_eq!((point.loss, point.accuracy), (Some(0.25), Some(0.75)));
        assert_eq!(point.step_reward, None);
    }

    #[test]
    fn a_line_cut_short_is_none() {
        assert_eq!(MetricsLine::parse("{\"iteration\":3,\"samp"), None);
        assert_eq!(MetricsLine::parse("{}"), None);
    }
}
