//! Every route through `router(..).oneshot(..)`, bad input included: each answer has the right
//! status and a message, and a refused request writes nothing.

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

#[tokio::test]
async fn health_and_the_openapi_document() {
    let f = fixture();
    let health = f.get("/api/health").await;
    assert_eq!(health.status, StatusCode::OK);
    assert_eq!(health.json()["status"], "ok");
    let doc = f.get("/api/openapi.json").await.json();
    for path in [
        "/api/models",
        "/api/models/{id}/nnef",
        "/api/jobs",
        "/api/jobs/{id}/events",
    ] {
        assert!(doc["paths"][path].is_object(), "{path} missing");
    }
    assert!(doc["components"]["securitySchemes"]["token"].is_object());
    // What the server refuses, the document says (a schema-driven fuzzer relies on it): every
    // id has the server's shape and a malformed one answers 400; query parameters are in the
    // query; the job request's bounds are the server's.
    for (path, item) in doc["paths"].as_object().unwrap() {
        for (method, op) in item.as_object().unwrap() {
            let params = op["parameters"].as_array().cloned().unwrap_or_default();
            for p in &params {
                let name = p["name"].as_str().unwrap();
                let place = if path.contains(&format!("{{{name}}}")) {
                    "path"
                } else {
                    "query"
                };
                assert_eq!(p["in"], place, "{method} {path} {name}");
            }
            if path.contains("{id}") {
                let id = params.iter().find(|p| p["name"] == "id").unwrap();
                let prefix = if path.starts_with("/api/jobs") {
                    "j"
                } else {
                    "m"
                };
                assert_eq!(
                    id["schema"]["pattern"],
                    format!("^{prefix}_[0-9a-f]{{16}}$")
                );
                assert!(
                    op["responses"]["400"].is_object(),
                    "{method} {path}: no 400"
                );
            }
        }
    }
    let new_job = &doc["components"]["schemas"]["NewJob"]["properties"];
    assert_eq!(
        new_job["max_minutes"]["maximum"],
        ftcpg_schema::NewJob::MAX_MINUTES
    );
    assert_eq!(
        new_job["iterations"]["maximum"],
        ftcpg_schema::NewJob::MAX_ITERATIONS
    );
    let missing = f.get("/api/nothing").await;
    assert_eq!(missing.status, StatusCode::NOT_FOUND);
    assert!(missing.error().contains("no such API route"));
}

#[tokio::test]
async fn shipped_models_are_listed_filtered_and_downloadable() {
    let f = fixture();
    let all = f.get("/api/models").await.json();
    let names: Vec<&str> = all
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    for name in [
        "healthy",
        "fault_FL",
        "discriminator_FL",
        "fault_any_leg",
        "discriminator_any_leg",
    ] {
        assert!(names.contains(&name), "{names:?}");
    }
    let faults = f.get("/api/models?kind=fault&leg=FL").await.json();
    assert!(
        faults
            .as_array()
            .unwrap()
            .iter()
            .all(|m| m["kind"] == "fault" && m["leg"] == "FL")
    );
    assert!(faults[0]["figures"]["survival_pct"].as_f64().unwrap() > 99.0);
    assert!(
        f.get("/api/models?kind=fault&leg=HR")
            .await
            .json()
            .as_array()
            .unwrap()
            .iter()
            .all(|m| m["leg"] == "HR")
    );
    for (uri, words) in [
        ("/api/models?kind=bogus", "kind \"bogus\""),
        ("/api/models?leg=XX", "leg \"XX\""),
        ("/api/models?colour=red", "bad query"),
    ] {
        let a = f.get(uri).await;
        assert_eq!(a.status, StatusCode::BAD_REQUEST, "{uri}");
        assert!(a.error().contains(words), "{uri}: {}", a.error());
    }
    let id = model_id(&f, "healthy").await;
    let detail = f.get(&format!("/api/models/{id}")).await.json();
    assert_eq!(detail["card"]["input_dim"], 73);
    let nnef = f.get(&format!("/api/models/{id}/nnef")).await;
    assert_eq!(nnef.status, StatusCode::OK);
    assert_eq!(nnef.body, shipped("healthy", "policy.nnef.tar"));
    assert_eq!(
        f.get(&format!("/api/models/{id}/onnx")).await.body,
        shipped("healthy", "policy.onnx")
    );
}

#[tokio::test]
async fn traversal_looking_and_unknown_ids_are_refused() {
    let f = fixture();
    for uri in [
        "/api/models/..%2F..%2Fetc%2Fpasswd",
        "/api/models/m_../nnef",
        "/api/models/healthy/nnef",
        "/api/jobs/..%2Fjobs",
        "/api/jobs/j_0123456789ABCDEF/logs",
    ] {
        let a = f.get(uri).await;
        assert!(
            a.status == StatusCode::BAD_REQUEST || a.status == StatusCode::NOT_FOUND,
            "{uri}: {}",
            a.status
        );
        assert!(!a.error().is_empty());
    }
    let a = f.get("/api/models/..%2F..%2Fetc%2Fpasswd").await;
    assert!(a.error().contains("is not an id"), "{}", a.error());
    let a = f.get("/api/models/m_0123456789abcdef").await;
    assert_eq!(a.status, StatusCode::NOT_FOUND);
    assert!(a.error().contains("no model"));
}

#[tokio::test]
async fn uploads_need_the_token_and_are_validated_before_anything_is_stored() {
    let f = fixture_with(|o| o.max_upload_bytes = 4 * 1024 * 1024);
    let nnef = shipped("healthy", "policy.nnef.tar");
    let before = f.stored();
    let uri = "/api/models?kind=healthy&name=mine";
    let octet = "application/octet-stream";
    let no_token = f.post(uri, None, octet, nnef.clone()).await;
    assert_eq!(no_token.status, StatusCode::UNAUTHORIZED);
    assert!(no_token.error().contains("Bearer"));
    assert_eq!(
        f.post(uri, Some("wrong"), octet, nnef.clone()).await.status,
        StatusCode::UNAUTHORIZED
    );
    let cases: Vec<(String, Vec<u8>, StatusCode, &str)> = vec![
        (
            "/api/models?kind=fault&leg=FL&name=x".into(),
            nnef.clone(),
            StatusCode::UNPROCESSABLE_ENTITY,
            "106 inputs to 24",
        ),
        (
            uri.into(),
            nnef[..nnef.len() / 3].to_vec(),
            StatusCode::UNPROCESSABLE_ENTITY,
            "not a usable NNEF",
        ),
        (
            uri.into(),
            b"garbage that is neither".to_vec(),
            StatusCode::UNPROCESSABLE_ENTITY,
            "not a usable ONNX",
        ),
        (uri.into(), Vec::new(), StatusCode::BAD_REQUEST, "empty"),
        (
            uri.into(),
            vec![0; 5 * 1024 * 1024],
            StatusCode::PAYLOAD_TOO_LARGE,
            "larger than the limit",
        ),
        (
            "/api/models?kind=healthy&name=..%2Fx".into(),
            nnef.clone(),
            StatusCode::BAD_REQUEST,
            "name",
        ),
        (
            "/api/models?kind=policy&name=x".into(),
            nnef.clone(),
            StatusCode::BAD_REQUEST,
            "kind \"policy\"",
        ),
        (
            "/api/models?name=x".into(),
            nnef.clone(),
            StatusCode::BAD_REQUEST,
            "kind",
        ),
        (
            "/api/models?kind=healthy&name=healthy".into(),
            nnef.clone(),
            StatusCode::CONFLICT,
            "exists",
        ),
        (
            "/api/models?kind=fault_any_leg&name=x".into(),
            nnef.clone(),
            StatusCode::UNPROCESSABLE_ENTITY,
            "133 inputs to 24",
        ),
        (
            "/api/models?kind=fault_any_leg&name=x&leg=FL".into(),
            nnef.clone(),
            StatusCode::BAD_REQUEST,
            "leave out leg",
        ),
        (
            "/api/models?kind=healthy&name=x&leg=FL".into(),
            nnef.clone(),
            StatusCode::BAD_REQUEST,
            "leave out leg",
        ),
        (
            "/api/models?kind=discriminator&name=x".into(),
            nnef.clone(),
            StatusCode::BAD_REQUEST,
            "name it with leg=",
        ),
        (
            "/api/models?kind=healthy&name=x&format=pt".into(),
            nnef.clone(),
            StatusCode::BAD_REQUEST,
            "format",
        ),
    ];
    for (uri, body, status, words) in cases {
        let a = f.post(&uri, Some(TOKEN), octet, body).await;
        assert_eq!(
            a.status,
            status,
            "{uri}: {}",
            String::from_utf8_lossy(&a.body)
        );
        assert!(a.error().contains(words), "{uri}: {}", a.error());
    }
    assert_eq!(f.stored(), before, "a refused upload stored something");

    let ok = f.post(uri, Some(TOKEN), octet, nnef.clone()).await;
    assert_eq!(
        ok.status,
        StatusCode::CREATED,
        "{}",
        String::from_utf8_lossy(&ok.body)
    );
    let record = ok.json();
    assert_eq!(
        (record["kind"].as_str(), record["source"].as_str()),
        (Some("healthy"), Some("upload"))
    );
    assert_eq!(
        f.get(&format!(
            "/api/models/{}/nnef",
            record["id"].as_str().unwrap()
        ))
        .await
        .body,
        nnef
    );

    let onnx = f
        .post(
            "/api/models?kind=discriminator&leg=FL&name=disc.onnx",
            Some(TOKEN),
            octet,
            shipped("discriminator_FL", "policy.onnx"),
        )
        .await;
    assert_eq!(
        onnx.status,
        StatusCode::CREATED,
        "{}",
        String::from_utf8_lossy(&onnx.body)
    );
    let id = onnx.json()["id"].as_str().unwrap().to_owned();
    let converted = f.get(&format!("/api/models/{id}/nnef")).await.body;
    let network = ftcpg_nn::Network::from_nnef(&converted).unwrap();
    assert_eq!((network.input_dim(), network.output_dim()), (730, 9));
    assert_eq!(
        f.get(&format!("/api/models/{id}/onnx")).await.status,
        StatusCode::OK
    );
}

/// A form's fields: name and bytes.
type FormParts = Vec<(&'static str, Vec<u8>)>;

/// A `multipart/form-data` body of `parts` and its content type.
fn form(parts: &[(&str, &[u8])]) -> (String, Vec<u8>) {
    let boundary = "ftcpg-test-boundary";
    let mut body = Vec::new();
    for (name, bytes) in parts {
        body.extend_from_slice(
            format!(
                "--{boundary}\r\nContent-Disposition: form-data; name=\"{name}\"; \
                 filename=\"{name}\"\r\nContent-Type: application/octet-stream\r\n\r\n"
            )
            .as_bytes(),
        );
        body.extend_from_slice(bytes);
        body.extend_from_slice(b"\r\n");
    }
    body.extend_from_slice(format!("--{boundary}--\r\n").as_bytes());
    (format!("multipart/form-data; boundary={boundary}"), body)
}

async fn post_form(f: &Fixture, uri: &str, parts: &[(&str, Vec<u8>)]) -> Answer {
    let borrowed: Vec<(&str, &[u8])> = parts.iter().map(|(n, b)| (*n, b.as_slice())).collect();
    let (content_type, body) = form(&borrowed);
    f.post(uri, Some(TOKEN), &content_type, body).await
}

#[tokio::test]
async fn an_onnx_upload_with_its_policy_json_is_checked_against_it_and_serves_it_back() {
    let f = fixture();
    let onnx = shipped("fault_HR", "policy.onnx");
    let interface = shipped("fault_HR", "policy.json");
    let healthy_interface = shipped("healthy", "policy.json");
    let before = f.stored();
    let refused: Vec<(&str, FormParts, StatusCode, &str)> = vec![
        (
            "/api/models?kind=fault&leg=FL&name=hr_as_fl",
            vec![("model", onnx.clone()), ("policy", interface.clone())],
            StatusCode::UNPROCESSABLE_ENTITY,
            "leg: policy.json has \"HR\", ftcpg runs \"FL\"",
        ),
        (
            "/api/models?kind=fault&leg=HR&name=wrong_interface",
            vec![
                ("model", onnx.clone()),
                ("policy", healthy_interface.clone()),
            ],
            StatusCode::UNPROCESSABLE_ENTITY,
            "does not match how ftcpg runs a fault model: kind:",
        ),
        (
            "/api/models?kind=fault&leg=HR&name=not_json",
            vec![
                ("model", onnx.clone()),
                ("policy", b"{\"format\":".to_vec()),
            ],
            StatusCode::UNPROCESSABLE_ENTITY,
            "policy.json is not an ftcpg policy interface",
        ),
        (
            "/api/models?kind=fault&leg=HR&name=no_model",
            vec![("policy", interface.clone())],
            StatusCode::BAD_REQUEST,
            "no `model` field",
        ),
        (
            "/api/models?kind=fault&leg=HR&name=stray",
            vec![("model", onnx.clone()), ("weights", interface.clone())],
            StatusCode::BAD_REQUEST,
            "form field \"weights\" is not `model`",
        ),
        (
            "/api/models?kind=fault&leg=HR&name=twice",
            vec![("model", onnx.clone()), ("model", onnx.clone())],
            StatusCode::BAD_REQUEST,
            "two `model` fields",
        ),
    ];
    for (uri, parts, status, message) in refused {
        let answer = post_form(&f, uri, &parts).await;
        assert_eq!(answer.status, status, "{uri}: {}", answer.error());
        assert!(
            answer.error().contains(message),
            "{uri}: {}",
            answer.error()
        );
    }
    let (content_type, body) = form(&[("model", &onnx), ("policy", &interface)]);
    let cut = f
        .post(
            "/api/models?kind=fault&leg=HR&name=cut",
            Some(TOKEN),
            &content_type,
            body[..body.len() / 2].to_vec(),
        )
        .await;
    assert_eq!(cut.status, StatusCode::BAD_REQUEST, "{}", cut.error());
    assert!(
        cut.error().contains("cannot read the body"),
        "{}",
        cut.error()
    );
    assert_eq!(f.stored(), before, "a refused upload stores nothing");

    let answer = post_form(
        &f,
        "/api/models?kind=fault&leg=HR&name=hr_with_interface",
        &[("model", onnx.clone()), ("policy", interface.clone())],
    )
    .await;
    assert_eq!(
        answer.status,
        StatusCode::CREATED,
        "{}",
        String::from_utf8_lossy(&answer.body)
    );
    let id = answer.json()["id"].as_str().unwrap().to_owned();
    let card = f.get(&format!("/api/models/{id}")).await.json();
    assert!(
        card["card"]["files"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f[0] == "interface"),
        "{card}"
    );
    let served = f.get(&format!("/api/models/{id}/interface")).await;
    assert_eq!(served.status, StatusCode::OK);
    assert_eq!(served.headers[header::CONTENT_TYPE], "application/json");
    assert_eq!(served.body, interface);

    let bare = f
        .post(
            "/api/models?kind=fault&leg=HR&name=hr_bare",
            Some(TOKEN),
            "application/octet-stream",
            onnx,
        )
        .await;
    assert_eq!(bare.status, StatusCode::CREATED);
    let bare_id = bare.json()["id"].as_str().unwrap().to_owned();
    let missing = f.get(&format!("/api/models/{bare_id}/interface")).await;
    assert_eq!(missing.status, StatusCode::NOT_FOUND);
    assert!(
        missing.error().contains("has no policy.json"),
        "{}",
        missing.error()
    );
    let shipped_id = model_id(&f, "fault_HR").await;
    let served = f.get(&format!("/api/models/{shipped_id}/interface")).await;
    assert_eq!(
        served.body, interface,
        "shipped models serve their policy.json"
    );
}

#[tokio::test]
async fn models_for_any_leg_upload_without_a_leg_and_list_by_kind() {
    let f = fixture();
    let single_layer = |inputs: usize, outputs: usize| {
        ftcpg_nn::write_nnef(&ftcpg_nn::MlpWeights::single_layer(
            inputs,
            0.001,
            vec![0.0; outputs],
        ))
        .unwrap()
    };
    for (kind, inputs, outputs) in [
        ("fault_any_leg", 133, 24),
        ("discriminator_any_leg", 730, 36),
    ] {
        let uri = format!("/api/models?kind={kind}&name={kind}_mine");
        let octet = "application/octet-stream";
        let a = f
            .post(&uri, Some(TOKEN), octet, single_layer(inputs, outputs))
            .await;
        assert_eq!(a.status, StatusCode::CREATED, "{kind}: {}", a.error());
        let record = a.json();
        assert_eq!(record["kind"], kind);
        assert!(record["leg"].is_null(), "{record}");
        assert_eq!(
            (record["input_dim"].as_u64(), record["output_dim"].as_u64()),
            (Some(inputs as u64), Some(outputs as u64))
        );
        let listed = f.get(&format!("/api/models?kind={kind}")).await.json();
        let listed = listed.as_array().unwrap();
        assert!(listed.iter().all(|m| m["kind"] == kind), "{listed:?}");
        assert!(
            listed.iter().any(|m| m["name"] == format!("{kind}_mine")),
            "{listed:?}"
        );
    }
}

#[tokio::test]
async fn deleting_needs_the_token_and_removes_the_files() {
    let f = fixture();
    let id = model_id(&f, "fault_FL").await;
    let uri = format!("/api/models/{id}");
    let refused = f
        .send(Request::delete(&uri).body(Body::empty()).unwrap())
        .await;
    assert_eq!(refused.status, StatusCode::UNAUTHORIZED);
    let delete = || {
        Request::delete(&uri)
            .header(header::AUTHORIZATION, format!("Bearer {TOKEN}"))
            .body(Body::empty())
            .unwrap()
    };
    assert_eq!(f.send(delete()).await.status, StatusCode::NO_CONTENT);
    assert!(!f.data_dir.join("models").join(&id).exists());
    assert_eq!(f.send(delete()).await.status, StatusCode::NOT_FOUND);
    assert_eq!(
        f.get(&format!("{uri}/nnef")).await.status,
        StatusCode::NOT_FOUND
    );
}

fn tiny_config() -> String {
    TrainConfig::smoke("tiny").to_toml()
}

#[tokio::test]
async fn bad_job_requests_are_refused_with_the_key_named_and_nothing_written() {
    let f = fixture();
    let before = f.stored();
    let healthy_ok = serde_json::json!({ "config": tiny_config() });
    let fault = std::fs::read_to_string(repo("configs/fault_FL.toml")).unwrap();
    // (token, content type, body, expected status, words in the error)
    type Case<'a> = (Option<&'a str>, &'a str, Vec<u8>, StatusCode, &'a str);
    let cases: Vec<Case> = vec![
        (None, "application/json", healthy_ok.to_string().into_bytes(), StatusCode::UNAUTHORIZED, "Bearer"),
        (Some(TOKEN), "application/json", b"{\"config\": ".to_vec(), StatusCode::BAD_REQUEST, "bad JSON"),
        (Some(TOKEN), "text/plain", healthy_ok.to_string().into_bytes(), StatusCode::UNSUPPORTED_MEDIA_TYPE, "bad JSON"),
        (Some(TOKEN), "application/json", b"{\"config\": \"\", \"gpu\": 1}".to_vec(), StatusCode::UNPROCESSABLE_ENTITY, "gpu"),
        (Some(TOKEN), "application/json", serde_json::json!({"config": "[run\nname ="}).to_string().into_bytes(), StatusCode::UNPROCESSABLE_ENTITY, "bad config"),
        (Some(TOKEN), "application/json", serde_json::json!({"config": "[ppo]\nlearning_rat = 1e-3\n"}).to_string().into_bytes(), StatusCode::UNPROCESSABLE_ENTITY, "learning_rat"),
        (Some(TOKEN), "application/json", serde_json::json!({"config": "[run]\nnum_envs = 0\n"}).to_string().into_bytes(), StatusCode::UNPROCESSABLE_ENTITY, "num_envs"),
        (Some(TOKEN), "application/json", serde_json::json!({"config": fault.replace("models/healthy/policy.nnef.tar", "../../../etc/passwd")}).to_string().into_bytes(), StatusCode::UNPROCESSABLE_ENTITY, "run.healthy_model"),
        (Some(TOKEN), "application/json", serde_json::json!({"config": tiny_config(), "max_minutes": -1}).to_string().into_bytes(), StatusCode::UNPROCESSABLE_ENTITY, "max_minutes"),
        (Some(TOKEN), "application/json", serde_json::json!({"config": "x".repeat(300 * 1024)}).to_string().into_bytes(), StatusCode::PAYLOAD_TOO_LARGE, ""),
    ];
    for (token, content_type, body, status, words) in cases {
        let a = f.post("/api/jobs", token, content_type, body).await;
        assert_eq!(
            a.status,
            status,
            "{words}: {}",
            String::from_utf8_lossy(&a.body)
        );
        if !words.is_empty() {
            assert!(a.error().contains(words), "{words}: {}", a.error());
        }
    }
    assert_eq!(f.stored(), before, "a refused job wrote something");
    assert!(
        f.get("/api/jobs")
            .await
            .json()
            .as_array()
            .unwrap()
            .is_empty()
    );
}

#[tokio::test]
async fn a_queued_job_is_listed_cancelled_resumed_and_streams_its_status() {
    let f = fixture();
    let created = f
        .post_json(
            "/api/jobs",
            serde_json::json!({ "config": tiny_config(), "max_minutes": 5 }),
        )
        .await;
    assert_eq!(
        created.status,
        StatusCode::CREATED,
        "{}",
        String::from_utf8_lossy(&created.body)
    );
    let job = created.json();
    assert_eq!(
        (
            job["status"].as_str(),
            job["kind"].as_str(),
            job["total_steps"].as_u64()
        ),
        (Some("queued"), Some("healthy"), Some(2))
    );
    let id = job["id"].as_str().unwrap().to_owned();
    assert!(
        f.data_dir
            .join("jobs")
            .join(&id)
            .join("config.toml")
            .exists()
    );
    assert_eq!(f.get("/api/jobs").await.json()[0]["id"], id.as_str());
    assert_eq!(
        f.get(&format!("/api/jobs/{id}")).await.json()["name"],
        "tiny"
    );

    let no_token = f
        .post(
            &format!("/api/jobs/{id}/cancel"),
            None,
            "application/json",
            Vec::new(),
        )
        .await;
    assert_eq!(no_token.status, StatusCode::UNAUTHORIZED);
    let cancel = f
        .post_json(&format!("/api/jobs/{id}/cancel"), Value::Null)
        .await;
    assert_eq!(cancel.status, StatusCode::ACCEPTED);
    assert_eq!(cancel.json()["status"], "cancelled");
    let again = f
        .post_json(&format!("/api/jobs/{id}/cancel"), Value::Null)
        .await;
    assert_eq!(again.status, StatusCode::CONFLICT);
    assert!(again.error().contains("already cancelled"));

    let events = f.get(&format!("/api/jobs/{id}/events")).await;
    assert_eq!(events.headers[header::CONTENT_TYPE], "text/event-stream");
    let text = String::from_utf8(events.body).unwrap();
    assert!(
        text.contains("event: status") && text.contains("\"cancelled\""),
        "{text}"
    );
    assert_eq!(
        f.get(&format!("/api/jobs/{id}/logs")).await.status,
        StatusCode::OK
    );

    let resume = f
        .post_json(&format!("/api/jobs/{id}/resume"), Value::Null)
        .await;
    assert_eq!(resume.status, StatusCode::ACCEPTED);
    assert_eq!(resume.json()["status"], "queued");
    let twice = f
        .post_json(&format!("/api/jobs/{id}/resume"), Value::Null)
        .await;
    assert_eq!(twice.status, StatusCode::CONFLICT);
}

#[tokio::test]
async fn presets_are_the_shipped_configs_with_their_kinds() {
    let f = fixture();
    let presets = f.get("/api/presets").await.json();
    let find = |name: &str| {
        presets
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == name)
            .cloned()
            .unwrap()
    };
    assert_eq!(find("healthy")["kind"], "healthy");
    assert_eq!(find("fault_FL")["kind"], "fault");
    assert_eq!(find("discriminator_FL")["kind"], "discriminator");
    assert_eq!(find("fault_any_leg")["kind"], "fault_any_leg");
    // Its fault_model, models/fault_any_leg, is shipped.
    assert_eq!(
        find("discriminator_any_leg")["kind"],
        "discriminator_any_leg"
    );
    // The curated list (configs/presets.toml), in its order: no variants for resuming a run,
    // no experiments.
    let names: Vec<&str> = presets
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names.first(), Some(&"healthy-quick"), "{names:?}");
    assert!(
        !names
            .iter()
            .any(|n| n.contains("penalty") || n.contains("fast"))
    );
    assert!(find("healthy")["description"].is_string());
    // An overlay comes complete, so that it can be sent back as a job's config.
    let quick = find("healthy-quick");
    let config = quick["config"].as_str().unwrap();
    assert!(
        !config.contains("extends") && config.contains("[ppo]"),
        "{config}"
    );
    assert_eq!(quick["kind"], "healthy");
}

#[tokio::test]
async fn the_playground_is_served_and_cross_origin_calls_are_limited() {
    let web = tempfile::tempdir().unwrap();
    std::fs::write(web.path().join("index.html"), "<html>ftcpg</html>").unwrap();
    std::fs::write(web.path().join("app_bg.wasm"), b"\0asm").unwrap();
    let dir = web.path().to_path_buf();
    let f = fixture_with(move |o| {
        o.web_dir = Some(dir);
        o.allowed_origins = vec!["http://friend.example".into()];
    });
    let page = f.get("/").await;
    assert_eq!(page.status, StatusCode::OK);
    assert_eq!(page.body, b"<html>ftcpg</html>");
    assert_eq!(
        f.get("/app_bg.wasm").await.headers[header::CONTENT_TYPE],
        "application/wasm"
    );
    // The old static server's regression: `//etc` must not leave the bundle.
    for outside in ["/../Cargo.toml", "//etc/passwd", "/%2e%2e/Cargo.toml"] {
        let a = f.get(outside).await;
        assert!(a.status.is_client_error(), "{outside}: {}", a.status);
        assert!(
            !String::from_utf8_lossy(&a.body).contains("root:"),
            "{outside}"
        );
    }
    let from = |origin: &str| {
        Request::get("/api/models")
            .header(header::ORIGIN, origin)
            .body(Body::empty())
            .unwrap()
    };
    let evil = f.send(from("http://evil.example")).await;
    assert!(
        !evil
            .headers
            .contains_key(header::ACCESS_CONTROL_ALLOW_ORIGIN)
    );
    let friend = f.send(from("http://friend.example")).await;
    assert_eq!(
        friend.headers[header::ACCESS_CONTROL_ALLOW_ORIGIN],
        "http://friend.example"
    );
}

#[test]
fn a_restart_keeps_models_and_registers_shipped_ones_only_once() {
    let data = tempfile::tempdir().unwrap();
    let open = || {
        let mut o = ServerOptions::new(data.path().to_path_buf(), PathBuf::from("/nonexistent"));
        o.models_dir = Some(repo("models"));
        Server::open(o).unwrap()
    };
    let first = open();
    assert!(first.new_token && first.registered.len() >= 3);
    let token = first.token().to_owned();
    let models = first.state.store.models();
    drop(first);
    let second = open();
    assert!(!second.new_token && second.registered.is_empty());
    assert_eq!(second.token(), token);
    assert_eq!(second.state.store.models(), models);
}

#[tokio::test]
async fn a_subscriber_of_a_queued_job_hears_it_cancelled_and_its_stream_ends() {
    let f = fixture();
    let created = f
        .post_json("/api/jobs", serde_json::json!({ "config": tiny_config() }))
        .await;
    let id = created.json()["id"].as_str().unwrap().to_owned();
    let app = f.app.clone();
    let uri = format!("/api/jobs/{id}/events");
    let stream = tokio::spawn(async move {
        let response = app
            .oneshot(Request::get(&uri).body(Body::empty()).unwrap())
            .await
            .unwrap();
        response.into_body().collect().await.unwrap().to_bytes()
    });
    tokio::time::sleep(std::time::Duration::from_millis(100)).await;
    let cancel = f
        .post_json(&format!("/api/jobs/{id}/cancel"), Value::Null)
        .await;
    assert_eq!(cancel.status, StatusCode::ACCEPTED);
    let body = tokio::time::timeout(std::time::Duration::from_secs(10), stream)
        .await
        .expect("the stream ended")
        .unwrap();
    let text = String::from_utf8(body.to_vec()).unwrap();
    assert!(
        text.contains("\"queued\"") && text.contains("\"cancelled\""),
        "{text}"
    );
}
