//! What the server's API answers and the playground reads: model and job records, job
//! status, error bodies and the health check.

use serde::{Deserialize, Serialize};

use crate::kind::ModelKind;

#[cfg(feature = "openapi")]
use utoipa::ToSchema;

/// Where a model came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum ModelSource {
    /// The repository's `models/`, registered at first start.
    Shipped,
    /// A training job of this server.
    Job,
    Upload,
}

/// The headline figures of a model's card, for lists and pickers.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
pub struct ModelFigures {
    /// Mean survival over the evaluated leg states, % (policies).
    pub survival_pct: Option<f64>,
    /// Mean RMSE of (v_x, v_y, ω_z) averaged over the evaluated leg states (policies).
    pub rmse_avg: Option<f64>,
    /// Mean per-joint accuracy on settled validation windows, 0–1 (discriminators).
    pub joint_accuracy: Option<f64>,
    /// The command that produced the figures (for a π^f of any leg, evaluated once per leg,
    /// the last of the four).
    pub command: Option<String>,
}

/// A registered model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
pub struct ModelRecord {
    /// `m_` and 16 hex digits, made by the server.
    pub id: String,
    pub name: String,
    pub kind: ModelKind,
    /// FL, FR, HL or HR for fault policies and discriminators of one leg; none for those of
    /// any leg.
    pub leg: Option<String>,
    pub input_dim: usize,
    pub output_dim: usize,
    pub source: ModelSource,
    /// The job that trained it.
    pub job_id: Option<String>,
    pub has_onnx: bool,
    pub figures: ModelFigures,
    /// Seconds since the Unix epoch.
    pub created_at: u64,
}

/// Where a job is in its life.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum JobStatus {
    #[default]
    Queued,
    Running,
    /// Training finished; exporting and evaluating.
    Evaluating,
    Succeeded,
    Failed,
    Cancelled,
    /// The server stopped while it ran, or it hit its time limit: resumable.
    Interrupted,
}

impl JobStatus {
    pub const ALL: [JobStatus; 7] = [
        JobStatus::Queued,
        JobStatus::Running,
        JobStatus::Evaluating,
        JobStatus::Succeeded,
        JobStatus::Failed,
        JobStatus::Cancelled,
        JobStatus::Interrupted,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            JobStatus::Queued => "queued",
            JobStatus::Running => "running",
            JobStatus::Evaluating => "evaluating",
            JobStatus::Succeeded => "succeeded",
            JobStatus::Failed => "failed",
            JobStatus::Cancelled => "cancelled",
            JobStatus::Interrupted => "interrupted",
        }
    }

    pub fn parse(text: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.as_str() == text)
    }

    /// Whether a process of the job may be alive.
    pub fn is_active(self) -> bool {
        matches!(self, JobStatus::Running | JobStatus::Evaluating)
    }

    pub fn is_finished(self) -> bool {
        matches!(
            self,
            JobStatus::Succeeded
                | JobStatus::Failed
                | JobStatus::Cancelled
                | JobStatus::Interrupted
        )
    }
}

/// A training job.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
pub struct JobRecord {
    /// `j_` and 16 hex digits, made by the server.
    pub id: String,
    /// `run.name` of the config.
    pub name: String,
    /// The kind of model the job trains.
    pub kind: ModelKind,
    pub leg: Option<String>,
    pub status: JobStatus,
    /// The TOML config as submitted.
    pub config: String,
    /// Stop each chunk (with a checkpoint) after this many minutes.
    pub max_minutes: Option<f64>,
    pub created_at: u64,
    pub started_at: Option<u64>,
    pub finished_at: Option<u64>,
    /// Iterations (PPO) or epochs (discriminator) done, and the config's total.
    pub step: u64,
    pub total_steps: u64,
    /// The model it registered when it succeeded.
    pub model_id: Option<String>,
    pub error: Option<String>,
    /// How many times the job was (re)started.
    pub attempts: u32,
    /// The server's child process while the job runs; not part of the API.
    #[serde(skip)]
    pub pid: Option<u32>,
}

/// `POST /api/jobs`: a training job to queue.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
#[serde(deny_unknown_fields)]
pub struct NewJob {
    /// The TOML config, as for `ftcpg train --config` (see GET /api/presets). Model references
    /// such as `run.healthy_model` name registry models: `models/<name>/policy.nnef.tar`,
    /// a name, or an id.
    pub config: String,
    /// Stop each chunk after this many minutes (resumable), at most [`NewJob::MAX_MINUTES`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(exclusive_minimum = 0, maximum = 100000))]
    pub max_minutes: Option<f64>,
    /// Replaces the config's `run.iterations` (`discriminator.epochs` for a discriminator),
    /// 1 to [`NewJob::MAX_ITERATIONS`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(minimum = 1, maximum = 1000000000))]
    pub iterations: Option<u64>,
}

impl NewJob {
    /// The largest `max_minutes` (the API document repeats it: a test compares them).
    pub const MAX_MINUTES: f64 = 100_000.0;
    /// The largest `iterations`.
    pub const MAX_ITERATIONS: u64 = 1_000_000_000;
}

/// A config the server offers to train from (`GET /api/presets`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
pub struct Preset {
    /// The file name without `.toml`.
    pub name: String,
    /// What it is for, in one line (from the folder's `presets.toml`).
    #[serde(default)]
    pub description: Option<String>,
    /// What it trains, when the server can tell.
    #[serde(default)]
    pub kind: Option<ModelKind>,
    /// The complete TOML text (`extends` resolved), to send back as a job's config.
    pub config: String,
}

/// The body of every error answer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
pub struct ErrorBody {
    /// What went wrong, in words.
    pub error: String,
}

/// `GET /api/health`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(ToSchema))]
pub struct Health {
    /// Always `ok` when the server answers.
    pub status: String,
    pub version: String,
    pub models: usize,
    pub jobs_running: usize,
    pub jobs_queued: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_serialise_as_their_names() {
        for s in JobStatus::ALL {
            assert_eq!(
                serde_json::to_string(&s).unwrap(),
                format!("\"{}\"", s.as_str())
            );
            assert_eq!(JobStatus::parse(s.as_str()), Some(s));
            assert!(s.is_active() != s.is_finished() || s == JobStatus::Queued);
        }
    }

    #[test]
    fn a_new_job_leaves_out_what_it_does_not_set_and_refuses_unknown_keys() {
        let job = NewJob {
            config: "[run]\n".into(),
            iterations: Some(2),
            ..NewJob::default()
        };
        let text = serde_json::to_string(&job).unwrap();
        assert_eq!(text, r#"{"config":"[run]\n","iterations":2}"#);
        assert_eq!(serde_json::from_str::<NewJob>(&text).unwrap(), job);
        let e = serde_json::from_str::<NewJob>(r#"{"config":"","epochs":2}"#).unwrap_err();
        assert!(e.to_string().contains("unknown field `epochs`"), "{e}");
    }
}
