//! The ftcpg server: the playground's files, a model registry and training jobs over HTTP.

mod api;
mod child_process;
mod data_dir;
mod db;
mod error;
mod job_spec;
mod models;
mod presets;
mod progress;
mod records;
mod registration;
mod state;
mod store;
mod supervisor;

use std::net::SocketAddr;
use std::sync::Arc;

pub use api::router;
pub use error::{ApiError, StoreError};
pub use records::{JobRecord, JobStatus, ModelKind, ModelRecord};
pub use state::{ServerOptions, ServerState};
pub use store::Store;

/// A server opened on its data folder, not yet listening.
#[derive(Debug, Clone)]
pub struct Server {
    pub state: Arc<ServerState>,
    /// True when the token was made now: print it once.
    pub new_token: bool,
    /// Shipped models registered at this start.
    pub registered: Vec<String>,
    /// Jobs found running from an earlier process, now interrupted.
    pub interrupted: Vec<String>,
}

impl Server {
    /// Opens the data folder and database, registers shipped models at first start and marks
    /// jobs of a previous process as interrupted. Starts no job yet.
    pub fn open(options: ServerOptions) -> Result<Self, StoreError> {
        let store = Store::open(&options.data_dir)?;
        let (token, new_token) = data_dir::load_or_create_token(&store.dir, options.token.clone())?;
        let registered = match &options.models_dir {
            Some(dir) => store.register_shipped(dir)?,
            None => Vec::new(),
        };
        let state = Arc::new(ServerState {
            store,
            progress: progress::ProgressHub::default(),
            options,
            token,
            wake: tokio::sync::Notify::new(),
            running: Default::default(),
        });
        let interrupted = supervisor::recover(&state)?;
        Ok(Self {
            state,
            new_token,
            registered,
            interrupted,
        })
    }

    /// Starts the job queue (needs a tokio runtime).
    pub fn start_queue(&self) {
        tokio::spawn(supervisor::run_queue(self.state.clone()));
    }

    pub fn token(&self) -> &str {
        &self.state.token
    }

    /// Serves on `listener` until the process ends; the server's own origin is allowed for CORS.
    pub async fn serve(self, listener: tokio::net::TcpListener) -> std::io::Result<()> {
        let addr: SocketAddr = listener.local_addr()?;
        let mut own = vec![format!("http://{addr}")];
        if addr.ip().is_loopback() {
            own.push(format!("http://localhost:{}", addr.port()));
        }
        self.start_queue();
        axum::serve(listener, router(self.state.clone(), &own)).await
    }
}

/// Opens the server, binds `addr`, calls `ready` with the bound address (to print the URL and
/// a new token) and serves until the process ends, on a tokio runtime of its own.
pub fn serve_blocking(
    options: ServerOptions,
    addr: SocketAddr,
    ready: impl FnOnce(&Server, SocketAddr),
) -> std::io::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let server = Server::open(options).map_err(std::io::Error::other)?;
        let listener = tokio::net::TcpListener::bind(addr).await?;
        ready(&server, listener.local_addr()?);
        server.serve(listener).await
    })
}
