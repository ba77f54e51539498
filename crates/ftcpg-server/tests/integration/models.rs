//! `/api/models`: listing, downloads, refused ids, models for any leg, deletes.

use super::*;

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
