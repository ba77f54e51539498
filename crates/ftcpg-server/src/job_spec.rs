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
mod tests;
