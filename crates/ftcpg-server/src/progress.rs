//! Job progress as an append-only event log per job: metrics lines of the trainer and status
//! changes. Subscribers read it by index, so a slow one waits instead of missing events.

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex, RwLock};

use serde::Serialize;
use serde_json::Value;
use tokio::sync::watch;
use utoipa::ToSchema;

use crate::records::JobStatus;

/// One point of the training curve, from a line of the run's `metrics.jsonl`.
#[derive(Clone, Debug, PartialEq, Serialize, ToSchema)]
pub struct MetricsPoint {
    /// PPO iteration or discriminator epoch.
    pub step: u64,
    pub total_steps: u64,
    /// Mean reward per policy step of the iteration's batch (PPO, every iteration).
    pub step_reward: Option<f64>,
    /// Mean episode reward (PPO, when an episode ended).
    pub reward: Option<f64>,
    /// RMS tracking error of v_x, v_y, ω_z (PPO).
    pub tracking_rmse: Option<[f64; 3]>,
    pub fall_rate: Option<f64>,
    /// Validation loss and mean settled joint accuracy (discriminator).
    pub loss: Option<f64>,
    pub accuracy: Option<f64>,
    /// Training seconds so far, and the estimate of the rest at the rate so far.
    pub wall_seconds: f64,
    pub eta_seconds: Option<f64>,
}

impl MetricsPoint {
    /// Reads a metrics line of either trainer; `None` for a line that is neither.
    pub fn from_line(line: &str, total_steps: u64) -> Option<Self> {
        let v: Value = serde_json::from_str(line).ok()?;
        let step = v["iteration"].as_u64().or_else(|| v["epoch"].as_u64())?;
        let wall_seconds = v["wall_seconds"].as_f64().unwrap_or(0.0);
        let rmse = v["tracking_rmse"].as_array().and_then(|a| {
            let x: Vec<f64> = a.iter().filter_map(Value::as_f64).collect();
            <[f64; 3]>::try_from(x).ok()
        });
        let accuracy = v["validation"]["settled_joint_accuracy"]
            .as_array()
            .map(|a| a.iter().filter_map(Value::as_f64).sum::<f64>() / a.len().max(1) as f64);
        let eta_seconds = (step > 0)
            .then(|| wall_seconds / step as f64 * total_steps.saturating_sub(step) as f64);
        Some(Self {
            step,
            total_steps,
            step_reward: v["mean_step_reward"].as_f64(),
            reward: v["mean_episode_reward"].as_f64(),
            tracking_rmse: rmse,
            fall_rate: v["fall_rate"].as_f64(),
            loss: v["validation"]["loss"].as_f64(),
            accuracy,
            wall_seconds,
            eta_seconds,
        })
    }
}

/// A status change, with the model a finished job registered or why it failed.
#[derive(Clone, Debug, PartialEq, Serialize, ToSchema)]
pub struct StatusChange {
    pub status: JobStatus,
    pub model_id: Option<String>,
    pub error: Option<String>,
}

/// An event as sent over SSE: its name (`metrics` or `status`) and JSON data.
#[derive(Clone, Debug, PartialEq)]
pub struct JobEvent {
    pub name: &'static str,
    pub data: String,
}

impl JobEvent {
    pub fn metrics(point: &MetricsPoint) -> Self {
        Self {
            name: "metrics",
            data: serde_json::to_string(point).expect("metrics serialise"),
        }
    }

    pub fn status(change: &StatusChange) -> Self {
        Self {
            name: "status",
            data: serde_json::to_string(change).expect("status serialises"),
        }
    }
}

/// The events of one job and a counter that wakes subscribers.
#[derive(Debug)]
pub struct EventLog {
    events: RwLock<Vec<JobEvent>>,
    len: watch::Sender<usize>,
    /// Set once the job reached a finished status: no event follows.
    closed: watch::Sender<bool>,
    /// The last metrics step in the log: a line read twice is not sent twice.
    last_step: Mutex<Option<u64>>,
}

impl EventLog {
    fn new() -> Self {
        Self {
            events: RwLock::new(Vec::new()),
            len: watch::Sender::new(0),
            closed: watch::Sender::new(false),
            last_step: Mutex::new(None),
        }
    }

    /// Appends a metrics point unless the log already has that step or a later one.
    pub fn push_metrics(&self, point: &MetricsPoint) {
        let mut last = self.last_step.lock().unwrap_or_else(|e| e.into_inner());
        if last.is_none_or(|l| point.step > l) {
            *last = Some(point.step);
            self.push(JobEvent::metrics(point));
        }
    }

    pub fn push(&self, event: JobEvent) {
        let mut events = self.events.write().unwrap_or_else(|e| e.into_inner());
        events.push(event);
        self.len.send_replace(events.len());
    }

    pub fn close(&self) {
        self.closed.send_replace(true);
    }

    pub fn is_closed(&self) -> bool {
        *self.closed.borrow()
    }

    pub fn get(&self, index: usize) -> Option<JobEvent> {
        self.events
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(index)
            .cloned()
    }

    pub fn len(&self) -> usize {
        *self.len.borrow()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Waits until there are more than `seen` events or the log is closed.
    pub async fn wait_beyond(&self, seen: usize) {
        let mut len = self.len.subscribe();
        let mut closed = self.closed.subscribe();
        tokio::select! {
            _ = len.wait_for(|n| *n > seen) => {}
            _ = closed.wait_for(|c| *c) => {}
        }
    }
}

/// The logs of all jobs this process has seen.
#[derive(Debug, Default)]
pub struct ProgressHub {
    logs: Mutex<HashMap<String, Arc<EventLog>>>,
}

impl ProgressHub {
    /// The log of a job that (re)starts now: the open one its subscribers already follow, or
    /// a fresh one when the last attempt's log was closed.
    pub fn start(&self, job_id: &str) -> Arc<EventLog> {
        let mut logs = self.logs.lock().unwrap_or_else(|e| e.into_inner());
        match logs.get(job_id) {
            Some(log) if !log.is_closed() => log.clone(),
            _ => {
                let log = Arc::new(EventLog::new());
                logs.insert(job_id.to_owned(), log.clone());
                log
            }
        }
    }

    /// Appends a status change to a job's open log (a job cancelled before it started has no
    /// process to report it), closing the log when the status is final.
    pub fn record_status(&self, job_id: &str, change: &StatusChange) {
        let logs = self.logs.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(log) = logs.get(job_id).filter(|l| !l.is_closed()) {
            log.push(JobEvent::status(change));
            if change.status.is_finished() {
                log.close();
            }
        }
    }

    /// The log of a job. Built from its metrics file when this process has none, or only a
    /// closed one while the job is queued again: its curve so far and its status, closed when
    /// that status is final.
    pub fn get_or_load(
        &self,
        job_id: &str,
        metrics_file: &Path,
        total_steps: u64,
        current: &StatusChange,
    ) -> Arc<EventLog> {
        let mut logs = self.logs.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(log) = logs.get(job_id)
            && (!log.is_closed() || current.status.is_finished())
        {
            return log.clone();
        }
        let log = Arc::new(EventLog::new());
        let text = std::fs::read_to_string(metrics_file).unwrap_or_default();
        for point in text
            .lines()
            .filter_map(|l| MetricsPoint::from_line(l, total_steps))
        {
            log.push_metrics(&point);
        }
        let finished = current.status.is_finished();
        log.push(JobEvent::status(current));
        if finished {
            log.close();
        }
        logs.insert(job_id.to_owned(), log.clone());
        log
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_trainers_metrics_lines_parse() {
        let ppo = r#"{"iteration":4,"samples":100,"mean_step_reward":0.1,"mean_episode_reward":2.5,"fall_rate":0.25,"tracking_rmse":[0.1,0.2,0.3],"wall_seconds":8.0}"#;
        let p = MetricsPoint::from_line(ppo, 10).unwrap();
        assert_eq!(
            (p.step, p.step_reward, p.reward, p.eta_seconds),
            (4, Some(0.1), Some(2.5), Some(12.0))
        );
        assert_eq!(p.tracking_rmse, Some([0.1, 0.2, 0.3]));
        let disc = r#"{"epoch":1,"train_loss":0.08,"wall_seconds":70.0,"validation":{"loss":0.04,"settled_joint_accuracy":[0.9,1.0,0.95]}}"#;
        let d = MetricsPoint::from_line(disc, 6).unwrap();
        assert_eq!((d.step, d.loss), (1, Some(0.04)));
        assert!((d.accuracy.unwrap() - 0.95).abs() < 1e-12);
        assert!(MetricsPoint::from_line("{\"x\":1}", 3).is_none());
        assert!(MetricsPoint::from_line("{\"iteration\":", 3).is_none());
    }

    fn point(step: u64) -> MetricsPoint {
        MetricsPoint::from_line(&format!("{{\"iteration\":{step}}}"), 10).unwrap()
    }

    #[test]
    fn a_subscriber_of_a_queued_job_keeps_its_log_when_the_job_starts() {
        let hub = ProgressHub::default();
        let queued = StatusChange {
            status: JobStatus::Queued,
            model_id: None,
            error: None,
        };
        let early = hub.get_or_load("j_0123456789abcdef", Path::new("/nonexistent"), 10, &queued);
        let started = hub.start("j_0123456789abcdef");
        assert!(Arc::ptr_eq(&early, &started));
        started.push_metrics(&point(1));
        started.push_metrics(&point(1));
        started.push_metrics(&point(2));
        assert_eq!(early.len(), 3, "status + two distinct steps");
    }

    #[tokio::test]
    async fn a_waiting_subscriber_wakes_for_each_event_and_on_close() {
        let hub = ProgressHub::default();
        let log = hub.start("j_0123456789abcdef");
        let waiter = {
            let log = log.clone();
            tokio::spawn(async move {
                log.wait_beyond(0).await;
                log.len()
            })
        };
        log.push(JobEvent {
            name: "metrics",
            data: "{}".into(),
        });
        assert_eq!(waiter.await.unwrap(), 1);
        log.close();
        log.wait_beyond(5).await;
        assert!(log.is_closed());
    }
}
