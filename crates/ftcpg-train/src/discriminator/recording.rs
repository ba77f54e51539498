//! The recorded walking a discriminator learns from: the walkers that make it and the files
//! that cache it in a run folder (recorded deterministically, so a lost file is recorded again).

use std::path::Path;

use ftcpg_env::layout::{FAULT_ACTION_DIM, JOINT_MASKING_OBS_DIM, JOINT_PD_ACTION_DIM};
use ftcpg_nn::Network;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::config::DiscriminatorConfig;
use super::data::{Estimator, LegStateData, Walkers, record};
use crate::checkpoint::write_atomic;
use crate::phase::{PhaseError, load_healthy_policy};
use crate::run_error::{TrainError, io_error, read_error};

pub const TRAIN_DATA_FILE: &str = "train_data.bin";
pub const VALIDATION_DATA_FILE: &str = "validation_data.bin";
pub const ON_POLICY_TRAIN_FILE: &str = "on_policy_train_data.bin";
pub const ON_POLICY_VALIDATION_FILE: &str = "on_policy_validation_data.bin";

/// The layout of a recording file; raise it when the recorder's output for a recipe changes,
/// so that files of the old recorder are recorded again instead of trained on.
const RECORDING_FORMAT: u32 = 2;

/// A recording file as written: the data and the recipe that made it.
#[derive(Serialize)]
struct RecordingOut<'a> {
    format: u32,
    recipe: [u8; 32],
    data: &'a LegStateData,
}

/// A recording file as read (the same fields as [`RecordingOut`]).
#[derive(Deserialize)]
struct RecordingIn {
    format: u32,
    recipe: [u8; 32],
    data: LegStateData,
}

/// SHA-256 of what decides a recording besides the code: the env, the walkers' weights (the
/// files' bytes, not their paths), the recorder's settings, the steps and the seed. With the
/// encoder in the loop only that it was, since the encoder is the run's own at that epoch.
fn recipe(
    config: &DiscriminatorConfig,
    steps: usize,
    seed: u64,
    on_policy: bool,
) -> Result<[u8; 32], TrainError> {
    let mut models = vec![config.run.fault_model.as_str()];
    if !config.joint_status() {
        models.push(&config.run.healthy_model);
    }
    let mut hash = Sha256::new();
    for path in models {
        let bytes = std::fs::read(path).map_err(read_error(Path::new(path)))?;
        hash.update(Sha256::digest(&bytes));
    }
    let d = &config.discriminator;
    let settings = serde_json::json!({
        "env": config.env,
        "num_envs": d.num_envs,
        "sudden_fraction": d.sudden_fraction,
        "steps": steps,
        "seed": seed,
        "on_policy": on_policy,
    });
    hash.update(settings.to_string().as_bytes());
    Ok(hash.finalize().into())
}

pub(super) fn load_walkers(config: &DiscriminatorConfig) -> Result<Walkers, TrainError> {
    let read = |path: &str| std::fs::read(path).map_err(read_error(Path::new(path)));
    let path = &config.run.fault_model;
    let bad = |reason: String| PhaseError::FaultPolicy {
        path: path.clone(),
        reason,
    };
    let fault = Network::from_nnef(&read(path)?).map_err(|e| bad(e.to_string()))?;
    let (inputs, outputs, what) = if config.joint_status() {
        (
            JOINT_MASKING_OBS_DIM,
            JOINT_PD_ACTION_DIM,
            "a joint-masking policy".to_owned(),
        )
    } else {
        let faults = config.env.faults;
        (
            faults.fault_obs_dim(),
            FAULT_ACTION_DIM,
            format!("π^f for {faults:?}"),
        )
    };
    if (fault.input_dim(), fault.output_dim()) != (inputs, outputs) {
        return Err(bad(format!(
            "maps {} → {}, but {what} maps {inputs} → {outputs}",
            fault.input_dim(),
            fault.output_dim(),
        ))
        .into());
    }
    if config.joint_status() {
        return Ok(Walkers::JointMasking { policy: fault });
    }
    let healthy =
        load_healthy_policy(&read(&config.run.healthy_model)?, &config.run.healthy_model)?;
    Ok(Walkers::FtCpg { healthy, fault })
}

/// The recorded data of a run folder, recording it (deterministically) if it is missing or was
/// made by another recipe: a recording copied from another run, or left by an older recorder,
/// would train a model that its run's config does not reproduce.
pub(super) fn recorded_data(
    config: &DiscriminatorConfig,
    dir: &Path,
    file: &str,
    steps: usize,
    seed: u64,
    estimator: Option<Estimator>,
    progress: &mut dyn FnMut(&str),
) -> Result<LegStateData, TrainError> {
    let path = dir.join(file);
    let recipe = recipe(config, steps, seed, estimator.is_some())?;
    if let Ok(bytes) = std::fs::read(&path) {
        match bincode::deserialize::<RecordingIn>(&bytes).ok() {
            Some(r)
                if r.format == RECORDING_FORMAT && r.recipe == recipe && r.data.len() >= steps =>
            {
                return Ok(r.data);
            }
            // Recorded again, deterministically: say so, as it takes minutes.
            Some(r) if r.format == RECORDING_FORMAT => progress(&format!(
                "{} was recorded by another recipe (config, policies, steps or seed): recording it again",
                path.display()
            )),
            _ => progress(&format!(
                "{} is not a recording this build reads: recording it again",
                path.display()
            )),
        }
    }
    let walkers = load_walkers(config)?;
    let d = &config.discriminator;
    let data = record(
        config.env,
        &walkers,
        d.num_envs,
        steps,
        d.sudden_fraction,
        seed,
        estimator,
    )?;
    let file = RecordingOut {
        format: RECORDING_FORMAT,
        recipe,
        data: &data,
    };
    let bytes = bincode::serialize(&file).expect("data serialises");
    write_atomic(&path, &bytes).map_err(io_error(&path))?;
    Ok(data)
}

#[cfg(test)]
mod tests;
