//! Job progress as an append-only event log per job: metrics lines of the trainer and status
//! changes. Subscribers read it by index, so a slow one waits instead of missing events.

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex, RwLock};

use ftcpg_schema::metrics::{METRICS_EVENT, MetricsLine, STATUS_EVENT};
use tokio::sync::watch;

pub use ftcpg_schema::metrics::{MetricsPoint, StatusChange};

/// The point of a line of a run's `metrics.jsonl` (either trainer's) in a job of
/// `total_steps`; `None` for a line that is neither.
pub fn metrics_point(line: &str, total_steps: u64) -> Option<MetricsPoint> {
    MetricsLine::parse(line).map(|l| MetricsPoint::of(&l, total_steps))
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
            name: METRICS_EVENT,
            data: serde_json::to_string(point).expect("metrics serialise"),
        }
    }

    pub fn status(change: &StatusChange) -> Self {
        Self {
            name: STATUS_EVENT,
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
        for point in text.lines().filter_map(|l| metrics_point(l, total_steps)) {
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
    use crate::records::JobStatus;

    /// Lines as the two trainers write them (a PPO iteration of runs/fault_FL, an epoch of
    /// a discriminator run) parse; others do not.
    #[test]
    fn both_trainers_metrics_lines_parse() {
        let ppo = r#"{"iteration":3000,"samples":18432000,"mean_step_reward":0.03450213,"episodes":1,"mean_episode_reward":31.557077,"mean_episode_steps":1000.0,"fall_rate":0.0,"tracking_rmse":[0.14110179,0.13332844,0.34357303],"loss":{"loss":-0.0017178342,"surrogate":-0.010305432,"value":0.0035675098,"entropy":-5.0200872,"kl":0.01365305,"clip_fraction":0.18896498},"learning_rate":0.00001,"mean_noise_std":0.21180218,"collect_seconds":1.8086875660000001,"learn_seconds":0.353915551,"wall_seconds":10356.061494488,"samples_per_second":2841.0205976781635}"#;
        let p = metrics_point(ppo, 6000).unwrap();
        assert_eq!(
            (p.step, p.reward.map(|r| r as f32)),
            (3000, Some(31.557077))
        );
        assert!((p.eta_seconds.unwrap() - 10356.061494488).abs() < 1e-6);
        assert!(p.tracking_rmse.is_some() && p.fall_rate == Some(0.0));
        let disc = r#"{"epoch":1,"train_loss":0.08,"wall_seconds":70.0,"validation":{"windows":10,"loss":0.04,"joint_accuracy":[0.9,1.0,0.95],"settled_joint_accuracy":[0.9,1.0,0.95],"settled_leg_accuracy":0.9,"settled_other_legs_faulty":0.0,"confusion":[],"sudden_faults":0,"sudden_detected":0,"detection_steps_mean":null,"detection_steps_median":null,"detection_steps_p95":null}}"#;
        let d = metrics_point(disc, 6).unwrap();
        assert_eq!((d.step, d.loss.map(|l| l as f32)), (1, Some(0.04)));
        assert!((d.accuracy.unwrap() - 0.95).abs() < 1e-6);
        assert!(metrics_point("{\"x\":1}", 3).is_none());
        assert!(metrics_point("{\"iteration\":", 3).is_none());
    }

    fn point(step: u64) -> MetricsPoint {
        MetricsPoint {
            step,
            total_steps: 10,
            ..MetricsPoint::default()
        }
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
