//! Every route through `router(..).oneshot(..)`, bad input included: each answer has the right
//! status and a message, and a refused request writes nothing. The fixture is here; the routes'
//! tests are in `models`, `uploads`, `jobs` and `service`.

use std::path::{Path, PathBuf};

use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use ftcpg_server::{Server, ServerOptions, router};
use ftcpg_train::config::TrainConfig;
use http_body_util::BodyExt;
use serde_json::Value;
use tower::ServiceExt;

const TOKEN: &str = "test-token";

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

struct Fixture {
    _data: tempfile::TempDir,
    data_dir: PathBuf,
    app: axum::Router,
}

fn fixture_with(edit: impl FnOnce(&mut ServerOptions)) -> Fixture {
    let data = tempfile::tempdir().unwrap();
    let data_dir = data.path().to_path_buf();
    let mut options = ServerOptions::new(data_dir.clone(), PathBuf::from("/nonexistent/ftcpg"));
    options.models_dir = Some(repo("models"));
    options.configs_dir = Some(repo("configs"));
    options.token = Some(TOKEN.into());
    edit(&mut options);
    let server = Server::open(options).unwrap();
    let app = router(server.state.clone(), &[]);
    Fixture {
        _data: data,
        data_dir,
        app,
    }
}

fn fixture() -> Fixture {
    fixture_with(|_| {})
}

struct Answer {
    status: StatusCode,
    headers: axum::http::HeaderMap,
    body: Vec<u8>,
}

impl Answer {
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&self.body)))
    }

    fn error(&self) -> String {
        self.json()["error"]
            .as_str()
            .expect("an error message")
            .to_owned()
    }
}

impl Fixture {
    async fn send(&self, request: Request<Body>) -> Answer {
        let response = self.app.clone().oneshot(request).await.unwrap();
        let status = response.status();
        let headers = response.headers().clone();
        let body = response
            .into_body()
            .collect()
            .await
            .unwrap()
            .to_bytes()
            .to_vec();
        Answer {
            status,
            headers,
            body,
        }
    }

    async fn get(&self, uri: &str) -> Answer {
        self.send(Request::get(uri).body(Body::empty()).unwrap())
            .await
    }

    async fn post(
        &self,
        uri: &str,
        token: Option<&str>,
        content_type: &str,
        body: Vec<u8>,
    ) -> Answer {
        let mut request = Request::post(uri).header(header::CONTENT_TYPE, content_type);
        if let Some(t) = token {
            request = request.header(header::AUTHORIZATION, format!("Bearer {t}"));
        }
        self.send(request.body(Body::from(body)).unwrap()).await
    }

    async fn post_json(&self, uri: &str, body: Value) -> Answer {
        self.post(
            uri,
            Some(TOKEN),
            "application/json",
            body.to_string().into_bytes(),
        )
        .await
    }

    /// Everything stored: model folders and job folders.
    fn stored(&self) -> (usize, usize) {
        let count = |sub: &str| std::fs::read_dir(self.data_dir.join(sub)).unwrap().count();
        (count("models"), count("jobs"))
    }
}

fn shipped(name: &str, file: &str) -> Vec<u8> {
    std::fs::read(repo(&format!("models/{name}/{file}"))).unwrap()
}

async fn model_id(f: &Fixture, name: &str) -> String {
    let list = f.get("/api/models").await.json();
    list.as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == name)
        .unwrap_or_else(|| panic!("no model {name} in {list}"))["id"]
        .as_str()
        .unwrap()
        .to_owned()
}

mod jobs;
mod models;
mod service;
mod uploads;
