//! The playground as a client of `ftcpg serve`: the server's models with their card figures,
//! loading one into the simulation, and training jobs followed over Server-Sent Events. In the
//! browser it talks to the page's own origin; natively, and on a static copy of the page, it
//! says there is no server and the bundled models are all there is.

use std::sync::{Arc, Mutex};

pub use crate::job_events::{FollowedJob, SseEvent, SseParser};
use ftcpg_schema::JobStatus;

pub use ftcpg_schema::{ModelFigures, ModelRecord, Preset};

/// "survival 100 %, RMSE 0.177" or "accuracy 98.7 %".
pub fn figures_text(f: &ModelFigures) -> String {
    match (f.survival_pct, f.rmse_avg, f.joint_accuracy) {
        (Some(s), Some(r), _) => format!("survival {s:.0} %, RMSE {r:.3}"),
        (_, _, Some(a)) => format!("accuracy {:.1} %", a * 100.0),
        _ => "not evaluated".into(),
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
    pub models: Vec<ModelRecord>,
    pub presets: Vec<Preset>,
    pub job: Option<FollowedJob>,
    /// Downloaded NNEF archives waiting to be installed: (model, bytes).
    pub downloads: Vec<(ModelRecord, Vec<u8>)>,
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
    pub fn model_named(&self, name: &str) -> Option<ModelRecord> {
        lock(&self.shared)
            .models
            .iter()
            .find(|m| m.name == name)
            .cloned()
    }

    /// The model the followed job registered, once the model list has it.
    pub fn job_model(&self) -> Option<ModelRecord> {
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
                serde_json::from_slice::<ftcpg_schema::Health>(&r)
                    .ok()
                    .filter(|h| h.status == "ok")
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
    pub fn load(&self, model: &ModelRecord, repaint: impl Fn() + Send + Sync + 'static) {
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
        let body = ftcpg_schema::NewJob {
            config: preset.config,
            iterations: (self.iterations > 0).then_some(self.iterations),
            max_minutes: (self.max_minutes > 0.0).then_some(self.max_minutes),
        };
        let body = serde_json::to_string(&body).expect("jobs serialise");
        let repaint = Arc::new(repaint);
        lock(&shared).message = Some(format!("starting a {} job…", preset.name));
        crate::http::post_json("/api/jobs", &body, &self.token, move |result| {
            let job = result.and_then(|bytes| {
                serde_json::from_slice::<ftcpg_schema::JobRecord>(&bytes)
                    .map_err(|e| format!("the server's answer is not a job: {e}"))
            });
            match job {
                Ok(job) => {
                    let id = job.id;
                    {
                        let mut s = lock(&shared);
                        s.message = None;
                        s.job = Some(FollowedJob::queued(&id));
                    }
                    follow(&shared, &id, repaint.clone());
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
            .and_then(|b| serde_json::from_slice::<Vec<ModelRecord>>(&b).map_err(|e| e.to_string()))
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
                let before = job.status;
                for e in &events {
                    job.apply(e);
                }
                let finished_now =
                    job.status == JobStatus::Succeeded && before != JobStatus::Succeeded;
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
    fn model_figures_read_as_text() {
        let m: ModelRecord = serde_json::from_str(
            r#"{"id":"m_1","name":"h","kind":"healthy","leg":null,"input_dim":73,"output_dim":12,"source":"shipped","job_id":null,"has_onnx":true,"figures":{"survival_pct":100.0,"rmse_avg":0.1770,"joint_accuracy":null,"command":null},"created_at":0}"#,
        )
        .unwrap();
        assert_eq!(figures_text(&m.figures), "survival 100 %, RMSE 0.177");
        let none = ModelFigures::default();
        assert_eq!(figures_text(&none), "not evaluated");
    }
}
