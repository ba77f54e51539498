//! `/api/models`: list, card, download, upload (validated; ONNX converted to NNEF), delete.

// utoipa's `params(..)` expands to paths that the workspace lint calls unnecessary.
#![allow(unused_qualifications)]

use axum::Json;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{Path, Query, State};
use axum::http::{StatusCode, header};
use axum::response::IntoResponse;
use serde::{Deserialize, Serialize};
use serde_json::json;
use utoipa::{IntoParams, ToSchema};

use super::{AppState, Authorized, checked_id, query_error};
use crate::data_dir::{IdKind, is_valid_name};
use crate::error::{ApiError, ErrorBody};
use crate::models::{NNEF_FILE, ONNX_FILE, onnx_to_nnef, validate_nnef};
use crate::records::{ModelKind, ModelRecord, ModelSource, now};
use crate::store::NewModel;

const LEGS: [&str; 4] = ["FL", "FR", "HL", "HR"];

#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
pub struct ListQuery {
    /// healthy, fault, discriminator, baseline, fault_any_leg or discriminator_any_leg.
    pub kind: Option<String>,
    /// FL, FR, HL or HR.
    pub leg: Option<String>,
}

fn parse_kind(text: &str) -> Result<ModelKind, ApiError> {
    ModelKind::parse(text).ok_or_else(|| {
        let kinds: Vec<&str> = ModelKind::ALL.iter().map(|k| k.as_str()).collect();
        ApiError::bad_request(format!("kind {text:?} is not one of {}", kinds.join(", ")))
    })
}

fn parse_leg(text: &str) -> Result<String, ApiError> {
    LEGS.contains(&text)
        .then(|| text.to_owned())
        .ok_or_else(|| ApiError::bad_request(format!("leg {text:?} is not one of FL, FR, HL, HR")))
}

/// The registered models, oldest first, optionally of one kind and leg.
#[utoipa::path(get, path = "/api/models", params(ListQuery),
    responses((status = 200, body = Vec<ModelRecord>), (status = 400, body = ErrorBody)))]
pub async fn list(
    State(state): State<AppState>,
    query: Result<Query<ListQuery>, axum::extract::rejection::QueryRejection>,
) -> Result<Json<Vec<ModelRecord>>, ApiError> {
    let Query(q) = query.map_err(|r| query_error(&r))?;
    let kind = q.kind.as_deref().map(parse_kind).transpose()?;
    let leg = q.leg.as_deref().map(parse_leg).transpose()?;
    Ok(Json(state.store.with_models(|all| {
        all.iter()
            .filter(|m| kind.is_none_or(|k| m.kind == k))
            .filter(|m| leg.as_ref().is_none_or(|l| m.leg.as_ref() == Some(l)))
            .cloned()
            .collect()
    })))
}

fn find(state: &AppState, id: &str) -> Result<ModelRecord, ApiError> {
    checked_id(IdKind::Model, id)?;
    state
        .store
        .model(id)
        .ok_or_else(|| ApiError::not_found(format!("no model {id}")))
}

#[derive(Serialize, ToSchema)]
pub struct ModelDetail {
    #[serde(flatten)]
    pub record: ModelRecord,
    /// The model card as written by `ftcpg export` (and `ftcpg eval --update-card`).
    #[schema(value_type = Object)]
    pub card: serde_json::Value,
}

/// One model with its card.
#[utoipa::path(get, path = "/api/models/{id}", params(("id" = String, Path)),
    responses((status = 200, body = ModelDetail), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn get(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<ModelDetail>, ApiError> {
    let record = find(&state, &id)?;
    let card = state.store.card(&id)?;
    Ok(Json(ModelDetail { record, card }))
}

async fn download(
    state: &AppState,
    id: &str,
    file: &str,
) -> Result<impl IntoResponse + use<>, ApiError> {
    let record = find(state, id)?;
    if file == ONNX_FILE && !record.has_onnx {
        return Err(ApiError::not_found(format!("model {id} has no ONNX file")));
    }
    let path = state.store.model_file(id, file);
    let bytes = tokio::fs::read(&path).await.map_err(|e| {
        ApiError::internal("cannot read the model", format!("{}: {e}", path.display()))
    })?;
    let disposition = format!("attachment; filename=\"{}-{file}\"", record.name);
    Ok((
        [
            (header::CONTENT_TYPE, "application/octet-stream".to_owned()),
            (header::CONTENT_DISPOSITION, disposition),
        ],
        bytes,
    ))
}

/// The NNEF archive (what the playground loads).
#[utoipa::path(get, path = "/api/models/{id}/nnef", params(("id" = String, Path)),
    responses((status = 200, content_type = "application/octet-stream", body = Vec<u8>), (status = 404, body = ErrorBody)))]
pub async fn download_nnef(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<impl IntoResponse, ApiError> {
    download(&state, &id, NNEF_FILE).await
}

/// The ONNX file, when the model has one.
#[utoipa::path(get, path = "/api/models/{id}/onnx", params(("id" = String, Path)),
    responses((status = 200, content_type = "application/octet-stream", body = Vec<u8>), (status = 404, body = ErrorBody)))]
pub async fn download_onnx(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<impl IntoResponse, ApiError> {
    download(&state, &id, ONNX_FILE).await
}

#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
pub struct UploadQuery {
    /// healthy, fault, discriminator, baseline, fault_any_leg or discriminator_any_leg: fixes
    /// the sizes the model must have.
    pub kind: String,
    /// A new registry name: 1–64 of letters, digits, `_ - .`.
    pub name: String,
    /// The leg of a fault policy or discriminator of one leg.
    pub leg: Option<String>,
    /// nnef or onnx (default: recognised from the bytes).
    pub format: Option<String>,
}

/// tar archives carry `ustar` at byte 257; gzip starts with 1f 8b.
fn looks_like_nnef(bytes: &[u8]) -> bool {
    bytes.starts_with(&[0x1f, 0x8b]) || bytes.get(257..262) == Some(b"ustar")
}

/// Registers a model: the body is the NNEF archive or ONNX file. Nothing is stored unless
/// tract loads it with the kind's sizes.
#[utoipa::path(post, path = "/api/models", params(UploadQuery),
    request_body(content = Vec<u8>, content_type = "application/octet-stream"),
    security(("token" = [])),
    responses((status = 201, body = ModelRecord), (status = 400, body = ErrorBody), (status = 401, body = ErrorBody),
        (status = 409, body = ErrorBody), (status = 413, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn upload(
    _auth: Authorized,
    State(state): State<AppState>,
    query: Result<Query<UploadQuery>, axum::extract::rejection::QueryRejection>,
    body: Result<Bytes, BytesRejection>,
) -> Result<(StatusCode, Json<ModelRecord>), ApiError> {
    let Query(q) = query.map_err(|r| query_error(&r))?;
    let body = body.map_err(|e| {
        let status = e.status();
        let message = if status == StatusCode::PAYLOAD_TOO_LARGE {
            format!(
                "the model is larger than the limit of {} bytes",
                state.options.max_upload_bytes
            )
        } else {
            format!("cannot read the body: {}", e.body_text())
        };
        ApiError::new(status, message)
    })?;
    let kind = parse_kind(&q.kind)?;
    let leg = q.leg.as_deref().map(parse_leg).transpose()?;
    match (kind.has_leg(), &leg) {
        (true, None) => {
            return Err(ApiError::bad_request(format!(
                "a {} model is of one leg: name it with leg=FL, FR, HL or HR",
                kind.as_str()
            )));
        }
        (false, Some(_)) => {
            return Err(ApiError::bad_request(format!(
                "a {} model is of no one leg: leave out leg",
                kind.as_str()
            )));
        }
        _ => {}
    }
    if !is_valid_name(&q.name) {
        return Err(ApiError::bad_request(format!(
            "name {:?} must be 1–64 of letters, digits, `_`, `-`, `.` and not start with a dot",
            q.name.chars().take(80).collect::<String>()
        )));
    }
    if state.store.model_by_name(&q.name).is_some() {
        return Err(ApiError::conflict(format!(
            "a model named {:?} exists",
            q.name
        )));
    }
    if body.is_empty() {
        return Err(ApiError::bad_request(
            "the body is empty: send the model's bytes",
        ));
    }
    let onnx = match q.format.as_deref() {
        Some("nnef") => false,
        Some("onnx") => true,
        None => !looks_like_nnef(&body),
        Some(other) => {
            return Err(ApiError::bad_request(format!(
                "format {other:?} is not nnef or onnx"
            )));
        }
    };
    let bytes = body.to_vec();
    // tract's loading is CPU work of up to a second: keep it off the async workers.
    let checked =
        tokio::task::spawn_blocking(move || -> Result<(Vec<u8>, Option<Vec<u8>>), String> {
            if onnx {
                let nnef = onnx_to_nnef(&bytes, kind)?;
                validate_nnef(&nnef, kind)?;
                Ok((nnef, Some(bytes)))
            } else {
                validate_nnef(&bytes, kind)?;
                Ok((bytes, None))
            }
        })
        .await
        .map_err(|e| ApiError::internal("the upload check stopped", e))?;
    let (nnef, onnx_bytes) = checked.map_err(ApiError::unprocessable)?;
    let (input_dim, output_dim) = kind.dims();
    let mut files = vec![json!(["nnef", NNEF_FILE])];
    if onnx_bytes.is_some() {
        files.push(json!(["onnx", ONNX_FILE]));
    }
    let card = json!({
        "name": q.name, "kind": kind.as_str(), "leg": leg,
        "input_dim": input_dim, "output_dim": output_dim, "files": files,
        "uploaded": { "at": now(), "format": if onnx { "onnx (converted to NNEF by tract)" } else { "nnef" } },
    });
    let record = state.store.add_model(NewModel {
        name: q.name,
        record_source: ModelSource::Upload,
        job_id: None,
        leg,
        nnef,
        onnx: onnx_bytes,
        card,
        kind,
    })?;

    Ok((StatusCode::CREATED, Json(record)))
}

/// Removes a model and its files.
#[utoipa::path(delete, path = "/api/models/{id}", params(("id" = String, Path)), security(("token" = [])),
    responses((status = 204), (status = 400, body = ErrorBody), (status = 401, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn delete(
    _auth: Authorized,
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<StatusCode, ApiError> {
    find(&state, &id)?;
    if state.store.delete_model(&id)? {
        Ok(StatusCode::NO_CONTENT)
    } else {
        Err(ApiError::not_found(format!("no model {id}")))
    }
}
