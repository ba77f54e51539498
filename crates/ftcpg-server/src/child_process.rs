//! A job's child processes: `ftcpg` subcommands started in their own process group with their
//! output appended to the job's log, and the tail of the trainer's metrics file.

use std::path::Path;
use std::process::Stdio;

use tokio::io::{AsyncReadExt, AsyncSeekExt};
use tokio::process::Command;

use crate::progress::{MetricsPoint, metrics_point};
use crate::state::ServerState;

/// Reads whole new lines of the metrics file from `offset` on.
pub(crate) async fn tail(path: &Path, offset: &mut u64, total: u64) -> Vec<MetricsPoint> {
    let Ok(mut file) = tokio::fs::File::open(path).await else {
        return Vec::new();
    };
    if file.seek(std::io::SeekFrom::Start(*offset)).await.is_err() {
        return Vec::new();
    }
    let mut text = String::new();
    if file.read_to_string(&mut text).await.is_err() {
        return Vec::new();
    }
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    *offset += complete as u64;
    text[..complete]
        .lines()
        .filter_map(|l| metrics_point(l, total))
        .collect()
}

/// Spawns one of `ftcpg`'s subcommands for a job, output appended to its log.
pub(crate) fn spawn(
    state: &ServerState,
    id: &str,
    args: &[String],
) -> std::io::Result<tokio::process::Child> {
    let log_path = state.store.dir.job_log(id);
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log_path)?;
    let child = Command::new(&state.options.trainer)
        .args(args)
        .current_dir(state.store.dir.job(id))
        .stdin(Stdio::null())
        .stdout(log.try_clone()?)
        .stderr(log)
        .process_group(0)
        .kill_on_drop(false)
        .spawn()?;
    if let (Some(pid), Some(job)) = (child.id(), state.running().get_mut(id)) {
        job.pgid = Some(pid as i32);
        // Under the lock `stop_all` signals under: a child started as the stop began is
        // signalled here or there, never by neither.
        if state.is_stopping() {
            let _ = nix::sys::signal::killpg(
                nix::unistd::Pid::from_raw(pid as i32),
                nix::sys::signal::Signal::SIGINT,
            );
        }
    }
    Ok(child)
}

/// Runs a helper command (export, eval) to completion; its error names the command.
pub(crate) async fn run_step(
    state: &ServerState,
    id: &str,
    args: Vec<String>,
) -> Result<(), String> {
    let what = format!("ftcpg {}", args.join(" "));
    if state.is_stopping() {
        return Err(format!("`{what}` not started: the server is stopping"));
    }
    let mut child = spawn(state, id, &args).map_err(|e| format!("cannot start `{what}`: {e}"))?;
    let status = child.wait().await.map_err(|e| format!("`{what}`: {e}"))?;
    if state.cancel_requested(id) {
        return Err("cancelled".into());
    }
    status
        .success()
        .then_some(())
        .ok_or_else(|| format!("`{what}` failed ({status}); see the job's log"))
}

pub(crate) fn last_log_line(state: &ServerState, id: &str) -> String {
    let text = std::fs::read_to_string(state.store.dir.job_log(id)).unwrap_or_default();
    text.lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("no output")
        .chars()
        .take(500)
        .collect()
}
