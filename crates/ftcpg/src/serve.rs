//! `ftcpg serve`: the playground, the model registry and training jobs over HTTP.

use std::io::Write;
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use ftcpg_server::ServerOptions;

#[derive(Args, Debug)]
pub struct ServeArgs {
    /// Address to listen on (127.0.0.1: this machine only).
    #[arg(long, default_value = "127.0.0.1")]
    pub host: IpAddr,
    /// Port; 0 picks a free one.
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Where models, jobs and the database live (default: $XDG_DATA_HOME/ftcpg or
    /// ~/.local/share/ftcpg).
    #[arg(long, env = "FTCPG_DATA_DIR")]
    pub data_dir: Option<PathBuf>,
    /// The playground bundle to serve at / (`cargo xtask build-web` writes target/playground).
    #[arg(long)]
    pub web_dir: Option<PathBuf>,
    /// Model folders registered at the first start.
    #[arg(long, default_value = "models")]
    pub models_dir: PathBuf,
    /// Config presets offered to the playground.
    #[arg(long, default_value = "configs")]
    pub configs_dir: PathBuf,
    /// The bearer token for writes and jobs (default: made at first start, kept in the data dir).
    #[arg(long, env = "FTCPG_TOKEN", hide_env_values = true)]
    pub token: Option<String>,
    /// Training jobs that run at once; with 0 jobs are accepted and queue, and none runs until
    /// a server with a limit starts (a registry only, or a client under test).
    #[arg(long, default_value_t = 1)]
    pub max_jobs: usize,
    /// Robots per leg state when a finished job's policy is evaluated.
    #[arg(long, default_value_t = 10)]
    pub eval_robots: u32,
    /// Largest model upload, MiB.
    #[arg(long, default_value_t = 32)]
    pub max_upload_mib: usize,
    /// Another origin allowed to call the API from a browser (repeatable).
    #[arg(long = "allow-origin")]
    pub allow_origins: Vec<String>,
}

fn default_data_dir() -> PathBuf {
    match (std::env::var_os("XDG_DATA_HOME"), std::env::var_os("HOME")) {
        (Some(xdg), _) if !xdg.is_empty() => PathBuf::from(xdg).join("ftcpg"),
        (_, Some(home)) => PathBuf::from(home).join(".local/share/ftcpg"),
        _ => PathBuf::from("ftcpg-data"),
    }
}

pub fn serve(args: &ServeArgs) -> Result<()> {
    let data_dir = args.data_dir.clone().unwrap_or_else(default_data_dir);
    let trainer = std::env::current_exe().context("cannot find the ftcpg executable for jobs")?;
    let mut options = ServerOptions::new(data_dir.clone(), trainer);
    options.models_dir = Some(args.models_dir.clone());
    options.configs_dir = Some(args.configs_dir.clone());
    options.web_dir = args.web_dir.clone();
    options.token = args.token.clone();
    options.max_running_jobs = args.max_jobs;
    options.eval_robots = args.eval_robots;
    options.max_upload_bytes = args.max_upload_mib.max(1) * 1024 * 1024;
    options.allowed_origins = args.allow_origins.clone();
    let addr = SocketAddr::new(args.host, args.port);
    ftcpg_server::serve_blocking(options, addr, |server, bound| {
        let mut out = std::io::stdout().lock();
        for name in &server.registered {
            let _ = writeln!(out, "registered shipped model {name}");
        }
        for id in &server.interrupted {
            let _ = writeln!(out, "job {id} was running when the server stopped: interrupted (POST /api/jobs/{id}/resume continues it)");
        }
        if server.new_token {
            let _ = writeln!(out, "new API token (kept in {}): {}", data_dir.join("token").display(), server.token());
        }
        let _ = writeln!(out, "data in {}", data_dir.display());
        let _ = writeln!(out, "ftcpg serve: listening on http://{bound}/");
        let _ = out.flush();
    })
    .with_context(|| format!("the server on {addr} stopped"))
}
