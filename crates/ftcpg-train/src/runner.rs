//! The training loop behind `ftcpg train`: iterate PPO, log metrics, checkpoint, stop cleanly.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use ftcpg_env::VecEnv;
use ftcpg_schema::metrics::IterationLine;
use serde::Serialize;

use crate::checkpoint::Checkpoint;
use crate::config::TrainConfig;
use crate::curriculum::LegStateCurriculum;
use crate::estimated::{DISCRIMINATOR_FILE, load_discriminator, read_discriminator};
use crate::phase::{FaultPhaseEnv, HEALTHY_POLICY_FILE, Phase, load_healthy_policy};
use crate::run_error::{TrainError, io_error, read_error};
use ftcpg_learn::ppo::{IterationStats, Ppo, VecEnvironment};
use resume_files::{keep_discriminator, load_curriculum, read};

pub use ftcpg_schema::files::{
    CHECKPOINT_FILE, COMMANDS_FILE, CONFIG_FILE, CURRICULUM_FILE, METRICS_FILE,
};

/// How the loop ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    Finished,
    TimeLimit,
    Interrupted,
}

/// A run in progress.
#[derive(Debug)]
pub struct Run {
    pub config: TrainConfig,
    pub dir: PathBuf,
    pub ppo: Ppo,
    /// Wall-clock seconds of earlier chunks.
    pub prior_seconds: f64,
    /// Phase 2 with `[curriculum]`: its counts so far.
    pub curriculum: Option<LegStateCurriculum>,
}

/// The environments of either phase.
enum PhaseEnvs {
    Healthy(VecEnv),
    Fault(Box<FaultPhaseEnv>),
}

impl PhaseEnvs {
    fn as_dyn(&mut self) -> &mut dyn VecEnvironment {
        match self {
            PhaseEnvs::Healthy(e) => e,
            PhaseEnvs::Fault(e) => e.as_mut(),
        }
    }
}

impl Run {
    /// A fresh run in `dir`; refuses to overwrite a folder that already holds a checkpoint.
    pub fn start(config: TrainConfig, dir: &Path) -> Result<Self, TrainError> {
        config.validate()?;
        if dir.join(CHECKPOINT_FILE).exists() {
            return Err(TrainError::Io {
                path: dir.display().to_string(),
                source: std::io::Error::new(
                    std::io::ErrorKind::AlreadyExists,
                    "holds a run already; use --resume or another --out",
                ),
            });
        }
        let io = io_error(dir);
        let phase = Phase::of(&config);
        // Check π^h before anything is written, so a bad path leaves no half-made run.
        let healthy_policy = match &config.run.healthy_model {
            Some(path) => {
                let bytes = std::fs::read(path).map_err(read_error(Path::new(path)))?;
                load_healthy_policy(&bytes, path)?;
                Some(bytes)
            }
            None => None,
        };
        let discriminator = config
            .estimated_leg_state
            .as_ref()
            .map(read_discriminator)
            .transpose()?;
        std::fs::create_dir_all(dir).map_err(io)?;
        crate::checkpoint::write_atomic(&dir.join(CONFIG_FILE), config.to_toml().as_bytes())
            .map_err(io)?;
        if let Some(bytes) = healthy_policy {
            crate::checkpoint::write_atomic(&dir.join(HEALTHY_POLICY_FILE), &bytes).map_err(io)?;
        }
        if let Some(bytes) = discriminator {
            crate::checkpoint::write_atomic(&dir.join(DISCRIMINATOR_FILE), &bytes).map_err(io)?;
        }
        let (obs_dim, act_dim) = phase.dims();
        let mut ppo = Ppo::new(config.ppo.clone(), obs_dim, act_dim, config.run.seed);
        configure_ppo(&mut ppo, &config);
        Ok(Self {
            curriculum: config
                .curriculum
                .map(|c| LegStateCurriculum::for_faults(c, config.env.faults)),
            config,
            dir: dir.to_path_buf(),
            ppo,
            prior_seconds: 0.0,
        })
    }

    /// Continues the run saved in `dir`, with the config it was started with.
    pub fn resume(dir: &Path) -> Result<Self, TrainError> {
        Self::resume_with(dir, None)
    }

    /// Continues the run in `dir` with `amended`, which may differ from the run's config only
    /// in [`crate::amend::AMENDABLE`] keys; the run's `config.toml` becomes `amended`.
    pub fn resume_amended(dir: &Path, amended: &TrainConfig) -> Result<Self, TrainError> {
        Self::resume_with(dir, Some(amended))
    }

    fn resume_with(dir: &Path, amended: Option<&TrainConfig>) -> Result<Self, TrainError> {
        let checkpoint = Checkpoint::load(&dir.join(CHECKPOINT_FILE))?;
        let stored = TrainConfig::from_toml(&checkpoint.config_toml)?;
        let config = match amended {
            Some(amended) => {
                let config = stored.amend(amended)?;
                keep_discriminator(dir, &config, &stored, true)?;
                let path = dir.join(CONFIG_FILE);
                crate::checkpoint::write_atomic(&path, config.to_toml().as_bytes())
                    .map_err(io_error(&path))?;
                config
            }
            None => {
                keep_discriminator(dir, &stored, &stored, false)?;
                stored.clone()
            }
        };
        let curriculum = match config.curriculum {
            Some(c) => Some(load_curriculum(
                dir,
                c,
                config.env.faults,
                checkpoint.ppo.iteration,
                stored.curriculum.is_some(),
            )?),
            None => None,
        };
        let mut ppo = checkpoint.ppo;
        if config.ppo.learning_rate != stored.ppo.learning_rate {
            // An amended learning rate is where the step size restarts; otherwise the adaptive
            // schedule goes on from the one it reached.
            ppo.learning_rate = config.ppo.learning_rate;
        }
        ppo.config = config.ppo.clone();
        configure_ppo(&mut ppo, &config);
        let run = Self {
            config,
            dir: dir.to_path_buf(),
            ppo,
            prior_seconds: checkpoint.wall_seconds,
            curriculum,
        };
        if amended.is_some() {
            // The checkpoint carries the config a plain resume reads: amend it now, so a chunk
            // stopped before its first save does not fall back to the old one.
            run.save(run.prior_seconds)?;
        }
        Ok(run)
    }

    pub fn save(&self, wall_seconds: f64) -> Result<(), TrainError> {
        if let Some(curriculum) = &self.curriculum {
            let path = self.dir.join(CURRICULUM_FILE);
            let text = curriculum.to_json(self.ppo.iteration);
            crate::checkpoint::write_atomic(&path, text.as_bytes()).map_err(io_error(&path))?;
        }
        Checkpoint::new(self.config.to_toml(), self.ppo.clone(), wall_seconds)
            .save(&self.dir.join(CHECKPOINT_FILE))?;
        Ok(())
    }

    /// Trains until the configured iterations, `max_seconds` of this chunk, or `stop`; saves a
    /// checkpoint every `checkpoint_every` iterations and when it stops.
    pub fn train(
        &mut self,
        max_seconds: Option<f64>,
        stop: &AtomicBool,
        mut progress: impl FnMut(&IterationStats, f64),
    ) -> Result<StopReason, TrainError> {
        let run = self.config.run.clone();
        // Each chunk draws new episodes: the env seed moves with the iteration it starts at.
        let env_seed = run.seed ^ self.ppo.iteration.wrapping_mul(0x2545_F491_4F6C_DD1D);
        // These first episodes are drawn before the curriculum's weights reach the envs, so
        // 1:1:1: a small bias at each chunk start, and the same on every replay.
        let envs = VecEnv::new(self.config.env, run.num_envs, env_seed)?;
        let mut envs = match Phase::of(&self.config) {
            Phase::Healthy | Phase::BaselinePd | Phase::JointMasking => PhaseEnvs::Healthy(envs),
            phase @ (Phase::Fault | Phase::AnyLegFault | Phase::Mixed) => {
                let healthy = if phase == Phase::Mixed {
                    None
                } else {
                    let path = self.dir.join(HEALTHY_POLICY_FILE);
                    Some(load_healthy_policy(
                        &read(&path)?,
                        &path.display().to_string(),
                    )?)
                };
                let mut env = FaultPhaseEnv::new(envs, healthy, self.curriculum.clone());
                if let Some(estimated) = &self.config.estimated_leg_state {
                    let path = self.dir.join(DISCRIMINATOR_FILE);
                    let net = load_discriminator(&read(&path)?, &path.display().to_string())?;
                    env = env.with_estimates(net, estimated.robots(run.num_envs));
                }
                PhaseEnvs::Fault(Box::new(env))
            }
        };
        let metrics_path = self.dir.join(METRICS_FILE);
        let io = io_error(&metrics_path);
        let mut metrics = crate::metrics_file::open_for_append(&metrics_path, self.ppo.iteration)?;
        let clock = Instant::now();
        let reason = loop {
            if self.ppo.iteration >= run.iterations {
                break StopReason::Finished;
            }
            if stop.load(Ordering::SeqCst) {
                break StopReason::Interrupted;
            }
            if max_seconds.is_some_and(|m| clock.elapsed().as_secs_f64() >= m) {
                break StopReason::TimeLimit;
            }
            match &mut envs {
                PhaseEnvs::Fault(e) => e.begin_iteration(self.ppo.iteration),
                PhaseEnvs::Healthy(e) => {
                    if let Some(masking) = self.config.env.joint_masking {
                        e.set_masked_share(masking.share_at(self.ppo.iteration));
                    }
                }
            }
            let stats = self.ppo.iterate(envs.as_dyn());
            if let PhaseEnvs::Fault(e) = &envs {
                self.curriculum = e.curriculum().cloned();
            }
            let wall = self.prior_seconds + clock.elapsed().as_secs_f64();
            let line = IterationLine {
                stats: stats.clone(),
                wall_seconds: wall,
                samples_per_second: (run.num_envs * self.config.ppo.steps_per_env) as f64
                    / (stats.collect_seconds + stats.learn_seconds),
            };
            let text = serde_json::to_string(&line).expect("metrics serialise");
            writeln!(metrics, "{text}").map_err(io)?;
            progress(&stats, wall);
            if self.ppo.iteration.is_multiple_of(run.checkpoint_every) {
                self.save(wall)?;
            }
        };
        metrics.flush().map_err(io)?;
        if let PhaseEnvs::Fault(e) = &envs {
            self.curriculum = e.curriculum().cloned();
        }
        self.save(self.prior_seconds + clock.elapsed().as_secs_f64())?;
        Ok(reason)
    }
}

/// What a run's config sets on its learner beyond `[ppo]`, at every start and resume (none of
/// it is in a checkpoint): the critic's own step size, and the outputs of a^f that
/// `env.fault_outputs` removes (none in phase 1).
pub fn configure_ppo(ppo: &mut Ppo, config: &TrainConfig) {
    ppo.critic_learning_rate = config.critic.map(|c| c.learning_rate);
    let outputs = config.env.fault_outputs;
    let unused = if outputs.is_all() {
        Vec::new()
    } else {
        (0..ppo.model.act_dim()).map(|i| !outputs.uses(i)).collect()
    };
    ppo.model.set_unused(unused);
}

mod resume_files;
