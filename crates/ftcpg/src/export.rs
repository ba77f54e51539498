//! `ftcpg export`: a trained run → `models/<name>/` with NNEF, ONNX and a model card.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use clap::Args;
use ftcpg_env::EnvConfig;
use ftcpg_env::FaultSampling;
use ftcpg_env::interface::{INTERFACE_FILE, PolicyInterface, robot_sha256};
use ftcpg_robot::Leg;
use ftcpg_train::average::average_snapshots;
use ftcpg_train::checkpoint::{Checkpoint, write_atomic};
use ftcpg_train::config::TrainConfig;
use ftcpg_train::discriminator::{
    DISCRIMINATOR_CHECKPOINT_FILE, DiscriminatorConfig, DiscriminatorRun,
};
use ftcpg_train::export::{encoder_weights, policy_weights};
use ftcpg_train::phase::Phase;
use ftcpg_train::runner::{CHECKPOINT_FILE, COMMANDS_FILE};
use serde::Serialize;

pub use ftcpg_env::interface::{CARD_FILE, NNEF_FILE, ONNX_FILE};
/// What a card's `files` lists: the network twice and its interface.
const MODEL_FILES: [(&str, &str); 3] = [
    ("nnef", NNEF_FILE),
    ("onnx", ONNX_FILE),
    ("interface", INTERFACE_FILE),
];

/// `policy.json` of a model of `kind` trained in `env`, checked against its network's sizes.
fn interface_json(
    kind: &str,
    leg: Option<Leg>,
    env: &EnvConfig,
    inputs: usize,
    outputs: usize,
) -> Result<String> {
    let interface = PolicyInterface::new(kind, leg, env, &robot_sha256())
        .with_context(|| format!("no interface is known for models of kind {kind}"))?;
    if let Some(mismatch) = interface.mismatch(inputs, outputs) {
        bail!("{mismatch}");
    }
    Ok(serde_json::to_string_pretty(&interface)?)
}

/// Writes `policy.json` into a model folder from its card (for a folder exported before the
/// interface was part of one) and lists it in the card's `files`.
pub fn write_interface(model: &Path) -> Result<()> {
    let card_path = model.join(CARD_FILE);
    let text = std::fs::read_to_string(&card_path)
        .with_context(|| format!("cannot read {}", card_path.display()))?;
    let mut card: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{} is not JSON", card_path.display()))?;
    let field = |name: &str| {
        card.get(name)
            .with_context(|| format!("{} has no {name:?}", card_path.display()))
    };
    let kind = field("kind")?.as_str().unwrap_or_default().to_owned();
    let leg: Option<Leg> = serde_json::from_value(field("leg")?.clone())?;
    let env: EnvConfig = serde_json::from_value(
        field("config")?
            .get("env")
            .cloned()
            .with_context(|| format!("{} has no config.env", card_path.display()))?,
    )
    .with_context(|| format!("{}: config.env", card_path.display()))?;
    let dim =
        |name: &str| -> Result<usize> { Ok(field(name)?.as_u64().unwrap_or_default() as usize) };
    let interface = interface_json(&kind, leg, &env, dim("input_dim")?, dim("output_dim")?)?;
    card["files"] = serde_json::to_value(MODEL_FILES)?;
    let card_json = serde_json::to_string_pretty(&card)?;
    write_model(
        model,
        &[
            (INTERFACE_FILE, interface.as_bytes()),
            (CARD_FILE, card_json.as_bytes()),
        ],
    )
}

#[derive(Args, Debug)]
pub struct ExportArgs {
    /// Run folder with a checkpoint (from `ftcpg train`).
    #[arg(long)]
    pub run: PathBuf,
    /// Model folder to write (e.g. models/healthy).
    #[arg(long)]
    pub out: PathBuf,
    /// Earlier snapshots of the same run (checkpoint files) to average with the run's
    /// checkpoint: a policy less tied to the noise of the iteration the run stopped at.
    #[arg(long = "average", value_name = "CHECKPOINT")]
    pub average: Vec<PathBuf>,
}

/// A snapshot that went into an averaged policy.
#[derive(Serialize)]
struct AveragedSnapshot {
    checkpoint: String,
    iteration: u64,
}

#[derive(Serialize)]
struct Training {
    /// Every `ftcpg train` invocation that made the run (a first one, then each --resume).
    commands: Vec<String>,
    seed: u64,
    iterations: u64,
    samples: u64,
    wall_seconds: f64,
    machine: String,
}

/// The model card: what the model is and how it was made.
#[derive(Serialize)]
struct Card {
    name: String,
    kind: &'static str,
    /// The leg a fault policy was trained for.
    leg: Option<Leg>,
    input_dim: usize,
    output_dim: usize,
    files: [(&'static str, &'static str); 3],
    git_revision: String,
    training: Training,
    config: toml::Value,
    /// The snapshots whose uniform average this policy is (`ftcpg export --average`), the
    /// run's checkpoint last; empty for a policy exported as trained.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    averaged: Vec<AveragedSnapshot>,
    /// `ftcpg eval --update-card` adds one entry per distinct command.
    evaluations: Vec<serde_json::Value>,
}

/// `git describe`-like revision of the working tree, with `-dirty` when it has changes.
pub fn git_revision() -> String {
    let out = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
    };
    let rev = out(&["rev-parse", "--short=12", "HEAD"])
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned());
    let dirty = out(&["status", "--porcelain", "--untracked-files=no"])
        .is_some_and(|o| !o.stdout.is_empty());
    match rev {
        Some(r) if dirty => format!("{r}-dirty"),
        Some(r) => r,
        None => "unknown".into(),
    }
}

pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_owned())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_owned());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{cores} cores, {cpu}")
}

fn run_commands(run: &Path) -> Result<Vec<String>> {
    let path = run.join(COMMANDS_FILE);
    Ok(std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?
        .lines()
        .map(str::to_owned)
        .collect())
}

fn model_name(out: &Path) -> String {
    out.file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("model")
        .to_owned()
}

fn write_model(out: &Path, files: &[(&str, &[u8])]) -> Result<()> {
    for (file, bytes) in files {
        let path: PathBuf = out.join(file);
        write_atomic(&path, bytes).with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// The discriminator's card: how it was made and its validation figures.
#[derive(Serialize)]
struct DiscriminatorCard<'a> {
    name: String,
    kind: &'static str,
    leg: Option<Leg>,
    input_dim: usize,
    output_dim: usize,
    /// Input: the last 10 s^h, oldest first; output: logits per joint (hip, thigh, calf) of
    /// healthy / locked / power loss.
    layout: &'static str,
    files: [(&'static str, &'static str); 3],
    git_revision: String,
    training: DiscriminatorTraining,
    config: toml::Value,
    /// The figures on the validation recording after the last epoch.
    validation: Option<&'a ftcpg_train::discriminator::DiscriminatorReport>,
}

#[derive(Serialize)]
struct DiscriminatorTraining {
    commands: Vec<String>,
    seed: u64,
    epochs: u32,
    updates: u64,
    train_steps: usize,
    validation_steps: usize,
    wall_seconds: f64,
    machine: String,
}

fn export_discriminator(args: &ExportArgs) -> Result<()> {
    let state = DiscriminatorRun::load_checkpoint(&args.run.join(DISCRIMINATOR_CHECKPOINT_FILE))?;
    let config = DiscriminatorConfig::from_toml(&state.config_toml)?;
    let weights = encoder_weights(&state.encoder, &state.normalizer);
    let nnef = ftcpg_nn::write_encoder_nnef(&weights)?;
    ftcpg_nn::Network::from_nnef(&nnef).context("the exported NNEF does not load back")?;
    let onnx = ftcpg_nn::write_encoder_onnx(&weights)?;
    let leg = match config.env.faults {
        FaultSampling::Leg(leg) => Some(leg),
        FaultSampling::None | FaultSampling::AnyLeg => None,
    };
    let card = DiscriminatorCard {
        name: model_name(&args.out),
        kind: if config.env.faults == FaultSampling::AnyLeg {
            "discriminator_any_leg"
        } else {
            "discriminator"
        },
        leg,
        input_dim: weights.input_dim(),
        output_dim: weights.output_dim(),
        layout: if config.env.faults == FaultSampling::AnyLeg {
            "input [1, 730] = 10 × s^h (73), oldest first; output [1, 36] = FL, FR, HL, HR × hip, thigh, calf × (healthy, locked, power loss) logits"
        } else {
            "input [1, 730] = 10 × s^h (73), oldest first; output [1, 9] = hip, thigh, calf × (healthy, locked, power loss) logits"
        },
        files: MODEL_FILES,
        git_revision: git_revision(),
        training: DiscriminatorTraining {
            commands: run_commands(&args.run)?,
            seed: config.run.seed,
            epochs: state.epoch,
            updates: state.updates,
            train_steps: config.discriminator.train_steps,
            validation_steps: config.discriminator.validation_steps,
            wall_seconds: state.wall_seconds,
            machine: machine(),
        },
        config: toml::from_str(&state.config_toml)?,
        validation: state.report.as_ref(),
    };
    let card_json = serde_json::to_string_pretty(&card)?;
    let interface = interface_json(card.kind, leg, &config.env, card.input_dim, card.output_dim)?;
    write_model(
        &args.out,
        &[
            (NNEF_FILE, &nnef),
            (ONNX_FILE, &onnx),
            (INTERFACE_FILE, interface.as_bytes()),
            (CARD_FILE, card_json.as_bytes()),
        ],
    )?;
    eprintln!(
        "wrote {} (discriminator {} → {}, epoch {})",
        display(&args.out),
        card.input_dim,
        card.output_dim,
        state.epoch
    );
    Ok(())
}

pub fn export(args: &ExportArgs) -> Result<()> {
    if args.run.join(DISCRIMINATOR_CHECKPOINT_FILE).exists() {
        if !args.average.is_empty() {
            bail!(
                "{} is a discriminator run: --average averages policy snapshots only",
                display(&args.run)
            );
        }
        return export_discriminator(args);
    }
    let checkpoint_path = args.run.join(CHECKPOINT_FILE);
    let mut checkpoint = Checkpoint::load(&checkpoint_path)?;
    let mut averaged = Vec::new();
    if !args.average.is_empty() {
        let mut snapshots = Vec::new();
        for path in &args.average {
            snapshots.push(Checkpoint::load(path)?.ppo);
        }
        snapshots.push(checkpoint.ppo.clone());
        averaged = args
            .average
            .iter()
            .chain([&checkpoint_path])
            .zip(&snapshots)
            .map(|(path, s)| AveragedSnapshot {
                checkpoint: display(path),
                iteration: s.iteration,
            })
            .collect();
        checkpoint.ppo = average_snapshots(&snapshots)?;
    }
    let weights = policy_weights(&checkpoint.ppo);
    let nnef = ftcpg_nn::write_nnef(&weights)?;
    // Refuse to write what tract cannot load.
    ftcpg_nn::Network::from_nnef(&nnef).context("the exported NNEF does not load back")?;
    let onnx = ftcpg_nn::write_onnx(&weights)?;
    let config: toml::Value = toml::from_str(&checkpoint.config_toml)?;
    let train_config = TrainConfig::from_toml(&checkpoint.config_toml)?;
    let phase = Phase::of(&train_config);
    let leg = match train_config.env.faults {
        FaultSampling::Leg(leg) => Some(leg),
        FaultSampling::None | FaultSampling::AnyLeg => None,
    };
    let commands = run_commands(&args.run)?;
    let name = model_name(&args.out);
    let card = Card {
        name,
        kind: phase.kind(),
        leg,
        input_dim: weights.input_dim(),
        output_dim: weights.output_dim(),
        files: MODEL_FILES,
        git_revision: git_revision(),
        training: Training {
            commands,
            seed: train_config.run.seed,
            iterations: checkpoint.ppo.iteration,
            samples: checkpoint.ppo.samples,
            wall_seconds: checkpoint.wall_seconds,
            machine: machine(),
        },
        config,
        averaged,
        evaluations: Vec::new(),
    };
    let card_json = serde_json::to_string_pretty(&card)?;
    let interface = interface_json(
        card.kind,
        leg,
        &train_config.env,
        card.input_dim,
        card.output_dim,
    )?;
    write_model(
        &args.out,
        &[
            (NNEF_FILE, &nnef),
            (ONNX_FILE, &onnx),
            (INTERFACE_FILE, interface.as_bytes()),
            (CARD_FILE, card_json.as_bytes()),
        ],
    )?;
    eprintln!(
        "wrote {} ({} → {}, iteration {}{})",
        display(&args.out),
        card.input_dim,
        card.output_dim,
        card.training.iterations,
        if card.averaged.is_empty() {
            String::new()
        } else {
            format!(", the average of {} snapshots", card.averaged.len())
        }
    );
    Ok(())
}

fn display(p: &Path) -> String {
    p.display().to_string()
}
