//! What every handler and the job queue share.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Mutex;

use crate::progress::ProgressHub;
use crate::store::Store;

/// `ftcpg serve`'s settings.
#[derive(Clone, Debug)]
pub struct ServerOptions {
    pub data_dir: PathBuf,
    /// Model folders registered at first start (the repository's `models/`).
    pub models_dir: Option<PathBuf>,
    /// Config presets offered to the playground (the repository's `configs/`).
    pub configs_dir: Option<PathBuf>,
    /// The playground bundle served at `/`.
    pub web_dir: Option<PathBuf>,
    /// The `ftcpg` executable that jobs run (`ftcpg train`, `export`, `eval`).
    pub trainer: PathBuf,
    /// Jobs that train at the same time.
    pub max_running_jobs: usize,
    /// Robots per leg state when a finished job's policy is evaluated.
    pub eval_robots: u32,
    /// The largest model upload, bytes.
    pub max_upload_bytes: usize,
    /// The bearer token; `None`: the one in the data folder, made at first start.
    pub token: Option<String>,
    /// Origins allowed to call the API from a browser besides the server's own.
    pub allowed_origins: Vec<String>,
}

impl ServerOptions {
    /// Defaults for a data folder, with `trainer` running jobs.
    pub fn new(data_dir: PathBuf, trainer: PathBuf) -> Self {
        Self {
            data_dir,
            models_dir: None,
            configs_dir: None,
            web_dir: None,
            trainer,
            max_running_jobs: 1,
            eval_robots: 10,
            max_upload_bytes: 32 * 1024 * 1024,
            token: None,
            allowed_origins: Vec::new(),
        }
    }
}

/// A job whose process this server started.
#[derive(Debug, Clone, Copy)]
pub struct RunningJob {
    /// The process group of its current child (trainer, export or eval).
    pub pgid: Option<i32>,
    pub cancel_requested: bool,
}

#[derive(Debug)]
pub struct ServerState {
    pub store: Store,
    pub progress: ProgressHub,
    pub options: ServerOptions,
    pub token: String,
    /// Wakes the queue when a job is added, resumed or cancelled.
    pub wake: tokio::sync::Notify,
    pub running: Mutex<HashMap<String, RunningJob>>,
    /// Set when the server is asked to stop: no job starts, and those running end interrupted.
    pub stopping: std::sync::atomic::AtomicBool,
}

impl ServerState {
    pub fn running(&self) -> std::sync::MutexGuard<'_, HashMap<String, RunningJob>> {
        self.running.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Whether the job's cancel was asked for while it runs.
    pub fn cancel_requested(&self, id: &str) -> bool {
        self.running().get(id).is_some_and(|j| j.cancel_requested)
    }

    pub fn is_stopping(&self) -> bool {
        self.stopping.load(std::sync::atomic::Ordering::SeqCst)
    }
}
