//! What the registry and the job queue keep about each model and job (stored in SQLite,
//! answered as JSON).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// What a model is for; it fixes the input and output sizes a model must have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// π^h: s^h (73) → CPG modulation (12).
    Healthy,
    /// π^f: s^f (106) → CPG offsets and residual joint positions (24).
    Fault,
    /// The leg-state discriminator: 10 × s^h (730) → 3 joints × 3 states (9).
    Discriminator,
    /// Any other policy on s^h, for comparison (73 → 12).
    Baseline,
    /// π^f for any leg (beyond the paper): s^f_any (133, the whole robot's Z) → 24.
    FaultAnyLeg,
    /// The discriminator for any leg: 10 × s^h (730) → 12 joints × 3 states (36).
    DiscriminatorAnyLeg,
}

impl ModelKind {
    pub const ALL: [ModelKind; 6] = [
        ModelKind::Healthy,
        ModelKind::Fault,
        ModelKind::Discriminator,
        ModelKind::Baseline,
        ModelKind::FaultAnyLeg,
        ModelKind::DiscriminatorAnyLeg,
    ];

    /// (inputs, outputs) of the network's [1, n] → [1, m] graph.
    pub fn dims(self) -> (usize, usize) {
        match self {
            ModelKind::Healthy | ModelKind::Baseline => (73, 12),
            ModelKind::Fault => (106, 24),
            ModelKind::Discriminator => (730, 9),
            ModelKind::FaultAnyLeg => (133, 24),
            ModelKind::DiscriminatorAnyLeg => (730, 36),
        }
    }

    /// Whether a model of this kind is of one leg (FL, FR, HL or HR) and so names it.
    pub fn has_leg(self) -> bool {
        matches!(self, ModelKind::Fault | ModelKind::Discriminator)
    }

    pub fn as_str(self) -> &'static str {
        match self {
            ModelKind::Healthy => "healthy",
            ModelKind::Fault => "fault",
            ModelKind::Discriminator => "discriminator",
            ModelKind::Baseline => "baseline",
            ModelKind::FaultAnyLeg => "fault_any_leg",
            ModelKind::DiscriminatorAnyLeg => "discriminator_any_leg",
        }
    }

    pub fn parse(text: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.as_str() == text)
    }
}

/// Where a model came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ModelSource {
    /// The repository's `models/`, registered at first start.
    Shipped,
    /// A training job of this server.
    Job,
    Upload,
}

/// The headline figures of a model's card, for lists and pickers.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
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

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum JobStatus {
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
        [
            JobStatus::Queued,
            JobStatus::Running,
            JobStatus::Evaluating,
            JobStatus::Succeeded,
            JobStatus::Failed,
            JobStatus::Cancelled,
            JobStatus::Interrupted,
        ]
        .into_iter()
        .find(|s| s.as_str() == text)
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

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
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
    #[serde(skip)]
    pub pid: Option<u32>,
}

/// Seconds since the Unix epoch.
pub fn now() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}
