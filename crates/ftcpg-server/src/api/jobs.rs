//! `/api/jobs`: training jobs from a TOML config, their logs and a live metrics stream; and
//! `/api/presets`, the configs a user can start from.

use std::convert::Infallible;
use std::sync::Arc;
use std::time::Duration;

use axum::Json;
use axum::extract::rejection::JsonRejection;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::IntoResponse;
use axum::response::sse::{Event, KeepAlive, Sse};
use futures_util::Stream;
use utoipa::ToSchema;

use super::{AppState, Authorized, LAST_EVENT_ID, checked_id, json_error};
use crate::data_dir::{IdKind, new_id, write_atomic};
use crate::error::{ApiError, ErrorBody};
use crate::job_spec;
use crate::models::NNEF_FILE;
use crate::progress::{EventLog, StatusChange};
use crate::records::{JobRecord, JobStatus, now};
use crate::supervisor::cancel_running;

/// The last part of a log that `GET /logs` returns, bytes.
const LOG_TAIL_BYTES: usize = 1024 * 1024;

pub use ftcpg_schema::{NewJob, Preset};

/// The config presets this server offers: those its configs folder's `presets.toml` lists,
/// each complete (`extends` resolved), so that it can be sent back as a job's config.
#[utoipa::path(get, path = "/api/presets", responses((status = 200, body = Vec<Preset>),
    (status = 500, body = ErrorBody)))]
pub async fn presets(State(state): State<AppState>) -> Result<Json<Vec<Preset>>, ApiError> {
    let Some(dir) = state.options.configs_dir.clone() else {
        return Ok(Json(Vec::new()));
    };
    let files = tokio::task::spawn_blocking(move || crate::presets::read_presets(&dir))
        .await
        .map_err(|e| ApiError::internal("reading the presets stopped", e))?;
    let lookup = lookup(&state);
    Ok(Json(
        files
            .into_iter()
            .map(|p| {
                let kind = job_spec::parse(&p.config, &lookup).ok().map(|s| s.kind);
                Preset {
                    name: p.name,
                    description: p.description,
                    kind,
                    config: p.config,
                }
            })
            .collect(),
    ))
}

type Lookup = Box<dyn Fn(&str) -> Option<(crate::records::ModelRecord, std::path::PathBuf)> + Send>;

fn lookup(state: &AppState) -> Lookup {
    let state = state.clone();
    Box::new(move |name: &str| {
        let model = state
            .store
            .model_by_name(name)
            .or_else(|| state.store.model(name))?;
        let path = state.store.model_file(&model.id, NNEF_FILE);
        Some((model, path))
    })
}

/// Every job, oldest first.
#[utoipa::path(get, path = "/api/jobs", responses((status = 200, body = Vec<JobRecord>)))]
pub async fn list(State(state): State<AppState>) -> Json<Vec<JobRecord>> {
    Json(state.store.jobs())
}

fn find(state: &AppState, id: &str) -> Result<JobRecord, ApiError> {
    checked_id(IdKind::Job, id)?;
    state
        .store
        .job(id)
        .ok_or_else(|| ApiError::not_found(format!("no job {id}")))
}

#[utoipa::path(get, path = "/api/jobs/{id}", params(("id" = String, Path, pattern = "^j_[0-9a-f]{16}$", description = "A job id, as the server made it")),
    responses((status = 200, body = JobRecord), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn get(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<JobRecord>, ApiError> {
    find(&state, &id).map(Json)
}

/// Queues a training job. The config is checked as `ftcpg train` would check it, and its
/// model references resolved, before anything is written.
#[utoipa::path(post, path = "/api/jobs", request_body = NewJob, security(("token" = [])),
    responses((status = 201, body = JobRecord), (status = 400, body = ErrorBody), (status = 401, body = ErrorBody),
        (status = 413, body = ErrorBody), (status = 415, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn create(
    _auth: Authorized,
    State(state): State<AppState>,
    body: Result<Json<NewJob>, JsonRejection>,
) -> Result<(StatusCode, Json<JobRecord>), ApiError> {
    let Json(new) = body.map_err(|r| json_error(&r))?;
    if let Some(m) = new.max_minutes
        && !(m > 0.0 && m <= NewJob::MAX_MINUTES)
    {
        return Err(ApiError::unprocessable(format!(
            "max_minutes = {m}: must be within (0, {}]",
            NewJob::MAX_MINUTES
        )));
    }
    if let Some(n) = new.iterations
        && !(1..=NewJob::MAX_ITERATIONS).contains(&n)
    {
        return Err(ApiError::unprocessable(format!(
            "iterations = {n}: must be within 1..={}",
            NewJob::MAX_ITERATIONS
        )));
    }
    // Resolving model references and writing the job's folder, config and record touch the
    // disk (with fsyncs): off the async workers, so a slow disk stalls no other request.
    let writer = state.clone();
    let job = tokio::task::spawn_blocking(move || -> Result<JobRecord, ApiError> {
        let state = writer;
        let config = match new.iterations {
            Some(n) => {
                job_spec::with_iterations(&new.config, n).map_err(ApiError::unprocessable)?
            }
            None => new.config,
        };
        let spec = job_spec::parse(&config, &lookup(&state)).map_err(ApiError::unprocessable)?;
        let id = new_id(IdKind::Job);
        let dir = state.store.dir.job(&id);
        std::fs::create_dir_all(&dir).map_err(crate::error::StoreError::io(&dir))?;
        write_atomic(
            &state.store.dir.job_config(&id),
            spec.resolved_toml.as_bytes(),
        )?;
        let job = JobRecord {
            id,
            name: spec.name,
            kind: spec.kind,
            leg: spec.leg,
            status: JobStatus::Queued,
            config,
            max_minutes: new.max_minutes,
            created_at: now(),
            started_at: None,
            finished_at: None,
            step: 0,
            total_steps: spec.total_steps,
            model_id: None,
            error: None,
            attempts: 0,
            pid: None,
        };
        state.store.save_job(&job)?;
        Ok(job)
    })
    .await
    .map_err(|e| ApiError::internal("queueing the job stopped", e))??;
    state.wake.notify_one();
    Ok((StatusCode::CREATED, Json(job)))
}

/// Stops a job: a queued one at once, a running one with SIGINT to its process group (the
/// trainer saves a checkpoint), killed if it has not stopped after a grace period.
#[utoipa::path(post, path = "/api/jobs/{id}/cancel", params(("id" = String, Path, pattern = "^j_[0-9a-f]{16}$", description = "A job id, as the server made it")), security(("token" = [])),
    responses((status = 202, body = JobRecord), (status = 400, body = ErrorBody), (status = 401, body = ErrorBody), (status = 404, body = ErrorBody), (status = 409, body = ErrorBody)))]
pub async fn cancel(
    _auth: Authorized,
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<(StatusCode, Json<JobRecord>), ApiError> {
    let job = find(&state, &id)?;
    match job.status {
        JobStatus::Queued if !state.running().contains_key(&id) => {
            let job = state.store.update_job(&id, |j| {
                j.status = JobStatus::Cancelled;
                j.finished_at = Some(now());
                j.error = Some("cancelled before it started".into());
            })?;
            let job = job.ok_or_else(|| ApiError::not_found(format!("no job {id}")))?;
            let change = StatusChange {
                status: job.status,
                model_id: None,
                error: job.error.clone(),
            };
            state.progress.record_status(&id, &change);
            Ok((StatusCode::ACCEPTED, Json(job)))
        }
        JobStatus::Queued | JobStatus::Running | JobStatus::Evaluating => {
            cancel_running(&state, &id);
            Ok((StatusCode::ACCEPTED, Json(find(&state, &id)?)))
        }
        done => Err(ApiError::conflict(format!(
            "job {id} is already {}",
            done.as_str()
        ))),
    }
}

/// Queues an interrupted, cancelled or failed job again; it continues from its last checkpoint.
#[utoipa::path(post, path = "/api/jobs/{id}/resume", params(("id" = String, Path, pattern = "^j_[0-9a-f]{16}$", description = "A job id, as the server made it")), security(("token" = [])),
    responses((status = 202, body = JobRecord), (status = 400, body = ErrorBody), (status = 401, body = ErrorBody), (status = 404, body = ErrorBody), (status = 409, body = ErrorBody)))]
pub async fn resume(
    _auth: Authorized,
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<(StatusCode, Json<JobRecord>), ApiError> {
    let job = find(&state, &id)?;
    if !matches!(
        job.status,
        JobStatus::Interrupted | JobStatus::Cancelled | JobStatus::Failed
    ) {
        return Err(ApiError::conflict(format!(
            "job {id} is {}; only interrupted, cancelled or failed jobs resume",
            job.status.as_str()
        )));
    }
    state.store.update_job(&id, |j| {
        j.status = JobStatus::Queued;
        j.error = None;
        j.finished_at = None;
    })?;
    state.wake.notify_one();
    Ok((StatusCode::ACCEPTED, Json(find(&state, &id)?)))
}

/// The trainer's output (the last megabyte).
#[utoipa::path(get, path = "/api/jobs/{id}/logs", params(("id" = String, Path, pattern = "^j_[0-9a-f]{16}$", description = "A job id, as the server made it")),
    responses((status = 200, content_type = "text/plain", body = String), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn logs(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<impl IntoResponse, ApiError> {
    find(&state, &id)?;
    let bytes = tokio::fs::read(state.store.dir.job_log(&id))
        .await
        .unwrap_or_default();
    let tail = &bytes[bytes.len().saturating_sub(LOG_TAIL_BYTES)..];
    Ok((
        [(header::CONTENT_TYPE, "text/plain; charset=utf-8")],
        String::from_utf8_lossy(tail).into_owned(),
    ))
}

/// One event of a job's stream as an SSE client parses it (for the API document): `event`
/// names what `data` holds as JSON text, a `StatusChange` for `status` and a `MetricsPoint`
/// for `metrics` (both among the document's schemas).
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct JobEventFrame {
    #[schema(pattern = "^(status|metrics)$")]
    event: String,
    /// Counts from 0 over the job's events; sent back as `Last-Event-ID`, the stream continues
    /// after it.
    #[schema(pattern = "^[0-9]+$")]
    id: String,
    /// The payload, JSON.
    data: String,
}

/// Server-Sent Events: every metrics line (`event: metrics`) and status change
/// (`event: status`) from the job's start, then live ones; ends when the job finishes. Event
/// ids count from 0; `Last-Event-ID` continues after one.
#[utoipa::path(get, path = "/api/jobs/{id}/events", params(("id" = String, Path, pattern = "^j_[0-9a-f]{16}$", description = "A job id, as the server made it")),
    responses((status = 200, content_type = "text/event-stream", body = JobEventFrame), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn events(
    State(state): State<AppState>,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<Sse<impl Stream<Item = Result<Event, Infallible>>>, ApiError> {
    let job = find(&state, &id)?;
    let start = headers
        .get(LAST_EVENT_ID)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<usize>().ok())
        .map_or(0, |last| last + 1);
    let metrics = state
        .store
        .dir
        .job_run(&id)
        .join(ftcpg_schema::files::METRICS_FILE);
    let current = StatusChange {
        status: job.status,
        model_id: job.model_id.clone(),
        error: job.error.clone(),
    };
    let log = state
        .progress
        .get_or_load(&id, &metrics, job.total_steps, &current);
    Ok(Sse::new(event_stream(log, start))
        .keep_alive(KeepAlive::new().interval(Duration::from_secs(10))))
}

fn event_stream(log: Arc<EventLog>, start: usize) -> impl Stream<Item = Result<Event, Infallible>> {
    futures_util::stream::unfold((log, start), |(log, next)| async move {
        loop {
            if let Some(event) = log.get(next) {
                let sse = Event::default()
                    .event(event.name)
                    .id(next.to_string())
                    .data(event.data);
                return Some((Ok(sse), (log, next + 1)));
            }
            if log.is_closed() {
                return None;
            }
            log.wait_beyond(next).await;
        }
    })
}
