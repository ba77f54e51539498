//! `/api/models`: list, card, download, delete (upload: `model_upload`).

// utoipa's `params(..)` expands to paths that the workspace lint calls unnecessary.
#![allow(unused_qualifications)]

use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::{StatusCode, header};
use axum::response::IntoResponse;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

use super::{AppState, Authorized, checked_id, query_error};
use crate::data_dir::IdKind;
use crate::error::{ApiError, ErrorBody};
use crate::models::{INTERFACE_FILE, NNEF_FILE, ONNX_FILE};
use crate::records::{ModelKind, ModelRecord};

const LEGS: [&str; 4] = ["FL", "FR", "HL", "HR"];

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[serde(deny_unknown_fields)]
pub struct ListQuery {
    /// healthy, fault, discriminator, baseline, fault_any_leg or discriminator_any_leg.
    #[param(value_type = Option<ModelKind>)]
    pub kind: Option<String>,
    /// FL, FR, HL or HR.
    #[param(pattern = "^(FL|FR|HL|HR)$")]
    pub leg: Option<String>,
}

pub(super) fn parse_kind(text: &str) -> Result<ModelKind, ApiError> {
    ModelKind::parse(text).ok_or_else(|| {
        let kinds: Vec<&str> = ModelKind::ALL.iter().map(|k| k.as_str()).collect();
        ApiError::bad_request(format!("kind {text:?} is not one of {}", kinds.join(", ")))
    })
}

pub(super) fn parse_leg(text: &str) -> Result<String, ApiError> {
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
#[utoipa::path(get, path = "/api/models/{id}", params(("id" = String, Path, pattern = "^m_[0-9a-f]{16}$", description = "A model id, as the server made it")),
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
        if file == INTERFACE_FILE && e.kind() == std::io::ErrorKind::NotFound {
            return ApiError::not_found(format!("model {id} has no {INTERFACE_FILE}"));
        }
        ApiError::internal("cannot read the model", format!("{}: {e}", path.display()))
    })?;
    let disposition = format!("attachment; filename=\"{}-{file}\"", record.name);
    let content_type = if file == INTERFACE_FILE {
        "application/json"
    } else {
        "application/octet-stream"
    };
    Ok((
        [
            (header::CONTENT_TYPE, content_type.to_owned()),
            (header::CONTENT_DISPOSITION, disposition),
        ],
        bytes,
    ))
}

/// The NNEF archive (what the playground loads).
#[utoipa::path(get, path = "/api/models/{id}/nnef", params(("id" = String, Path, pattern = "^m_[0-9a-f]{16}$", description = "A model id, as the server made it")),
    responses((status = 200, content_type = "application/octet-stream", body = Vec<u8>), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn download_nnef(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<impl IntoResponse, ApiError> {
    download(&state, &id, NNEF_FILE).await
}

/// The model's `policy.json` (its inputs, outputs, joints, gains and rates), when it has one.
#[utoipa::path(get, path = "/api/models/{id}/interface", params(("id" = String, Path, pattern = "^m_[0-9a-f]{16}$", description = "A model id, as the server made it")),
    responses((status = 200, content_type = "application/json", body = Object), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn download_interface(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<impl IntoResponse, ApiError> {
    download(&state, &id, INTERFACE_FILE).await
}

/// The ONNX file, when the model has one.
#[utoipa::path(get, path = "/api/models/{id}/onnx", params(("id" = String, Path, pattern = "^m_[0-9a-f]{16}$", description = "A model id, as the server made it")),
    responses((status = 200, content_type = "application/octet-stream", body = Vec<u8>), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn download_onnx(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<impl IntoResponse, ApiError> {
    download(&state, &id, ONNX_FILE).await
}

/// Removes a model and its files.
#[utoipa::path(delete, path = "/api/models/{id}", params(("id" = String, Path, pattern = "^m_[0-9a-f]{16}$", description = "A model id, as the server made it")), security(("token" = [])),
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
