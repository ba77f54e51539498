//! The HTTP API under `/api` and the playground's files at `/`.

mod auth;
mod jobs;
mod model_upload;
mod models;
mod openapi;

use std::sync::Arc;

use axum::Json;
use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::extract::rejection::{JsonRejection, QueryRejection};
use axum::http::{HeaderName, HeaderValue, Method, StatusCode, header};
use axum::routing::{get, post};
use tower_http::cors::{AllowOrigin, CorsLayer};

/// The SSE header a reconnecting EventSource sends (not among `http`'s constants).
pub const LAST_EVENT_ID: HeaderName = HeaderName::from_static("last-event-id");

use crate::error::ApiError;
use crate::state::ServerState;

pub use auth::Authorized;

pub type AppState = Arc<ServerState>;

/// Bodies of ordinary requests (JSON with a config inside), bytes.
const MAX_REQUEST_BYTES: usize = 256 * 1024;

/// The whole application: API, OpenAPI document and static playground; `own_origins` (the
/// server's address) may call the API cross-origin besides `--allow-origin`s.
pub fn router(state: AppState, own_origins: &[String]) -> Router {
    let upload_limit = state.options.max_upload_bytes;
    let api = Router::new()
        .route("/health", get(health))
        .route("/openapi.json", get(openapi::document))
        .route(
            "/models",
            get(models::list)
                .post(model_upload::upload)
                .layer(DefaultBodyLimit::max(upload_limit)),
        )
        .route("/models/{id}", get(models::get).delete(models::delete))
        .route("/models/{id}/nnef", get(models::download_nnef))
        .route("/models/{id}/onnx", get(models::download_onnx))
        .route("/models/{id}/interface", get(models::download_interface))
        .route("/presets", get(jobs::presets))
        .route("/jobs", get(jobs::list).post(jobs::create))
        .route("/jobs/{id}", get(jobs::get))
        .route("/jobs/{id}/cancel", post(jobs::cancel))
        .route("/jobs/{id}/resume", post(jobs::resume))
        .route("/jobs/{id}/logs", get(jobs::logs))
        .route("/jobs/{id}/events", get(jobs::events))
        .fallback(|| async {
            ApiError::not_found("no such API route (GET /api/openapi.json lists them)")
        })
        .layer(DefaultBodyLimit::max(MAX_REQUEST_BYTES));
    let mut app = Router::new().nest("/api", api);
    app = match &state.options.web_dir {
        Some(dir) => app.fallback_service(tower_http::services::ServeDir::new(dir)),
        None => app.fallback(|| async {
            (
                StatusCode::NOT_FOUND,
                "this server has no playground bundle (cargo xtask serve builds one)",
            )
        }),
    };
    app.layer(cors(&state, own_origins))
        .layer(tower_http::trace::TraceLayer::new_for_http())
        .with_state(state)
}

/// Cross-origin calls only from the listed origins (the server's own is added by `serve`).
fn cors(state: &ServerState, own_origins: &[String]) -> CorsLayer {
    let origins: Vec<HeaderValue> = state
        .options
        .allowed_origins
        .iter()
        .chain(own_origins)
        .filter_map(|o| HeaderValue::from_str(o).ok())
        .collect();
    CorsLayer::new()
        .allow_origin(AllowOrigin::list(origins))
        .allow_methods([Method::GET, Method::POST, Method::DELETE])
        .allow_headers([header::AUTHORIZATION, header::CONTENT_TYPE, LAST_EVENT_ID])
}

pub use ftcpg_schema::job::Health;

/// Liveness and a few counts.
#[utoipa::path(get, path = "/api/health", responses((status = 200, body = Health)))]
pub async fn health(axum::extract::State(state): axum::extract::State<AppState>) -> Json<Health> {
    Json(Health {
        status: "ok".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        models: state.store.with_models(<[_]>::len),
        jobs_running: state.store.count_jobs(|j| j.status.is_active()),
        jobs_queued: state
            .store
            .count_jobs(|j| j.status == crate::records::JobStatus::Queued),
    })
}

/// A malformed JSON body as a 400/415/422 with the parser's words.
pub fn json_error(rejection: &JsonRejection) -> ApiError {
    ApiError::new(
        rejection.status(),
        format!("bad JSON body: {}", rejection.body_text()),
    )
}

pub fn query_error(rejection: &QueryRejection) -> ApiError {
    ApiError::bad_request(format!("bad query: {}", rejection.body_text()))
}

/// A path id must have the exact shape the server makes, before it goes near a file name.
pub fn checked_id(kind: crate::data_dir::IdKind, id: &str) -> Result<(), ApiError> {
    if crate::data_dir::is_valid_id(kind, id) {
        Ok(())
    } else {
        let example = match kind {
            crate::data_dir::IdKind::Model => "m_0123456789abcdef",
            crate::data_dir::IdKind::Job => "j_0123456789abcdef",
        };
        let shown: String = id.chars().take(40).collect();
        Err(ApiError::bad_request(format!(
            "{shown:?} is not an id (ids look like {example})"
        )))
    }
}
