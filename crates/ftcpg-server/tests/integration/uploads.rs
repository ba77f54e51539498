//! `POST /api/models`: the token, validation before anything is stored, ONNX with its policy.json, forms.

use super::*;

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
