//! The service around the routes: health, the OpenAPI document, the playground, CORS, restarts.

use super::*;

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
