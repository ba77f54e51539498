//! The playground as a client of `ftcpg serve`: the server's models with their card figures,
//! loading one into the simulation, and training jobs followed over Server-Sent Events. In the
//! browser it talks to the page's own origin; natively, and on a static copy of the page, it
//! says there is no server and the bundled models are all there is.

use std::sync::{Arc, Mutex};

use serde::Deserialize;

/// A model as `GET /api/models` lists it.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct RemoteModel {
    pub id: String,
    pub name: String,
    pub kind: String,
    pub leg: Option<String>,
    #[serde(default)]
    pub figures: Figures,
}

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
pub struct Figures {
    pub survival_pct: Option<f64>,
    pub rmse_avg: Option<f64>,
    pub joint_accuracy: Option<f64>,
}

impl RemoteModel {
    /// "survival 100 %, RMSE 0.177" or "accuracy 98.7 %".
    pub fn figures_text(&self) -> String {
        let f = &self.figures;
        match (f.survival_pct, f.rmse_avg, f.joint_accuracy) {
            (Some(s), Some(r), _) => format!("survival {s:.0} %, RMSE {r:.3}"),
            (_, _, Some(a)) => format!("accuracy {:.1} %", a * 100.0),
            _ => "not evaluated".into(),
        }
    }
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct Preset {
    pub name: String,
    pub kind: Option<String>,
    pub config: String,
}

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
    pub status: String,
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
    /// Takes in one event of `GET /api/jobs/{id}/events`.
    pub fn apply(&mut self, event: &SseEvent) {
        let Ok(v) = serde_json::from_str::<serde_json::Value>(&event.data) else {
            return;
        };
        match event.name.as_str() {
            "metrics" => {
                let step = v["step"].as_f64().unwrap_or(0.0);
                self.events += 1;
                self.last_step = step;
                self.total_steps = v["total_steps"].as_u64().unwrap_or(self.total_steps);
                self.eta_seconds = v["eta_seconds"].as_f64();
                if let Some(r) = v["step_reward"].as_f64() {
                    self.reward.push([step, r]);
                }
                if let Some(a) = v["accuracy"].as_f64() {
                    self.accuracy.push([step, a]);
                }
                if let Some(rmse) = v["tracking_rmse"].as_array() {
                    let values: Vec<f64> =
                        rmse.iter().filter_map(serde_json::Value::as_f64).collect();
                    if !values.is_empty() {
                        self.rmse
                            .push([step, values.iter().sum::<f64>() / values.len() as f64]);
                    }
                }
                if self.status.is_empty() || self.status == "queued" {
                    self.status = "running".into();
                }
            }
            "status" => {
                self.status = v["status"].as_str().unwrap_or("?").to_owned();
                self.model_id = v["model_id"].as_str().map(str::to_owned);
                self.error = v["error"].as_str().map(str::to_owned);
            }
            _ => {}
        }
    }

    /// The last iteration (epoch) the stream reported.
    pub fn step(&self) -> f64 {
        self.last_step
    }
}

/// Whether the page has a server behind it.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Connection {
    #[default]
    Unknown,
    Checking,
    Online,
    Offline(String),
}

/// What the callbacks fill in and the UI reads.
#[derive(Debug, Default)]
pub struct Shared {
    pub connection: Connection,
    pub models: Vec<RemoteModel>,
    pub presets: Vec<Preset>,
    pub job: Option<FollowedJob>,
    /// Downloaded NNEF archives waiting to be installed: (model, bytes).
    pub downloads: Vec<(RemoteModel, Vec<u8>)>,
    pub message: Option<String>,
}

/// The Train panel's inputs and the shared state.
#[derive(Debug, Default)]
pub struct ServerClient {
    pub shared: Arc<Mutex<Shared>>,
    pub token: String,
    pub preset: usize,
    /// Overrides the preset's `run.iterations` (epochs for a discriminator); 0 keeps it.
    pub iterations: u64,
    pub max_minutes: f64,
}

pub(crate) fn lock(shared: &Arc<Mutex<Shared>>) -> std::sync::MutexGuard<'_, Shared> {
    shared.lock().unwrap_or_else(|e| e.into_inner())
}

impl ServerClient {
    /// The server's model of this name, as last listed.
    pub fn model_named(&self, name: &str) -> Option<RemoteModel> {
        lock(&self.shared)
            .models
            .iter()
            .find(|m| m.name == name)
            .cloned()
    }

    /// The model the followed job registered, once the model list has it.
    pub fn job_model(&self) -> Option<RemoteModel> {
        let s = lock(&self.shared);
        let id = s.job.as_ref()?.model_id.as_ref()?;
        s.models.iter().find(|m| &m.id == id).cloned()
    }

    /// Chooses the Train panel's preset by name; the error lists the presets there are.
    pub fn choose_preset(&mut self, name: &str) -> Result<(), String> {
        let s = lock(&self.shared);
        match s.presets.iter().position(|p| p.name == name) {
            Some(i) => {
                self.preset = i;
                Ok(())
            }
            None => Err(format!(
                "the server has no preset {name}; it has: {}",
                s.presets
                    .iter()
                    .map(|p| p.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        }
    }

    /// Asks `/api/health` once; then lists the models and presets.
    pub fn connect(&self, repaint: impl Fn() + Send + Sync + 'static) {
        {
            let mut s = lock(&self.shared);
            if s.connection != Connection::Unknown {
                return;
            }
            s.connection = Connection::Checking;
        }
        let shared = self.shared.clone();
        let repaint = Arc::new(repaint);
        crate::http::get("/api/health", move |result| {
            let online = result.and_then(|r| {
                serde_json::from_slice::<serde_json::Value>(&r)
                    .ok()
                    .filter(|v| v["status"] == "ok")
                    .map(|_| ())
                    .ok_or_else(|| "no ftcpg server behind this page".to_owned())
            });
            match online {
                Ok(()) => {
                    lock(&shared).connection = Connection::Online;
                    refresh(&shared, repaint.clone());
                }
                Err(e) => lock(&shared).connection = Connection::Offline(e),
            }
            repaint();
        });
    }

    pub fn refresh(&self, repaint: impl Fn() + Send + Sync + 'static) {
        refresh(&self.shared, Arc::new(repaint));
    }

    /// Downloads a model's NNEF; the app installs it when it arrives.
    pub fn load(&self, model: &RemoteModel, repaint: impl Fn() + Send + Sync + 'static) {
        let shared = self.shared.clone();
        let model = model.clone();
        lock(&shared).message = Some(format!("downloading {}…", model.name));
        crate::http::get(&format!("/api/models/{}/nnef", model.id), move |result| {
            let mut s = lock(&shared);
            match result {
                Ok(bytes) => s.downloads.push((model, bytes)),
                Err(e) => s.message = Some(format!("cannot download {}: {e}", model.name)),
            }
            repaint();
        });
    }

    /// Starts a job from the chosen preset and follows its event stream.
    pub fn start_job(&self, repaint: impl Fn() + Send + Sync + 'static) {
        let shared = self.shared.clone();
        let Some(preset) = lock(&shared).presets.get(self.preset).cloned() else {
            return;
        };
        let mut body = serde_json::json!({ "config": preset.config });
        if self.iterations > 0 {
            body["iterations"] = self.iterations.into();
        }
        if self.max_minutes > 0.0 {
            body["max_minutes"] = self.max_minutes.into();
        }
        let repaint = Arc::new(repaint);
        lock(&shared).message = Some(format!("starting a {} job…", preset.name));
        crate::http::post_json("/api/jobs", &body.to_string(), &self.token, move |result| {
            let job = result.and_then(|bytes| {
                serde_json::from_slice::<serde_json::Value>(&bytes).map_err(|e| e.to_string())
            });
            match job.as_ref().map(|v| v["id"].as_str()) {
                Ok(Some(id)) => {
                    let id = id.to_owned();
                    {
                        let mut s = lock(&shared);
                        s.message = None;
                        s.job = Some(FollowedJob {
                            id: id.clone(),
                            status: "queued".into(),
                            ..Default::default()
                        });
                    }
                    follow(&shared, &id, repaint.clone());
                }
                Ok(None) => {
                    lock(&shared).message = Some("the server answered without a job id".into())
                }
                Err(e) => lock(&shared).message = Some(format!("the job was refused: {e}")),
            }
            repaint();
        });
    }
}

fn refresh(shared: &Arc<Mutex<Shared>>, repaint: Arc<dyn Fn() + Send + Sync>) {
    let (a, r) = (shared.clone(), repaint.clone());
    crate::http::get("/api/models", move |result| {
        match result
            .and_then(|b| serde_json::from_slice::<Vec<RemoteModel>>(&b).map_err(|e| e.to_string()))
        {
            Ok(models) => lock(&a).models = models,
            Err(e) => lock(&a).message = Some(format!("cannot list the server's models: {e}")),
        }
        r();
    });
    let b = shared.clone();
    crate::http::get("/api/presets", move |result| {
        if let Ok(presets) = result
            .and_then(|b| serde_json::from_slice::<Vec<Preset>>(&b).map_err(|e| e.to_string()))
        {
            lock(&b).presets = presets;
        }
        repaint();
    });
}

fn follow(shared: &Arc<Mutex<Shared>>, id: &str, repaint: Arc<dyn Fn() + Send + Sync>) {
    let shared = shared.clone();
    let parser = Mutex::new(SseParser::default());
    crate::http::stream(&format!("/api/jobs/{id}/events"), move |chunk| {
        let mut s = lock(&shared);
        let Some(job) = s.job.as_mut() else {
            return;
        };
        match chunk {
            Ok(bytes) => {
                let events = parser
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .push(&bytes);
                let finished_now = events
                    .iter()
                    .any(|e| e.name == "status" && e.data.contains("\"succeeded\""));
                for e in &events {
                    job.apply(e);
                }
                if finished_now {
                    drop(s);
                    refresh(&shared, repaint.clone());
                }
            }
            Err(e) => job.error = Some(format!("lost the job's event stream: {e}")),
        }
        repaint();
    });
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
        let events = p.push(b"\"step_reward\":0.5}\n\nevent: status\r\ndata: {\"status\":\"succeeded\",\"model_id\":\"m_1\"}\r\n\r\n: keep-alive\n\n");
        assert_eq!(events.len(), 2);
        let mut job = FollowedJob::default();
        for e in &events {
            job.apply(e);
        }
        assert_eq!(job.reward, vec![[1.0, 0.5]]);
        assert_eq!(
            (job.status.as_str(), job.model_id.as_deref()),
            ("succeeded", Some("m_1"))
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
                r#"{"step":1,"total_steps":2,"step_reward":0.01,"reward":null,"tracking_rmse":null}"#,
            ),
            (
                2,
                r#"{"step":2,"total_steps":2,"step_reward":null,"reward":null,"accuracy":0.9}"#,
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

    #[test]
    fn model_figures_read_as_text() {
        let m: RemoteModel = serde_json::from_str(
            r#"{"id":"m_1","name":"h","kind":"healthy","leg":null,"figures":{"survival_pct":100.0,"rmse_avg":0.1770}}"#,
        )
        .unwrap();
        assert_eq!(m.figures_text(), "survival 100 %, RMSE 0.177");
    }
}
