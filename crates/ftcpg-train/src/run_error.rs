//! The errors of a training run, and the `map_err` helpers that name the file an I/O error was on.

use std::path::Path;

use crate::checkpoint::CheckpointError;

#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    #[error("cannot write {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("cannot read {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    #[error("{0}")]
    Env(#[from] ftcpg_env::EnvConfigError),
    #[error(transparent)]
    Phase(#[from] crate::phase::PhaseError),
    #[error("{path} is corrupt: {reason}")]
    Curriculum { path: String, reason: String },
}

/// [`TrainError::Read`] of `path`, for `map_err`.
pub(crate) fn read_error(path: &Path) -> impl Fn(std::io::Error) -> TrainError + Copy + '_ {
    move |source| TrainError::Read {
        path: path.display().to_string(),
        source,
    }
}

/// [`TrainError::Io`] (a write) of `path`, for `map_err`.
pub(crate) fn io_error(path: &Path) -> impl Fn(std::io::Error) -> TrainError + Copy + '_ {
    move |source| TrainError::Io {
        path: path.display().to_string(),
        source,
    }
}
