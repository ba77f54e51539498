//! The recorded walking a discriminator learns from: the walkers that make it and the files
//! that cache it in a run folder (recorded deterministically, so a lost file is recorded again).

use std::path::Path;

use ftcpg_env::layout::{FAULT_ACTION_DIM, JOINT_MASKING_OBS_DIM, JOINT_PD_ACTION_DIM};
use ftcpg_nn::Network;

use super::config::DiscriminatorConfig;
use super::data::{Estimator, LegStateData, Walkers, record};
use crate::checkpoint::write_atomic;
use crate::phase::{PhaseError, load_healthy_policy};
use crate::run_error::{TrainError, io_error, read_error};

pub const TRAIN_DATA_FILE: &str = "train_data.bin";
pub const VALIDATION_DATA_FILE: &str = "validation_data.bin";
pub const ON_POLICY_TRAIN_FILE: &str = "on_policy_train_data.bin";
pub const ON_POLICY_VALIDATION_FILE: &str = "on_policy_validation_data.bin";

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

/// The recorded data of a run folder, recording it (deterministically) if it is missing.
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
    if let Ok(bytes) = std::fs::read(&path) {
        match bincode::deserialize::<LegStateData>(&bytes).ok() {
            Some(data) if data.len() >= steps => return Ok(data),
            // Recorded again, deterministically: say so, as it takes minutes.
            _ => progress(&format!(
                "{} is not a recording of {steps} steps this build reads: recording it again",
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
    let bytes = bincode::serialize(&data).expect("data serialises");
    write_atomic(&path, &bytes).map_err(io_error(&path))?;
    Ok(data)
}
