//! `ftcpg export`: a trained run → `models/<name>/` with NNEF, ONNX and a model card.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use clap::Args;
use ftcpg_env::EnvConfig;
use ftcpg_env::interface::{PolicyInterface, robot_sha256};
use ftcpg_env::layout::HISTORY_LEN;
use ftcpg_robot::Leg;
use ftcpg_schema::files::{
    CARD_FILE, CHECKPOINT_FILE, COMMANDS_FILE, DISCRIMINATOR_CHECKPOINT_FILE, INTERFACE_FILE,
    MODEL_FILES, NNEF_FILE, ONNX_FILE, write_atomic,
};
use ftcpg_schema::{AveragedSnapshot, ModelCard, ModelKind, Training, TrainingLength};
use ftcpg_train::average::average_snapshots;
use ftcpg_train::checkpoint::Checkpoint;
use ftcpg_train::config::TrainConfig;
use ftcpg_train::discriminator::{DiscriminatorConfig, DiscriminatorRun};
use ftcpg_train::export::{encoder_weights, policy_weights};
use ftcpg_train::phase::Phase;

/// What a card's `files` lists: the network twice and its interface.
fn model_files() -> Vec<(String, String)> {
    MODEL_FILES
        .iter()
        .map(|(role, file)| ((*role).to_owned(), (*file).to_owned()))
        .collect()
}

/// `policy.json` of a model of `kind` trained in `env`, checked against its network's sizes.
fn interface_json(
    kind: ModelKind,
    leg: Option<Leg>,
    env: &EnvConfig,
    inputs: usize,
    outputs: usize,
) -> Result<String> {
    let interface = PolicyInterface::new(kind, leg, env, &robot_sha256());
    if let Some(mismatch) = interface.mismatch(inputs, outputs) {
        bail!("{mismatch}");
    }
    Ok(serde_json::to_string_pretty(&interface)?)
}

/// Writes `policy.json` into a model folder from its card (for a folder exported before the
/// interface was part of one) and lists it in the card's `files`.
pub fn write_interface(model: &Path) -> Result<()> {
    let card_path = model.join(CARD_FILE);
    let bytes = std::fs::read(&card_path)
        .with_context(|| format!("cannot read {}", card_path.display()))?;
    let mut card = ModelCard::from_json(&bytes)
        .with_context(|| format!("{} is not a model card", card_path.display()))?;
    let env: EnvConfig = serde_json::from_value(
        card.config
            .as_ref()
            .and_then(|c| c.get("env"))
            .cloned()
            .with_context(|| format!("{} has no config.env", card_path.display()))?,
    )
    .with_context(|| format!("{}: config.env", card_path.display()))?;
    let interface = interface_json(card.kind, card.leg, &env, card.input_dim, card.output_dim)?;
    card.files = model_files();
    let card_json = card.to_json();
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

/// A model folder's four files: the network as NNEF and ONNX, its interface and its card.
fn write_network(
    out: &Path,
    card: &ModelCard,
    env: &EnvConfig,
    nnef: &[u8],
    onnx: &[u8],
) -> Result<()> {
    let interface = interface_json(card.kind, card.leg, env, card.input_dim, card.output_dim)?;
    let card_json = card.to_json();
    write_model(
        out,
        &[
            (NNEF_FILE, nnef),
            (ONNX_FILE, onnx),
            (INTERFACE_FILE, interface.as_bytes()),
            (CARD_FILE, card_json.as_bytes()),
        ],
    )
}

fn export_discriminator(args: &ExportArgs) -> Result<()> {
    let state = DiscriminatorRun::load_checkpoint(&args.run.join(DISCRIMINATOR_CHECKPOINT_FILE))?;
    let config = DiscriminatorConfig::from_toml(&state.config_toml)?;
    let weights = encoder_weights(&state.encoder, &state.normalizer);
    let nnef = ftcpg_nn::write_encoder_nnef(&weights)?;
    ftcpg_nn::Network::from_nnef(&nnef).context("the exported NNEF does not load back")?;
    let onnx = ftcpg_nn::write_encoder_onnx(&weights)?;
    let leg = config.env.faults.leg();
    let card = ModelCard {
        name: model_name(&args.out),
        kind: config.kind(),
        leg,
        input_dim: weights.input_dim(),
        output_dim: weights.output_dim(),
        layout: Some(discriminator_layout(
            &config,
            weights.input_dim(),
            weights.output_dim(),
        )),
        fault_outputs: ftcpg_schema::FaultOutputs::All,
        files: model_files(),
        git_revision: Some(git_revision()),
        training: Some(Training {
            commands: run_commands(&args.run)?,
            seed: config.run.seed,
            length: TrainingLength::Discriminator {
                epochs: state.epoch,
                updates: state.updates,
                train_steps: config.discriminator.train_steps,
                validation_steps: config.discriminator.validation_steps,
            },
            wall_seconds: state.wall_seconds,
            machine: machine(),
        }),
        config: Some(config_json(&state.config_toml)?),
        averaged: Vec::new(),
        evaluations: Vec::new(),
        validation: state.report.clone(),
        uploaded: None,
    };
    write_network(&args.out, &card, &config.env, &nnef, &onnx)?;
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
    let train_config = TrainConfig::from_toml(&checkpoint.config_toml)?;
    let weights = policy_weights(&checkpoint.ppo, train_config.env.fault_outputs);
    let nnef = ftcpg_nn::write_nnef(&weights)?;
    // Refuse to write what tract cannot load.
    ftcpg_nn::Network::from_nnef(&nnef).context("the exported NNEF does not load back")?;
    let onnx = ftcpg_nn::write_onnx(&weights)?;
    let phase = Phase::of(&train_config);
    let leg = train_config.env.faults.leg();
    let commands = run_commands(&args.run)?;
    let name = model_name(&args.out);
    let card = ModelCard {
        name,
        kind: phase.kind(),
        leg,
        input_dim: weights.input_dim(),
        output_dim: weights.output_dim(),
        layout: None,
        fault_outputs: train_config.env.fault_outputs,
        files: model_files(),
        git_revision: Some(git_revision()),
        training: Some(Training {
            commands,
            seed: train_config.run.seed,
            length: TrainingLength::Ppo {
                iterations: checkpoint.ppo.iteration,
                samples: checkpoint.ppo.samples,
            },
            wall_seconds: checkpoint.wall_seconds,
            machine: machine(),
        }),
        config: Some(config_json(&checkpoint.config_toml)?),
        averaged,
        evaluations: Vec::new(),
        validation: None,
        uploaded: None,
    };
    write_network(&args.out, &card, &train_config.env, &nnef, &onnx)?;
    eprintln!(
        "wrote {} ({} → {}, iteration {}{})",
        display(&args.out),
        card.input_dim,
        card.output_dim,
        checkpoint.ppo.iteration,
        if card.averaged.is_empty() {
            String::new()
        } else {
            format!(", the average of {} snapshots", card.averaged.len())
        }
    );
    Ok(())
}

/// A run's TOML config as the card's JSON.
fn config_json(toml_text: &str) -> Result<serde_json::Value> {
    let value: toml::Value = toml::from_str(toml_text)?;
    Ok(serde_json::to_value(value)?)
}

/// What a discriminator's input and output hold, in words.
fn discriminator_layout(config: &DiscriminatorConfig, inputs: usize, outputs: usize) -> String {
    let joints = if config.joints() == 3 {
        "hip, thigh, calf"
    } else {
        "FL, FR, HL, HR × hip, thigh, calf"
    };
    let observation = if config.joint_status() { "s^pd" } else { "s^h" };
    format!(
        "input [1, {inputs}] = {HISTORY_LEN} × {observation} ({}), oldest first; output [1, {outputs}] = {joints} × (healthy, locked, power loss) logits",
        config.features()
    )
}

fn display(p: &Path) -> String {
    p.display().to_string()
}
