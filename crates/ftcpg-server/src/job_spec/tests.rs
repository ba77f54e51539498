//! Tests of `JobSpec`: the shipped configs parse, lengths override, errors name the key, each kind of run trains its own kind of model.

use super::*;
use crate::records::{ModelFigures, ModelSource};

fn lookup(name: &str) -> Option<(ModelRecord, PathBuf)> {
    let kind = match name {
        "healthy" => ModelKind::Healthy,
        "fault_FL" => ModelKind::Fault,
        "fault_any_leg" => ModelKind::FaultAnyLeg,
        "random_joint_masking" => ModelKind::JointMasking,
        _ => return None,
    };
    let (input_dim, output_dim) = kind.dims();
    let record = ModelRecord {
        id: "m_0123456789abcdef".into(),
        name: name.into(),
        kind,
        leg: (kind == ModelKind::Fault).then(|| "FL".to_owned()),
        input_dim,
        output_dim,
        source: ModelSource::Shipped,
        job_id: None,
        has_onnx: false,
        figures: ModelFigures::default(),
        created_at: 0,
    };
    Some((
        record,
        PathBuf::from(format!("/data/models/{name}/policy.nnef.tar")),
    ))
}

fn shipped(file: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../configs/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn shipped_configs_parse_with_their_references_resolved() {
    let healthy = parse(&shipped("healthy.toml"), &lookup).unwrap();
    assert_eq!(
        (healthy.kind, healthy.leg.as_deref()),
        (ModelKind::Healthy, None)
    );
    let fault = parse(&shipped("fault_FL.toml"), &lookup).unwrap();
    assert_eq!(
        (fault.kind, fault.leg.as_deref()),
        (ModelKind::Fault, Some("FL"))
    );
    assert!(
        fault
            .resolved_toml
            .contains("/data/models/healthy/policy.nnef.tar")
    );
    let disc = parse(&shipped("discriminator_FL.toml"), &lookup).unwrap();
    assert_eq!(disc.kind, ModelKind::Discriminator);
    assert!(
        disc.resolved_toml
            .contains("/data/models/fault_FL/policy.nnef.tar")
    );
}

#[test]
fn the_length_can_be_overridden() {
    let text = with_iterations(&shipped("healthy.toml"), 7).unwrap();
    assert_eq!(parse(&text, &lookup).unwrap().total_steps, 7);
    let text = with_iterations(&shipped("discriminator_FL.toml"), 5).unwrap();
    assert_eq!(parse(&text, &lookup).unwrap().total_steps, 5);
    assert!(with_iterations("", 0).is_err());
}

#[test]
fn errors_name_the_key() {
    let e = parse("[run]\nnum_envz = 3\n", &lookup).unwrap_err();
    assert!(e.contains("num_envz"), "{e}");
    let e = parse("[run]\nnum_envs = 0\n", &lookup).unwrap_err();
    assert!(e.contains("num_envs"), "{e}");
    let e = parse("[run\n", &lookup).unwrap_err();
    assert!(e.starts_with("bad config"), "{e}");
    let text = shipped("fault_FL.toml").replace("models/healthy/", "/etc/passwd/");
    let e = parse(&text, &lookup).unwrap_err();
    assert!(
        e.contains("run.healthy_model") && e.contains("no model named"),
        "{e}"
    );
    let text = shipped("fault_FL.toml").replace("models/healthy/", "models/fault_FL/");
    let e = parse(&text, &lookup).unwrap_err();
    assert!(e.contains("not a healthy one"), "{e}");
    // A discriminator records with a π^f of its own leg.
    let text = shipped("discriminator_FL.toml").replace("\"FL\"", "\"HR\"");
    let e = parse(&text, &lookup).unwrap_err();
    assert!(
        e.contains("run.fault_model") && e.contains("for FL") && e.contains("records HR"),
        "{e}"
    );
    // A discriminator for any leg records with a π^f for any leg, not one leg's.
    let text = shipped("discriminator_any_leg.toml").replace("fault_any_leg", "fault_FL");
    let e = parse(&text, &lookup).unwrap_err();
    assert!(
        e.contains("run.fault_model") && e.contains("not a fault_any_leg one"),
        "{e}"
    );
}

#[test]
fn the_joint_position_baseline_trains_a_model_of_its_own_kind() {
    let path = format!(
        "{}/../../configs/baseline_pd.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = ftcpg_train::config_file::read_config(std::path::Path::new(&path)).unwrap();
    let spec = parse(&text, &lookup).unwrap();
    assert_eq!(
        (spec.kind, spec.leg.as_deref()),
        (ModelKind::BaselinePd, None)
    );
}

#[test]
fn random_joint_masking_trains_a_model_of_its_own_kind_for_every_leg() {
    let path = format!(
        "{}/../../configs/random_joint_masking.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = ftcpg_train::config_file::read_config(std::path::Path::new(&path)).unwrap();
    let spec = parse(&text, &lookup).unwrap();
    assert_eq!(
        (spec.kind, spec.leg.as_deref()),
        (ModelKind::JointMasking, None)
    );
}

#[test]
fn the_joint_state_estimator_is_recorded_with_its_joint_masking_policy_alone() {
    let spec = parse(&shipped("joint_status_estimator.toml"), &lookup).unwrap();
    assert_eq!(
        (spec.kind, spec.leg.as_deref()),
        (ModelKind::JointStatusEstimator, None)
    );
    assert!(
        spec.resolved_toml
            .contains("/data/models/random_joint_masking/policy.nnef.tar")
    );
    // FT-CPG's π^f is not a joint-masking policy.
    let text = shipped("joint_status_estimator.toml").replace("random_joint_masking", "fault_FL");
    let e = parse(&text, &lookup).unwrap_err();
    assert!(
        e.contains("run.fault_model") && e.contains("joint_masking"),
        "{e}"
    );
}

#[test]
fn a_mixed_policy_trains_a_model_of_its_own_kind_with_no_healthy_policy() {
    let path = format!("{}/../../configs/mixed_FL.toml", env!("CARGO_MANIFEST_DIR"));
    let text = ftcpg_train::config_file::read_config(std::path::Path::new(&path)).unwrap();
    let spec = parse(&text, &lookup).unwrap();
    assert_eq!(
        (spec.kind, spec.leg.as_deref()),
        (ModelKind::Mixed, Some("FL"))
    );
    assert!(!spec.resolved_toml.contains("healthy_model"));
}

#[test]
fn configs_for_any_leg_train_models_of_their_own_kinds() {
    let fault = parse(&shipped("fault_any_leg.toml"), &lookup).unwrap();
    assert_eq!(
        (fault.kind, fault.leg.as_deref()),
        (ModelKind::FaultAnyLeg, None)
    );
    assert!(
        fault
            .resolved_toml
            .contains("/data/models/healthy/policy.nnef.tar")
    );
    let disc = parse(&shipped("discriminator_any_leg.toml"), &lookup).unwrap();
    assert_eq!(
        (disc.kind, disc.leg.as_deref()),
        (ModelKind::DiscriminatorAnyLeg, None)
    );
    assert!(
        disc.resolved_toml
            .contains("/data/models/fault_any_leg/policy.nnef.tar")
    );
}
