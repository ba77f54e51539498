//! The OpenAPI document at `/api/openapi.json`.

use axum::Json;
use utoipa::openapi::security::{Http, HttpAuthScheme, SecurityScheme};
use utoipa::{Modify, OpenApi};

use super::{jobs, model_upload, models};

#[derive(OpenApi)]
#[openapi(
    info(
        title = "ftcpg server",
        description = "Model registry and training jobs of ftcpg. Reads are open; writes and jobs need `Authorization: Bearer <token>`."
    ),
    paths(
        super::health,
        models::list,
        models::get,
        models::download_nnef,
        models::download_onnx,
        models::download_interface,
        model_upload::upload,
        models::delete,
        jobs::presets,
        jobs::list,
        jobs::get,
        jobs::create,
        jobs::cancel,
        jobs::resume,
        jobs::logs,
        jobs::events,
    ),
    components(schemas(
        crate::progress::MetricsPoint,
        crate::progress::StatusChange,
    )),
    modifiers(&BearerToken)
)]
struct ApiDoc;

struct BearerToken;

impl Modify for BearerToken {
    fn modify(&self, openapi: &mut utoipa::openapi::OpenApi) {
        let components = openapi.components.get_or_insert_with(Default::default);
        components.add_security_scheme(
            "token",
            SecurityScheme::Http(Http::new(HttpAuthScheme::Bearer)),
        );
    }
}

pub async fn document() -> Json<utoipa::openapi::OpenApi> {
    Json(ApiDoc::openapi())
}
