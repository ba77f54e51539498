//! `POST /api/models`: an upload, validated against its kind's sizes, ONNX converted to NNEF.

// utoipa's `params(..)` expands to paths that the workspace lint calls unnecessary.
#![allow(unused_qualifications)]

use axum::Json;
use axum::body::Bytes;
use axum::extract::multipart::MultipartError;
use axum::extract::{FromRequest, Multipart, Query, Request, State};
use axum::http::{StatusCode, header};
use serde::Deserialize;
use utoipa::{IntoParams, ToSchema};

use super::models::{parse_kind, parse_leg};
use super::{AppState, Authorized, query_error};
use crate::data_dir::is_valid_name;
use crate::error::{ApiError, ErrorBody};
use crate::models::{
    INTERFACE_FILE, NNEF_FILE, ONNX_FILE, check_interface, onnx_to_nnef, validate_nnef,
};
use crate::records::{ModelKind, ModelRecord, ModelSource, now};
use crate::store::NewModel;
use ftcpg_schema::{ModelCard, Upload};

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[serde(deny_unknown_fields)]
pub struct UploadQuery {
    /// healthy, fault, discriminator, baseline, fault_any_leg or discriminator_any_leg: fixes
    /// the sizes the model must have.
    #[param(value_type = ModelKind)]
    pub kind: String,
    /// A new registry name: 1–64 of letters, digits, `_ - .`, not starting with a dot.
    #[param(pattern = "^[A-Za-z0-9_-][A-Za-z0-9_.-]{0,63}$")]
    pub name: String,
    /// The leg of a fault policy or discriminator of one leg.
    #[param(pattern = "^(FL|FR|HL|HR)$")]
    pub leg: Option<String>,
    /// nnef or onnx (default: recognised from the bytes).
    #[param(pattern = "^(nnef|onnx)$")]
    pub format: Option<String>,
}

/// The bytes of `POST /api/models`'s plain body (for the API document).
#[derive(ToSchema)]
#[schema(value_type = String, format = Binary)]
#[allow(dead_code)]
pub struct ModelBytes(Vec<u8>);

/// The form `POST /api/models` also takes (for the API document).
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct UploadForm {
    /// The NNEF archive or ONNX file.
    #[schema(format = Binary)]
    model: Vec<u8>,
    /// Its `policy.json`, as `ftcpg export` writes it.
    #[schema(format = Binary)]
    policy: Option<Vec<u8>>,
}

/// tar archives carry `ustar` at byte 257; gzip starts with 1f 8b.
fn looks_like_nnef(bytes: &[u8]) -> bool {
    bytes.starts_with(&[0x1f, 0x8b]) || bytes.get(257..262) == Some(b"ustar")
}

/// Too large, cut off or not a form: the status the extractor chose and its reason.
fn body_error(status: StatusCode, text: &str, limit: usize) -> ApiError {
    let message = if status == StatusCode::PAYLOAD_TOO_LARGE {
        format!("the model is larger than the limit of {limit} bytes")
    } else {
        format!("cannot read the body: {text}")
    };
    ApiError::new(status, message)
}

/// The model's bytes and the `policy.json` sent with it: the body itself, or the `model` and
/// `policy` fields of a `multipart/form-data` body.
async fn read_upload(request: Request, limit: usize) -> Result<(Bytes, Option<Bytes>), ApiError> {
    let is_form = request
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|t| t.starts_with("multipart/form-data"));
    if !is_form {
        let body = Bytes::from_request(request, &())
            .await
            .map_err(|e| body_error(e.status(), &e.body_text(), limit))?;
        return Ok((body, None));
    }
    let form_error = |e: MultipartError| body_error(e.status(), &e.body_text(), limit);
    let mut form = Multipart::from_request(request, &())
        .await
        .map_err(|e| body_error(e.status(), &e.body_text(), limit))?;
    let (mut model, mut policy) = (None, None);
    while let Some(field) = form.next_field().await.map_err(form_error)? {
        let name = field.name().unwrap_or_default().to_owned();
        let slot = match name.as_str() {
            "model" => &mut model,
            "policy" => &mut policy,
            _ => {
                return Err(ApiError::bad_request(format!(
                    "form field {:?} is not `model` (the NNEF or ONNX file) or `policy` (its policy.json)",
                    name.chars().take(40).collect::<String>()
                )));
            }
        };
        if slot.is_some() {
            return Err(ApiError::bad_request(format!(
                "the form has two `{name}` fields"
            )));
        }
        *slot = Some(field.bytes().await.map_err(form_error)?);
    }
    let model = model.ok_or_else(|| {
        ApiError::bad_request("the form has no `model` field: send the NNEF or ONNX file in it")
    })?;
    Ok((model, policy))
}

/// Registers a model: the body is the NNEF archive or ONNX file, or a `multipart/form-data`
/// form with the file as `model` and, optionally, its `policy.json` as `policy`, which must
/// match how ftcpg runs a model of the kind. Nothing is stored unless tract loads the model
/// with the kind's sizes.
#[utoipa::path(post, path = "/api/models", params(UploadQuery),
    request_body(content(
        (ModelBytes = "application/octet-stream"),
        (UploadForm = "multipart/form-data"),
    )),
    security(("token" = [])),
    responses((status = 201, body = ModelRecord), (status = 400, body = ErrorBody), (status = 401, body = ErrorBody),
        (status = 409, body = ErrorBody), (status = 413, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn upload(
    _auth: Authorized,
    State(state): State<AppState>,
    query: Result<Query<UploadQuery>, axum::extract::rejection::QueryRejection>,
    request: Request,
) -> Result<(StatusCode, Json<ModelRecord>), ApiError> {
    let Query(q) = query.map_err(|r| query_error(&r))?;
    let (body, interface) = read_upload(request, state.options.max_upload_bytes).await?;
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
    let interface = interface.map(|b| b.to_vec());
    if let Some(json) = &interface {
        check_interface(json, kind, leg.as_deref()).map_err(ApiError::unprocessable)?;
    }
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
    let mut files = vec![("nnef", NNEF_FILE)];
    if onnx_bytes.is_some() {
        files.push(("onnx", ONNX_FILE));
    }
    if interface.is_some() {
        files.push(("interface", INTERFACE_FILE));
    }
    let card = ModelCard {
        name: q.name.clone(),
        kind,
        // `parse_leg` checked it.
        leg: leg.as_deref().and_then(|l| l.parse().ok()),
        input_dim,
        output_dim,
        layout: None,
        fault_outputs: ftcpg_schema::FaultOutputs::All,
        files: files
            .into_iter()
            .map(|(role, file)| (role.to_owned(), file.to_owned()))
            .collect(),
        git_revision: None,
        training: None,
        config: None,
        averaged: Vec::new(),
        evaluations: Vec::new(),
        validation: None,
        uploaded: Some(Upload {
            at: now(),
            format: if onnx {
                "onnx (converted to NNEF by tract)"
            } else {
                "nnef"
            }
            .to_owned(),
        }),
    };
    let record = state.store.add_model(NewModel {
        name: q.name,
        record_source: ModelSource::Upload,
        job_id: None,
        leg,
        nnef,
        onnx: onnx_bytes,
        interface,
        card,
        kind,
    })?;

    Ok((StatusCode::CREATED, Json(record)))
}
