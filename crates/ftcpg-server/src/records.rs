//! What the registry and the job queue keep about each model and job (stored in SQLite,
//! answered as JSON): the records are `ftcpg_schema`'s, which the playground reads too.

pub use ftcpg_schema::{JobRecord, JobStatus, ModelFigures, ModelKind, ModelRecord, ModelSource};

/// Seconds since the Unix epoch.
pub fn now() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}
