//! A discriminator run: record the data once, then train the encoder epoch by epoch with
//! checkpoints that resume mid-epoch exactly.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use ftcpg_control::DISCRIMINATOR_HISTORY;
use ftcpg_rand::SplitMix64;
use ftcpg_robot::Leg;
use serde::{Deserialize, Serialize};

use super::config::DiscriminatorConfig;
use super::data::LegStateData;
use super::recording::{
    ON_POLICY_TRAIN_FILE, ON_POLICY_VALIDATION_FILE, TRAIN_DATA_FILE, VALIDATION_DATA_FILE,
    load_walkers, recorded_data,
};
use super::report::{
    CLASSES, DiscriminatorReport, JOINTS, cross_entropy, predicted_health, report,
};
use crate::checkpoint::write_atomic;
use crate::run_error::{TrainError, io_error, read_error};
use crate::runner::{CONFIG_FILE, METRICS_FILE, StopReason};
use ftcpg_learn::nn::{Adam, Encoder, EncoderCache, EncoderShape, Normalizer, clip_grad_norm};

pub use ftcpg_schema::files::DISCRIMINATOR_CHECKPOINT_FILE;
/// 2: reports hold one accuracy per joint named (3 or 12); 1 held 3 (a build before
/// discriminators of any leg, in git history before this version's reader was dropped).
pub(super) const FORMAT_VERSION: u32 = 2;

/// Everything needed to continue: the encoder, its optimiser, and where in which epoch.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DiscriminatorCheckpoint {
    pub format_version: u32,
    pub config_toml: String,
    pub encoder: Encoder,
    pub adam: Adam,
    pub normalizer: Normalizer,
    pub epoch: u32,
    /// Minibatches of `epoch` already done.
    pub batch: usize,
    pub updates: u64,
    pub wall_seconds: f64,
    /// The validation report after the last finished epoch.
    pub report: Option<DiscriminatorReport>,
}

/// The labels of the given steps, one row of [`LegStateData::joints`] per step.
fn labels(data: &LegStateData, steps: &[usize]) -> Vec<u8> {
    let mut out = Vec::with_capacity(steps.len() * data.joints());
    for &i in steps {
        data.push_labels(i, &mut out);
    }
    out
}

#[derive(Debug)]
pub struct DiscriminatorRun {
    pub config: DiscriminatorConfig,
    pub dir: PathBuf,
    pub state: DiscriminatorCheckpoint,
}

impl DiscriminatorRun {
    /// A fresh run in `dir` (refuses one that holds a checkpoint); checks both policies load.
    pub fn start(config: DiscriminatorConfig, dir: &Path) -> Result<Self, TrainError> {
        config.validate()?;
        let checkpoint = dir.join(DISCRIMINATOR_CHECKPOINT_FILE);
        if checkpoint.exists() {
            return Err(TrainError::Io {
                path: dir.display().to_string(),
                source: std::io::Error::new(
                    std::io::ErrorKind::AlreadyExists,
                    "holds a run already; use --resume or another --out",
                ),
            });
        }
        load_walkers(&config)?;
        std::fs::create_dir_all(dir).map_err(io_error(dir))?;
        write_atomic(&dir.join(CONFIG_FILE), config.to_toml().as_bytes()).map_err(io_error(dir))?;
        let d = &config.discriminator;
        let shape = EncoderShape {
            steps: DISCRIMINATOR_HISTORY,
            features: config.features(),
            width: d.width,
            heads: d.heads,
            feed_forward: d.feed_forward,
            classes: config.joints() * CLASSES,
        };
        let encoder = Encoder::new(shape, &mut SplitMix64::new(config.run.seed));
        let state = DiscriminatorCheckpoint {
            format_version: FORMAT_VERSION,
            config_toml: config.to_toml(),
            adam: Adam::new(encoder.params.len()),
            encoder,
            normalizer: Normalizer::new(config.features()),
            epoch: 0,
            batch: 0,
            updates: 0,
            wall_seconds: 0.0,
            report: None,
        };
        Ok(Self {
            config,
            dir: dir.to_path_buf(),
            state,
        })
    }

    pub fn load_checkpoint(path: &Path) -> Result<DiscriminatorCheckpoint, TrainError> {
        let bytes = std::fs::read(path).map_err(read_error(path))?;
        let corrupt = |reason: String| {
            TrainError::Checkpoint(crate::checkpoint::CheckpointError::Corrupt {
                path: path.display().to_string(),
                reason,
            })
        };
        // The format version is the first field, so a file of another version says which
        // even where the rest no longer parses.
        let version = |v: u32| {
            corrupt(format!(
                "format version {v} (this build reads {FORMAT_VERSION})"
            ))
        };
        let c: DiscriminatorCheckpoint = match bincode::deserialize(&bytes) {
            Ok(c) => c,
            Err(e) => {
                return Err(match bincode::deserialize::<u32>(&bytes) {
                    Ok(v) if v != FORMAT_VERSION => version(v),
                    _ => corrupt(e.to_string()),
                });
            }
        };
        if c.format_version != FORMAT_VERSION {
            return Err(version(c.format_version));
        }
        let expected: usize = c.encoder.shape.part_sizes().iter().sum();
        if c.encoder.params.len() != expected
            || c.adam.m.len() != expected
            || c.normalizer.dim() != c.encoder.shape.features
        {
            return Err(corrupt(
                "its encoder's shape does not match its parameters".into(),
            ));
        }
        Ok(c)
    }

    pub fn resume(dir: &Path) -> Result<Self, TrainError> {
        let state = Self::load_checkpoint(&dir.join(DISCRIMINATOR_CHECKPOINT_FILE))?;
        let config = DiscriminatorConfig::from_toml(&state.config_toml)?;
        Ok(Self {
            config,
            dir: dir.to_path_buf(),
            state,
        })
    }

    fn save(&self) -> Result<(), TrainError> {
        let path = self.dir.join(DISCRIMINATOR_CHECKPOINT_FILE);
        write_atomic(
            &path,
            &bincode::serialize(&self.state).expect("checkpoints serialise"),
        )
        .map_err(io_error(&path))
    }

    /// Normalised windows of the given steps, [n × 10 × 73] (or × 49 of s^pd).
    fn windows(&self, data: &LegStateData, steps: &[usize]) -> Vec<f32> {
        let w = DISCRIMINATOR_HISTORY * self.config.features();
        let mut x = vec![0.0; steps.len() * w];
        for (out, &i) in x.chunks_exact_mut(w).zip(steps) {
            data.window(i, out);
        }
        self.state.normalizer.apply(&mut x);
        x
    }

    /// The encoder's report on `data`.
    pub fn evaluate(&self, data: &LegStateData) -> DiscriminatorReport {
        let (mut predictions, mut loss) = (Vec::with_capacity(data.len()), 0.0);
        let all: Vec<usize> = (0..data.len()).collect();
        for chunk in all.chunks(1024) {
            let x = self.windows(data, chunk);
            let logits = self.state.encoder.forward(&x, chunk.len(), None);
            let labels = labels(data, chunk);
            let (l, _, p) = cross_entropy(&logits, &labels);
            loss += l * chunk.len() as f32 / data.len() as f32;
            predictions.extend(p);
        }
        report(data, &predictions, loss)
    }

    /// Records the data if needed, then trains until the configured epochs, `max_seconds` of
    /// this chunk, or `stop`; checkpoints after every epoch and when it stops.
    pub fn train(
        &mut self,
        max_seconds: Option<f64>,
        stop: &AtomicBool,
        mut progress: impl FnMut(&str),
    ) -> Result<StopReason, TrainError> {
        let clock = Instant::now();
        let prior = self.state.wall_seconds;
        let d = self.config.discriminator.clone();
        progress(&format!(
            "recording {} training and {} validation steps",
            d.train_steps, d.validation_steps
        ));
        let mut train = recorded_data(
            &self.config,
            &self.dir,
            TRAIN_DATA_FILE,
            d.train_steps,
            self.config.run.seed,
            None,
            &mut progress,
        )?;
        let mut validation = recorded_data(
            &self.config,
            &self.dir,
            VALIDATION_DATA_FILE,
            d.validation_steps,
            !self.config.run.seed,
            None,
            &mut progress,
        )?;
        if self.state.updates == 0 {
            self.state.normalizer.update(&train.observations);
        }
        let metrics_path = self.dir.join(METRICS_FILE);
        let mut metrics =
            crate::metrics_file::open_for_append(&metrics_path, u64::from(self.state.epoch))?;
        let epoch_steps = |train: &LegStateData| train.epoch_steps(d.onset_steps, d.onset_repeats);
        let mut steps = epoch_steps(&train);
        let mut batches = steps.len().div_ceil(d.batch_size);
        let mut on_policy = false;
        let mut cache = EncoderCache::default();
        let mut grad = vec![0.0; self.state.encoder.params.len()];
        let (mut loss_sum, mut loss_count) = (0.0, 0usize);
        let reason = 'epochs: loop {
            if self.state.epoch >= d.epochs {
                break StopReason::Finished;
            }
            if d.on_policy_after_epochs > 0
                && self.state.epoch >= d.on_policy_after_epochs
                && !on_policy
            {
                progress(&format!(
                    "recording {} training and {} validation steps with the encoder in the loop",
                    d.on_policy_train_steps, d.on_policy_validation_steps
                ));
                let (encoder, normalizer) =
                    (self.state.encoder.clone(), self.state.normalizer.clone());
                let leg = self.config.env.faults.leg().unwrap_or(Leg::FrontLeft);
                let estimator = move |window: &[f32]| {
                    let mut x = window.to_vec();
                    normalizer.apply(&mut x);
                    predicted_health(&encoder.forward(&x, 1, None), leg)
                };
                let seed = self.config.run.seed.wrapping_add(0x0F0F_0F0F);
                let extra = recorded_data(
                    &self.config,
                    &self.dir,
                    ON_POLICY_TRAIN_FILE,
                    d.on_policy_train_steps,
                    seed,
                    Some(&estimator),
                    &mut progress,
                )?;
                train.append(extra);
                let extra = recorded_data(
                    &self.config,
                    &self.dir,
                    ON_POLICY_VALIDATION_FILE,
                    d.on_policy_validation_steps,
                    !seed,
                    Some(&estimator),
                    &mut progress,
                )?;
                validation.append(extra);
                steps = epoch_steps(&train);
                batches = steps.len().div_ceil(d.batch_size);
                on_policy = true;
            }
            // The epoch's order depends only on the seed and the epoch, so a resumed run
            // continues with the very minibatches it would have seen.
            let mut rng = SplitMix64::new(
                self.config.run.seed
                    ^ (u64::from(self.state.epoch) + 1).wrapping_mul(0xD1B5_4A32_D192_ED03),
            );
            let mut order = steps.clone();
            for i in (1..order.len()).rev() {
                order.swap(i, rng.below(i as u64 + 1) as usize);
            }
            while self.state.batch < batches {
                if stop.load(Ordering::SeqCst) {
                    break 'epochs StopReason::Interrupted;
                }
                if max_seconds.is_some_and(|m| clock.elapsed().as_secs_f64() >= m) {
                    break 'epochs StopReason::TimeLimit;
                }
                let first = self.state.batch * d.batch_size;
                let batch = &order[first..(first + d.batch_size).min(order.len())];
                let x = self.windows(&train, batch);
                let labels = labels(&train, batch);
                let logits = self
                    .state
                    .encoder
                    .forward(&x, batch.len(), Some(&mut cache));
                let (loss, d_logits, _) = cross_entropy(&logits, &labels);
                grad.fill(0.0);
                self.state.encoder.backward(&cache, &d_logits, &mut grad);
                clip_grad_norm(&mut [&mut grad], d.max_grad_norm);
                self.state
                    .adam
                    .step(&mut self.state.encoder.params, &grad, d.learning_rate);
                (loss_sum, loss_count) = (loss_sum + loss, loss_count + 1);
                self.state.updates += 1;
                self.state.batch += 1;
            }
            let report = self.evaluate(&validation);
            self.state.wall_seconds = prior + clock.elapsed().as_secs_f64();
            let line = ftcpg_schema::metrics::EpochLine {
                epoch: self.state.epoch + 1,
                train_loss: loss_sum / loss_count.max(1) as f32,
                wall_seconds: self.state.wall_seconds,
                validation: report.clone(),
            };
            let text = serde_json::to_string(&line).expect("metrics serialise");
            writeln!(metrics, "{text}").map_err(io_error(&metrics_path))?;
            // Per kind of joint, over the legs a discriminator for any leg covers.
            let a = &report.settled_joint_accuracy;
            let kind = |k: usize| {
                let of: Vec<f32> = a.iter().skip(k).step_by(JOINTS).copied().collect();
                of.iter().sum::<f32>() / of.len().max(1) as f32
            };
            progress(&format!(
                "epoch {}/{}: train loss {:.4}, validation loss {:.4}, settled accuracy hip {:.3} thigh {:.3} calf {:.3} leg {:.3}, detection median {:?} steps",
                line.epoch,
                d.epochs,
                line.train_loss,
                report.loss,
                kind(0),
                kind(1),
                kind(2),
                report.settled_leg_accuracy,
                report.detection_steps_median
            ));
            (loss_sum, loss_count) = (0.0, 0);
            self.state.report = Some(report);
            self.state.epoch += 1;
            self.state.batch = 0;
            self.save()?;
        };
        self.state.wall_seconds = prior + clock.elapsed().as_secs_f64();
        self.save()?;
        Ok(reason)
    }
}
