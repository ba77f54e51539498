//! `/api/jobs` and `/api/presets`: refused requests, a job queued, cancelled, resumed and streamed.

use super::*;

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
