//! `ftcpg eval`: the paper's protocol for one controller, as JSON or Markdown tables.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use ftcpg_control::{Controller, HealthyCpg, OpenLoopCpg};
use ftcpg_cpg::{CpgParams, Modulation};
use ftcpg_nn::Network;
use ftcpg_robot::{Leg, LegState, RobotSpec};
use ftcpg_sim::TerrainKind;
use ftcpg_train::checkpoint::write_atomic;
use ftcpg_train::eval::{EvalSpec, evaluate};

use crate::export::{CARD_FILE, NNEF_FILE};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ControllerKind {
    /// π^h driving the CPG (needs --model).
    Healthy,
    /// The CPG with the `ftcpg walk` defaults; ignores commands.
    OpenLoop,
}

#[derive(Args, Debug)]
pub struct EvalArgs {
    #[arg(long, value_enum, default_value = "healthy")]
    pub controller: ControllerKind,
    /// Model folder (with policy.nnef.tar), e.g. models/healthy.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Robots per leg state.
    #[arg(long, default_value_t = 100)]
    pub robots: usize,
    /// The leg whose states are evaluated.
    #[arg(long, default_value = "FL")]
    pub leg: Leg,
    /// `all` (27 states), `healthy`, or leg states like 120,222.
    #[arg(long, default_value = "healthy")]
    pub states: String,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long, default_value = "rough")]
    pub terrain: TerrainKind,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Record the figures in the model folder's card.json.
    #[arg(long)]
    pub update_card: bool,
}

fn parse_states(s: &str) -> Result<Vec<LegState>> {
    match s {
        "all" => Ok(LegState::all().collect()),
        "healthy" => Ok(vec![LegState::HEALTHY]),
        list => list
            .split(',')
            .map(|z| z.parse::<LegState>().map_err(anyhow::Error::msg))
            .collect(),
    }
}

pub fn eval(args: &EvalArgs) -> Result<()> {
    if !(1..=10_000).contains(&args.robots) {
        bail!("--robots {} is out of range [1, 10000]", args.robots);
    }
    let states = parse_states(&args.states)?;
    let spec = RobotSpec::go1();
    let (name, make): (String, Box<dyn Fn() -> Box<dyn Controller> + Sync>) = match args.controller
    {
        ControllerKind::Healthy => {
            let dir = args
                .model
                .as_ref()
                .context("--controller healthy needs --model DIR")?;
            let path = dir.join(NNEF_FILE);
            let bytes =
                std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
            let net = Network::from_nnef(&bytes)
                .with_context(|| format!("bad model {}", path.display()))?;
            // Check the shape once, up front, with a clear error.
            HealthyCpg::new(net.clone(), CpgParams::default(), &spec)?;
            let spec = spec.clone();
            let make = move || -> Box<dyn Controller> {
                Box::new(
                    HealthyCpg::new(net.clone(), CpgParams::default(), &spec)
                        .expect("checked above"),
                )
            };
            (
                format!("healthy CPG policy ({})", dir.display()),
                Box::new(make),
            )
        }
        ControllerKind::OpenLoop => {
            let make = move || -> Box<dyn Controller> {
                Box::new(
                    OpenLoopCpg::new(
                        CpgParams::default(),
                        Modulation::uniform(1.85, 1.5, 2.0),
                        &spec,
                    )
                    .expect("defaults are valid"),
                )
            };
            ("open-loop CPG trot".to_owned(), Box::new(make))
        }
    };
    let eval_spec = EvalSpec {
        robots: args.robots,
        seed: args.seed,
        leg: args.leg,
        states,
        terrain: args.terrain,
    };
    let clock = std::time::Instant::now();
    let report = evaluate(&name, make.as_ref(), &eval_spec)?;
    let seconds = clock.elapsed().as_secs_f64();
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        println!("{}", report.markdown());
        eprintln!("evaluated in {seconds:.1} s");
    }
    if args.update_card {
        let dir = args
            .model
            .as_ref()
            .context("--update-card needs --model DIR")?;
        let path = dir.join(CARD_FILE);
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let mut card: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("bad card {}", path.display()))?;
        let command = format!(
            "ftcpg eval --controller healthy --model {} --robots {} --leg {} --states {} --seed {} --terrain {}",
            dir.display(),
            args.robots,
            args.leg,
            args.states,
            args.seed,
            match args.terrain {
                TerrainKind::Flat => "flat",
                TerrainKind::Rough { .. } => "rough",
            }
        );
        card["evaluation"] =
            serde_json::json!({ "command": command, "report": report, "seconds": seconds });
        write_atomic(&path, serde_json::to_string_pretty(&card)?.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        eprintln!("recorded in {}", path.display());
    }
    Ok(())
}
