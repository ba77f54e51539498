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
            stopping: Default::default(),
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

    /// Serves on `listener` until `shutdown` completes, then stops the running jobs
    /// ([`Server::stop_jobs`]); the server's own origin is allowed for CORS.
    pub async fn serve(
        self,
        listener: tokio::net::TcpListener,
        shutdown: impl Future<Output = ()>,
    ) -> std::io::Result<()> {
        let addr: SocketAddr = listener.local_addr()?;
        let mut own = vec![format!("http://{addr}")];
        if addr.ip().is_loopback() {
            own.push(format!("http://localhost:{}", addr.port()));
        }
        self.start_queue();
        // Not axum's graceful shutdown: it waits for every connection to close, and a page
        // following a job keeps its event stream open for as long as the tab lives.
        tokio::select! {
            served = axum::serve(listener, router(self.state.clone(), &own)).into_future() => served,
            () = shutdown => {
                self.stop_jobs().await;
                Ok(())
            }
        }
    }

    /// Starts no more jobs and asks each running one to save a checkpoint and end (SIGINT to
    /// its process group, SIGKILL after a grace period); each ends interrupted, to resume later.
    pub async fn stop_jobs(&self) {
        supervisor::stop_all(&self.state).await;
    }
}

/// Opens the server, binds `addr`, calls `ready` with the bound address (to print the URL and
/// a new token) and serves until SIGINT or SIGTERM, on a tokio runtime of its own: then the
/// running jobs are stopped with a checkpoint and recorded as interrupted, so that neither a
/// Ctrl-C nor a service manager leaves trainers running without their server.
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
        let stop = stop_signal();
        ready(&server, listener.local_addr()?);
        server.serve(listener, stop).await
    })
}

/// SIGINT (Ctrl-C) or SIGTERM, the handlers installed now (inside the runtime, before the
/// address is printed); a second one while the jobs stop exits at once. A server that cannot
/// install them serves on without them, is stopped the hard way, and its next start marks its
/// jobs interrupted.
fn stop_signal() -> impl Future<Output = ()> {
    use tokio::signal::unix::{SignalKind, signal};
    let handlers = (
        signal(SignalKind::interrupt()),
        signal(SignalKind::terminate()),
    );
    async move {
        match handlers {
            (Ok(mut int), Ok(mut term)) => {
                tokio::select! {
                    _ = int.recv() => {}
                    _ = term.recv() => {}
                }
                tracing::info!("asked to stop: stopping the running jobs");
                tokio::spawn(async move {
                    tokio::select! {
                        _ = int.recv() => {}
                        _ = term.recv() => {}
                    }
                    std::process::exit(130);
                });
            }
            (Err(e), _) | (_, Err(e)) => {
                tracing::warn!(error = %e, "cannot handle SIGINT/SIGTERM; jobs are not stopped with the server");
                std::future::pending::<()>().await;
            }
        }
    }
}
