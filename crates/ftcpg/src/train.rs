//! `ftcpg train`: PPO from a TOML config, chunked and resumable.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, bail};
use clap::Args;
use ftcpg_learn::ppo::IterationStats;
use ftcpg_train::config::TrainConfig;
use ftcpg_train::config_file::read_config;
use ftcpg_train::discriminator::{
    DISCRIMINATOR_CHECKPOINT_FILE, DiscriminatorConfig, DiscriminatorRun,
};
use ftcpg_train::runner::{COMMANDS_FILE, Run, StopReason};

#[derive(Args, Debug)]
pub struct TrainArgs {
    /// Training config (TOML), e.g. configs/healthy.toml. With --resume it amends the run: only
    /// the keys of docs/training.md's "(amendable)" (run.iterations, [curriculum], the commands'
    /// single_axis_* and resample_seconds, the step sizes and [critic], the batch, the fall
    /// penalty and tracking_sigma(_yaw_rate) of env.rewards, [estimated_leg_state], [env.sudden_faults])
    /// may differ from the config the run started with.
    #[arg(long, required_unless_present = "resume")]
    pub config: Option<PathBuf>,
    /// Continue the run saved in this folder (its checkpoint, optimiser, normaliser and RNG).
    #[arg(long, value_name = "RUN_DIR")]
    pub resume: Option<PathBuf>,
    /// Output folder of a new run (default: runs/<run.name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Stop (with a checkpoint) after this many minutes of this chunk.
    #[arg(long)]
    pub max_minutes: Option<f64>,
    /// Override run.iterations (total, counting earlier chunks).
    #[arg(long)]
    pub iterations: Option<u64>,
}

/// Appends this invocation to the run's `commands.txt`, which model cards quote.
fn record_command(dir: &Path) -> Result<()> {
    let line = std::env::args()
        .enumerate()
        .map(|(i, a)| if i == 0 { "ftcpg".to_owned() } else { a })
        .collect::<Vec<_>>()
        .join(" ");
    let path = dir.join(COMMANDS_FILE);
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    writeln!(file, "{line}").with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

fn status_line(s: &IterationStats, total: u64, wall: f64, samples_per_iter: f64) -> String {
    let rate = samples_per_iter / (s.collect_seconds + s.learn_seconds).max(1e-9);
    let per_iter = wall / s.iteration.max(1) as f64;
    let eta_min = per_iter * (total.saturating_sub(s.iteration)) as f64 / 60.0;
    let episode = match (s.mean_episode_reward, s.tracking_rmse, s.fall_rate) {
        (Some(r), Some([vx, vy, wz]), Some(f)) => {
            format!(
                "ep reward {r:7.3} | rmse vx {vx:.3} vy {vy:.3} wz {wz:.3} | falls {:3.0}%",
                f * 100.0
            )
        }
        _ => "no episode ended".to_owned(),
    };
    format!(
        "it {:5}/{total} | step reward {:.4} | {episode} | std {:.2} | lr {:.1e} | {:5.0} samples/s | {:.1} min, ETA {:.0} min",
        s.iteration,
        s.mean_step_reward,
        s.mean_noise_std,
        s.learning_rate,
        rate,
        wall / 60.0,
        eta_min
    )
}

fn stop_flag() -> Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    // A second Ctrl-C while saving kills the process the usual way.
    ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    })
    .context("cannot install the Ctrl-C handler")?;
    Ok(stop)
}

fn report_stop(reason: StopReason, what: &str, dir: &Path) {
    let how = match reason {
        StopReason::Finished => "finished",
        StopReason::TimeLimit => "stopped at the time limit",
        StopReason::Interrupted => "interrupted",
    };
    eprintln!("{how} at {what}; checkpoint saved in {}", dir.display());
    if reason != StopReason::Finished {
        eprintln!("continue with: ftcpg train --resume {}", dir.display());
    }
}

/// `ftcpg train` for a discriminator config or run folder.
fn train_discriminator(args: &TrainArgs) -> Result<()> {
    let mut run = match (&args.resume, &args.config) {
        (Some(_), Some(_)) => {
            bail!("a discriminator run resumes with its own config: drop --config")
        }
        (Some(dir), None) => DiscriminatorRun::resume(dir)
            .with_context(|| format!("cannot resume {}", dir.display()))?,
        (None, Some(path)) => {
            let config = DiscriminatorConfig::load(path)?;
            let dir = args
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from("runs").join(&config.run.name));
            DiscriminatorRun::start(config, &dir)?
        }
        (None, None) => bail!("give --config FILE or --resume RUN_DIR"),
    };
    if let Some(n) = args.iterations {
        run.config.discriminator.epochs =
            u32::try_from(n).context("--iterations (epochs) is too large")?;
    }
    record_command(&run.dir)?;
    let stop = stop_flag()?;
    eprintln!(
        "training the discriminator {} in {} from epoch {} to {}",
        run.config.run.name,
        run.dir.display(),
        run.state.epoch,
        run.config.discriminator.epochs
    );
    let reason = run.train(args.max_minutes.map(|m| m * 60.0), &stop, |line| {
        eprintln!("{line}")
    })?;
    let what = format!("epoch {} ({} updates)", run.state.epoch, run.state.updates);
    report_stop(reason, &what, &run.dir);
    Ok(())
}

fn is_discriminator(args: &TrainArgs) -> bool {
    match (&args.resume, &args.config) {
        (Some(dir), _) => dir.join(DISCRIMINATOR_CHECKPOINT_FILE).exists(),
        (None, Some(path)) => {
            read_config(path).is_ok_and(|t| DiscriminatorConfig::is_discriminator(&t))
        }
        _ => false,
    }
}

pub fn train(args: &TrainArgs) -> Result<()> {
    if let Some(m) = args.max_minutes
        && !(m.is_finite() && m > 0.0)
    {
        bail!("--max-minutes {m} must be a positive number");
    }
    if is_discriminator(args) {
        return train_discriminator(args);
    }
    let mut run = match (&args.resume, &args.config) {
        (Some(dir), None) => {
            Run::resume(dir).with_context(|| format!("cannot resume {}", dir.display()))?
        }
        (Some(dir), Some(path)) => Run::resume_amended(dir, &TrainConfig::load(path)?)
            .with_context(|| format!("cannot resume {} with {}", dir.display(), path.display()))?,
        (None, Some(path)) => {
            let config = TrainConfig::load(path)?;
            let dir = args
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from("runs").join(&config.run.name));
            Run::start(config, &dir)?
        }
        (None, None) => bail!("give --config FILE or --resume RUN_DIR"),
    };
    if let Some(n) = args.iterations {
        run.config.run.iterations = n;
    }
    record_command(&run.dir)?;
    let stop = stop_flag()?;
    let total = run.config.run.iterations;
    let samples_per_iter = (run.config.run.num_envs * run.config.ppo.steps_per_env) as f64;
    let tty = std::io::stderr().is_terminal();
    eprintln!(
        "training {} in {} from iteration {} to {total}, {} envs",
        run.config.run.name,
        run.dir.display(),
        run.ppo.iteration,
        run.config.run.num_envs
    );
    let reason = run.train(args.max_minutes.map(|m| m * 60.0), &stop, |s, wall| {
        let line = status_line(s, total, wall, samples_per_iter);
        if tty {
            eprint!("\r{line}\x1b[K");
        } else if s.iteration.is_multiple_of(10) || s.iteration == total {
            eprintln!("{line}");
        }
    })?;
    if tty {
        eprintln!();
    }
    let what = format!(
        "iteration {} ({} samples)",
        run.ppo.iteration, run.ppo.samples
    );
    report_stop(reason, &what, &run.dir);
    Ok(())
}
