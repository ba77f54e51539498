//! The job queue: runs `ftcpg train` for each queued job as a child process in its own process
//! group, tails its metrics, then exports, evaluates and registers the result.

use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use nix::sys::signal::{Signal, killpg};
use nix::unistd::Pid;

use crate::child_process::{last_log_line, spawn, tail};
use crate::progress::{EventLog, JobEvent, StatusChange};
use crate::records::{JobRecord, JobStatus, now};
use crate::state::{RunningJob, ServerState};

/// How long a cancelled trainer gets to save its checkpoint before it is killed.
const CANCEL_GRACE: Duration = Duration::from_secs(20);
const TAIL_PERIOD: Duration = Duration::from_millis(200);

fn has_checkpoint(run: &Path) -> bool {
    run.join(ftcpg_schema::files::CHECKPOINT_FILE).exists()
        || run
            .join(ftcpg_schema::files::DISCRIMINATOR_CHECKPOINT_FILE)
            .exists()
}

/// Why a job that ran when its server stopped is interrupted (at the stop, or at the next
/// start when the server was killed).
const STOPPED_WHILE_RUNNING: &str =
    "the server stopped while the job ran; resume it to continue from its last checkpoint";

/// Marks jobs that were running when the server last stopped as interrupted, killing their
/// processes if they outlived it (checked by their command line naming the job's folder).
pub fn recover(state: &ServerState) -> Result<Vec<String>, crate::error::StoreError> {
    let mut interrupted = Vec::new();
    for job in state
        .store
        .jobs()
        .into_iter()
        .filter(|j| j.status.is_active())
    {
        if let Some(pid) = job.pid {
            let dir = state.store.dir.job(&job.id);
            let cmdline = std::fs::read(format!("/proc/{pid}/cmdline")).unwrap_or_default();
            if String::from_utf8_lossy(&cmdline).contains(dir.to_string_lossy().as_ref()) {
                let _ = killpg(Pid::from_raw(pid as i32), Signal::SIGKILL);
            }
        }
        state.store.update_job(&job.id, |j| {
            j.status = JobStatus::Interrupted;
            j.pid = None;
            j.finished_at = Some(now());
            j.error = Some(STOPPED_WHILE_RUNNING.into());
        })?;
        interrupted.push(job.id);
    }
    Ok(interrupted)
}

/// The queue's loop: starts the oldest queued jobs while fewer than the limit run.
pub async fn run_queue(state: Arc<ServerState>) {
    loop {
        if state.is_stopping() {
            return;
        }
        let running = state.running().len();
        let free = state.options.max_running_jobs.saturating_sub(running);
        let queued: Vec<JobRecord> = state
            .store
            .jobs()
            .into_iter()
            .filter(|j| j.status == JobStatus::Queued && !state.running().contains_key(&j.id))
            .take(free)
            .collect();
        for job in queued {
            state.running().insert(
                job.id.clone(),
                RunningJob {
                    pgid: None,
                    cancel_requested: false,
                },
            );
            let state = state.clone();
            tokio::spawn(async move {
                let id = job.id.clone();
                run_job(&state, job).await;
                state.running().remove(&id);
                state.wake.notify_one();
            });
        }
        let _ = tokio::time::timeout(Duration::from_secs(1), state.wake.notified()).await;
    }
}

/// The server's stop: no job starts any more; every running job's process group gets SIGINT
/// (the trainer saves a checkpoint and exits), and SIGKILL if it has not ended within the
/// grace period. Returns when every job's task has recorded it interrupted, or after the grace
/// period and a second for the records.
pub async fn stop_all(state: &Arc<ServerState>) {
    let groups: Vec<i32> = {
        // Under the lock `spawn` records a child's group under (see there).
        let running = state.running();
        state
            .stopping
            .store(true, std::sync::atomic::Ordering::SeqCst);
        running.values().filter_map(|j| j.pgid).collect()
    };
    for &pgid in &groups {
        let _ = killpg(Pid::from_raw(pgid), Signal::SIGINT);
    }
    let ended = async {
        while !state.running().is_empty() {
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    };
    if tokio::time::timeout(CANCEL_GRACE, ended).await.is_err() {
        let left: Vec<i32> = state.running().values().filter_map(|j| j.pgid).collect();
        for pgid in left {
            let _ = killpg(Pid::from_raw(pgid), Signal::SIGKILL);
        }
        tokio::time::sleep(Duration::from_secs(1)).await;
    }
}

/// Asks a job's process group to stop (SIGINT: the trainer saves a checkpoint), then kills it
/// after a grace period. Returns whether a process was signalled.
pub fn cancel_running(state: &Arc<ServerState>, id: &str) -> bool {
    let pgid = {
        let mut running = state.running();
        let Some(job) = running.get_mut(id) else {
            return false;
        };
        job.cancel_requested = true;
        job.pgid
    };
    if let Some(pgid) = pgid {
        let _ = killpg(Pid::from_raw(pgid), Signal::SIGINT);
        let state = state.clone();
        let id = id.to_owned();
        tokio::spawn(async move {
            tokio::time::sleep(CANCEL_GRACE).await;
            let still = state.running().get(&id).and_then(|j| j.pgid);
            if still == Some(pgid) {
                let _ = killpg(Pid::from_raw(pgid), Signal::SIGKILL);
            }
        });
    }
    true
}

fn set_status(state: &ServerState, log: &EventLog, id: &str, f: impl FnOnce(&mut JobRecord)) {
    match state.store.update_job(id, f) {
        Ok(Some(job)) => {
            log.push(JobEvent::status(&StatusChange {
                status: job.status,
                model_id: job.model_id.clone(),
                error: job.error.clone(),
            }));
            if job.status.is_finished() {
                log.close();
            }
        }
        Ok(None) => {}
        Err(e) => tracing::error!(job = %id, error = %e, "cannot record the job's status"),
    }
}

async fn run_job(state: &Arc<ServerState>, job: JobRecord) {
    let id = job.id.clone();
    // Cancelled between the queue's look and now, or the server is stopping (it stays queued).
    if state.is_stopping()
        || state
            .store
            .job(&id)
            .is_none_or(|j| j.status != JobStatus::Queued)
    {
        return;
    }
    let log = state.progress.start(&id);
    let run = state.store.dir.job_run(&id);
    let config = state.store.dir.job_config(&id);
    let mut args: Vec<String> = vec!["train".into()];
    if has_checkpoint(&run) {
        args.extend(["--resume".into(), run.display().to_string()]);
    } else {
        args.extend([
            "--config".into(),
            config.display().to_string(),
            "--out".into(),
            run.display().to_string(),
        ]);
    }
    if let Some(m) = job.max_minutes {
        args.extend(["--max-minutes".into(), m.to_string()]);
    }
    let mut child = match spawn(state, &id, &args) {
        Ok(child) => child,
        Err(e) => {
            set_status(state, &log, &id, |j| {
                j.status = JobStatus::Failed;
                j.error = Some(format!(
                    "cannot start the trainer {}: {e}",
                    state.options.trainer.display()
                ));
                j.finished_at = Some(now());
            });
            return;
        }
    };
    let pid = child.id();
    set_status(state, &log, &id, |j| {
        j.status = JobStatus::Running;
        j.pid = pid;
        j.started_at = Some(now());
        j.finished_at = None;
        j.error = None;
        j.attempts += 1;
    });
    let metrics = run.join(ftcpg_schema::files::METRICS_FILE);
    let (mut offset, mut step) = (0u64, job.step);
    let mut tick = tokio::time::interval(TAIL_PERIOD);
    let exit = loop {
        tokio::select! {
            status = child.wait() => break status,
            _ = tick.tick() => {
                let points = tail(&metrics, &mut offset, job.total_steps).await;
                if let Some(last) = points.last() {
                    step = last.step;
                    if let Err(e) = state.store.update_job(&id, |j| j.step = step) {
                        tracing::warn!(job = %id, error = %e, "cannot record the job's step");
                    }
                }
                for p in &points {
                    log.push_metrics(p);
                }
            }
        }
    };
    for p in tail(&metrics, &mut offset, job.total_steps).await {
        step = p.step;
        log.push_metrics(&p);
    }
    if let Err(e) = state.store.update_job(&id, |j| {
        j.step = step;
        j.pid = None;
    }) {
        tracing::warn!(job = %id, error = %e, "cannot record the job's last step");
    }
    let finished = |status: JobStatus, error: Option<String>| {
        move |j: &mut JobRecord| {
            j.status = status;
            j.error = error;
            j.finished_at = Some(now());
        }
    };
    // How the trainer ended, unless it ran to the end and the job goes on to evaluation.
    // A trainer the server's stop ended saved and exited, or was killed by a signal; one that
    // finished or failed on its own keeps that outcome.
    let stopped = |status: &std::process::ExitStatus| {
        use std::os::unix::process::ExitStatusExt;
        state.is_stopping() && (status.success() || status.signal().is_some())
    };
    let ended = if state.cancel_requested(&id) {
        Some((
            JobStatus::Cancelled,
            "cancelled; resume it to continue from its last checkpoint".to_owned(),
        ))
    } else {
        match exit {
            Ok(status) if status.success() && step >= job.total_steps => None,
            Ok(status) if stopped(&status) => {
                Some((JobStatus::Interrupted, STOPPED_WHILE_RUNNING.to_owned()))
            }
            Ok(status) if status.success() => Some((
                JobStatus::Interrupted,
                format!(
                    "stopped at step {step} of {} (its time limit); resume it to continue",
                    job.total_steps
                ),
            )),
            Ok(status) => Some((
                JobStatus::Failed,
                format!(
                    "the trainer failed ({status}): {}",
                    last_log_line(state, &id)
                ),
            )),
            Err(e) => Some((JobStatus::Failed, format!("lost the trainer: {e}"))),
        }
    };
    if let Some((status, error)) = ended {
        set_status(state, &log, &id, finished(status, Some(error)));
        return;
    }
    set_status(state, &log, &id, |j| j.status = JobStatus::Evaluating);
    match crate::registration::register(state, &job).await {
        Ok(model_id) => set_status(state, &log, &id, |j| {
            j.status = JobStatus::Succeeded;
            j.model_id = Some(model_id);
            j.finished_at = Some(now());
        }),
        Err(_) if state.is_stopping() => set_status(
            state,
            &log,
            &id,
            finished(JobStatus::Interrupted, Some(STOPPED_WHILE_RUNNING.into())),
        ),
        Err(_) if state.cancel_requested(&id) => {
            set_status(
                state,
                &log,
                &id,
                finished(
                    JobStatus::Cancelled,
                    Some("cancelled while evaluating".into()),
                ),
            );
        }
        Err(e) => set_status(state, &log, &id, finished(JobStatus::Failed, Some(e))),
    }
}
