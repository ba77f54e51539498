//! A training job's Server-Sent Events: the byte stream split into events, and what they say
//! about the job (status, metrics curves, its model) as the server panel shows it.

use ftcpg_schema::JobStatus;
use ftcpg_schema::metrics::{METRICS_EVENT, MetricsPoint, STATUS_EVENT, StatusChange};

/// One SSE event: its name and data.
#[derive(Clone, Debug, PartialEq)]
pub struct SseEvent {
    pub name: String,
    pub data: String,
}

/// Splits a byte stream into SSE events (`event:`/`data:` lines, a blank line ends one).
#[derive(Debug, Default)]
pub struct SseParser {
    buffer: String,
}

impl SseParser {
    pub fn push(&mut self, bytes: &[u8]) -> Vec<SseEvent> {
        self.buffer.push_str(&String::from_utf8_lossy(bytes));
        self.buffer = self.buffer.replace("\r\n", "\n");
        let mut events = Vec::new();
        while let Some(end) = self.buffer.find("\n\n") {
            let block: String = self.buffer.drain(..end + 2).collect();
            let (mut name, mut data) = ("message".to_owned(), Vec::new());
            for line in block.lines() {
                if let Some(v) = line.strip_prefix("event:") {
                    name = v.trim().to_owned();
                } else if let Some(v) = line.strip_prefix("data:") {
                    data.push(v.strip_prefix(' ').unwrap_or(v).to_owned());
                }
            }
            if !data.is_empty() {
                events.push(SseEvent {
                    name,
                    data: data.join("\n"),
                });
            }
        }
        events
    }
}

/// A job started from the playground, as far as its stream has told.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FollowedJob {
    pub id: String,
    pub status: JobStatus,
    /// Metrics events received.
    pub events: usize,
    /// (step, mean reward per policy step), (step, mean tracking RMSE) for a policy and
    /// (step, mean settled joint accuracy) for a discriminator.
    pub reward: Vec<[f64; 2]>,
    pub rmse: Vec<[f64; 2]>,
    pub accuracy: Vec<[f64; 2]>,
    pub total_steps: u64,
    last_step: f64,
    pub eta_seconds: Option<f64>,
    pub model_id: Option<String>,
    pub error: Option<String>,
}

impl FollowedJob {
    /// A job the server has just accepted.
    pub fn queued(id: &str) -> Self {
        Self {
            id: id.to_owned(),
            status: JobStatus::Queued,
            ..Self::default()
        }
    }

    /// Takes in one event of `GET /api/jobs/{id}/events`; one whose data is not what its name
    /// says is dropped.
    pub fn apply(&mut self, event: &SseEvent) {
        match event.name.as_str() {
            METRICS_EVENT => {
                let Ok(point) = serde_json::from_str::<MetricsPoint>(&event.data) else {
                    return;
                };
                let step = point.step as f64;
                self.events += 1;
                self.last_step = step;
                self.total_steps = point.total_steps;
                self.eta_seconds = point.eta_seconds;
                if let Some(r) = point.step_reward {
                    self.reward.push([step, r]);
                }
                if let Some(a) = point.accuracy {
                    self.accuracy.push([step, a]);
                }
                if let Some(rmse) = point.mean_tracking_rmse() {
                    self.rmse.push([step, rmse]);
                }
                if self.status == JobStatus::Queued {
                    self.status = JobStatus::Running;
                }
            }
            STATUS_EVENT => {
                let Ok(change) = serde_json::from_str::<StatusChange>(&event.data) else {
                    return;
                };
                self.status = change.status;
                self.model_id = change.model_id;
                self.error = change.error;
            }
            _ => {}
        }
    }

    /// The last iteration (epoch) the stream reported.
    pub fn step(&self) -> f64 {
        self.last_step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sse_events_split_across_chunks_are_joined() {
        let mut p = SseParser::default();
        assert!(
            p.push(b"event: metrics\nid: 0\ndata: {\"step\":1,")
                .is_empty()
        );
        let events = p.push(b"\"total_steps\":2,\"step_reward\":0.5,\"wall_seconds\":1.0}\n\nevent: status\r\ndata: {\"status\":\"succeeded\",\"model_id\":\"m_1\",\"error\":null}\r\n\r\n: keep-alive\n\n");
        assert_eq!(events.len(), 2);
        let mut job = FollowedJob::default();
        for e in &events {
            job.apply(e);
        }
        assert_eq!(job.reward, vec![[1.0, 0.5]]);
        assert_eq!(
            (job.status, job.model_id.as_deref()),
            (JobStatus::Succeeded, Some("m_1"))
        );
    }

    /// A PPO run's first iterations end no episode: their events still count and move the step
    /// (the page once showed a finished two-iteration job as "0 metrics").
    #[test]
    fn metrics_without_episodes_still_count() {
        let mut job = FollowedJob::default();
        for (step, data) in [
            (
                1,
                r#"{"step":1,"total_steps":2,"step_reward":0.01,"reward":null,"tracking_rmse":null,"wall_seconds":1.0}"#,
            ),
            (
                2,
                r#"{"step":2,"total_steps":2,"step_reward":null,"reward":null,"accuracy":0.9,"wall_seconds":2.0}"#,
            ),
        ] {
            job.apply(&SseEvent {
                name: "metrics".into(),
                data: data.into(),
            });
            assert_eq!(job.step(), f64::from(step));
        }
        assert_eq!((job.events, job.total_steps), (2, 2));
        assert_eq!(job.reward, vec![[1.0, 0.01]]);
        assert_eq!(job.accuracy, vec![[2.0, 0.9]]);
        assert!(job.rmse.is_empty());
    }
}
