//! Why a model that a training phase loads (the frozen π^h, a π^f to start from, the
//! discriminator in the loop) was refused.

/// A model a phase loads, refused.
#[derive(Debug, thiserror::Error)]
pub enum PhaseError {
    #[error("the healthy policy {path}: {reason}")]
    HealthyPolicy { path: String, reason: String },
    #[error("the fault policy {path}: {reason}")]
    FaultPolicy { path: String, reason: String },
    #[error("the discriminator {path}: {reason}")]
    Discriminator { path: String, reason: String },
}
