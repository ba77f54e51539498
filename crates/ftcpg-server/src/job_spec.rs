//! A submitted training config, checked before it is queued: its kind, its leg, its length,
//! and its model references resolved to registry files.

use std::path::PathBuf;

use ftcpg_env::FaultSampling;
use ftcpg_train::config::TrainConfig;
use ftcpg_train::discriminator::DiscriminatorConfig;

use crate::models::NNEF_FILE;
use crate::records::{ModelKind, ModelRecord};

/// What the queue needs to run a config.
#[derive(Clone, Debug, PartialEq)]
pub struct JobSpec {
    pub name: String,
    pub kind: ModelKind,
    pub leg: Option<String>,
    /// PPO iterations or discriminator epochs.
    pub total_steps: u64,
    /// The config the trainer gets: the submitted one with model references replaced by the
    /// registry's files.
    pub resolved_toml: String,
}

/// The longest config accepted, bytes.
pub const MAX_CONFIG_BYTES: usize = 64 * 1024;

/// A model reference in a config: `models/<name>/policy.nnef.tar` (as in `configs/`),
/// `models/<name>`, a registry name or a model id — never a path of the server's disk.
fn model_name(reference: &str) -> &str {
    let r = reference.strip_prefix("models/").unwrap_or(reference);
    let r = r.strip_suffix(NNEF_FILE).unwrap_or(r);
    r.trim_end_matches('/')
}

fn resolve(
    key: &str,
    reference: &str,
    want: ModelKind,
    lookup: &dyn Fn(&str) -> Option<(ModelRecord, PathBuf)>,
) -> Result<String, String> {
    resolve_model(key, reference, want, lookup).map(|(_, path)| path)
}

/// The record and NNEF path of the registry model `reference` names, if it is of kind `want`.
fn resolve_model(
    key: &str,
    reference: &str,
    want: ModelKind,
    lookup: &dyn Fn(&str) -> Option<(ModelRecord, PathBuf)>,
) -> Result<(ModelRecord, String), String> {
    let name = model_name(reference);
    let Some((model, path)) = lookup(name) else {
        return Err(format!(
            "{key} = {reference:?}: the server has no model named {name:?} (GET /api/models lists them)"
        ));
    };
    if model.kind != want {
        return Err(format!(
            "{key} = {reference:?}: that model is a {} model, not a {} one",
            model.kind.as_str(),
            want.as_str()
        ));
    }
    Ok((model, path.to_string_lossy().into_owned()))
}

fn leg_name(faults: FaultSampling) -> Option<String> {
    let leg = faults.leg()?;
    serde_json::to_value(leg)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
}

/// `text` with its length replaced: `run.iterations` (PPO) or `discriminator.epochs`.
pub fn with_iterations(text: &str, iterations: u64) -> Result<String, String> {
    if iterations == 0 {
        return Err("iterations = 0: must be at least 1".into());
    }
    let mut table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| format!("bad config: {}", e.message().trim()))?;
    let (section, key) = if DiscriminatorConfig::is_discriminator(text) {
        ("discriminator", "epochs")
    } else {
        ("run", "iterations")
    };
    let value = i64::try_from(iterations).map_err(|_| "iterations is too large".to_owned())?;
    match table
        .entry(section)
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
    {
        toml::Value::Table(t) => {
            t.insert(key.to_owned(), toml::Value::Integer(value));
        }
        _ => return Err(format!("bad config: `{section}` must be a table")),
    }
    Ok(toml::to_string(&table).expect("tables serialise"))
}

/// Parses and validates `text` as `ftcpg train` would, and resolves its model references
/// with `lookup` (name or id → record and NNEF path). Errors name the key.
pub fn parse(
    text: &str,
    lookup: &dyn Fn(&str) -> Option<(ModelRecord, PathBuf)>,
) -> Result<JobSpec, String> {
    if text.len() > MAX_CONFIG_BYTES {
        return Err(format!(
            "the config is longer than {MAX_CONFIG_BYTES} bytes"
        ));
    }
    let mut table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| format!("bad config: {}", e.message().trim()))?;
    let mut set = |key: &str, value: String| {
        if let Some(toml::Value::Table(run)) = table.get_mut("run") {
            run.insert(key.to_owned(), toml::Value::String(value));
        }
    };
    if DiscriminatorConfig::is_discriminator(text) {
        let config = DiscriminatorConfig::from_toml(text).map_err(|e| e.to_string())?;
        let kind = config.kind();
        let fault_kind = match kind {
            ModelKind::DiscriminatorAnyLeg => ModelKind::FaultAnyLeg,
            ModelKind::JointStatusEstimator => ModelKind::JointMasking,
            _ => ModelKind::Fault,
        };
        // The joint-state estimator's data is walked by its joint-masking policy alone.
        if !config.joint_status() {
            let healthy = resolve(
                "run.healthy_model",
                &config.run.healthy_model,
                ModelKind::Healthy,
                lookup,
            )?;
            set("healthy_model", healthy);
        }
        let leg = leg_name(config.env.faults);
        let (model, fault) = resolve_model(
            "run.fault_model",
            &config.run.fault_model,
            fault_kind,
            lookup,
        )?;
        if let (Some(theirs), Some(ours)) = (&model.leg, &leg)
            && theirs != ours
        {
            return Err(format!(
                "run.fault_model = {:?}: that fault policy is for {theirs}, and env.faults records {ours}",
                config.run.fault_model
            ));
        }
        set("fault_model", fault);
        return Ok(JobSpec {
            name: config.run.name,
            kind,
            leg,
            total_steps: config.discriminator.epochs as u64,
            resolved_toml: toml::to_string(&table).expect("tables serialise"),
        });
    }
    let config = TrainConfig::from_toml(text).map_err(|e| e.to_string())?;
    let kind = ftcpg_train::phase::Phase::of(&config).kind();
    let phase_2 = matches!(kind, ModelKind::Fault | ModelKind::FaultAnyLeg);
    match (&config.run.healthy_model, phase_2) {
        (Some(reference), true) => {
            let path = resolve("run.healthy_model", reference, ModelKind::Healthy, lookup)?;
            set("healthy_model", path);
        }
        (None, true) => {
            return Err("run.healthy_model: a fault policy trains on a frozen healthy policy; name one (e.g. \"models/healthy/policy.nnef.tar\")".into());
        }
        (Some(_), false) => {
            return Err("run.healthy_model: only phase 2 (env.faults = { leg = ... } or \"any_leg\") uses a healthy policy".into());
        }
        (None, false) => {}
    }
    Ok(JobSpec {
        name: config.run.name,
        kind,
        leg: leg_name(config.env.faults),
        total_steps: config.run.iterations,
        resolved_toml: toml::to_string(&table).expect("tables serialise"),
    })
}

#[cfg(test)]
mod tests {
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
        let text =
            shipped("joint_status_estimator.toml").replace("random_joint_masking", "fault_FL");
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
}
