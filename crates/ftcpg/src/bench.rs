//! `ftcpg bench sim`: physics speed at our settings against rapier's defaults, in one run.

use std::time::Instant;

use anyhow::Result;
use clap::Args;
use ftcpg_robot::{JointHealth, JointId, RobotSpec};
use ftcpg_sim::reference::reference_trot;
use ftcpg_sim::{SimConfig, Simulation};
use rayon::prelude::*;
use serde::Serialize;

#[derive(Args, Debug, Clone)]
pub struct SimBenchOptions {
    /// Physics steps per robot per repetition.
    #[arg(long, default_value_t = 4000)]
    pub steps: u64,
    /// Repetitions; the median is reported.
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// Robots stepped in parallel (default: two per core).
    #[arg(long)]
    pub robots: Option<usize>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
pub struct SimBenchReport {
    /// The CPU the figures come from: they move by 2× or more between machines of one kind.
    pub cpu_model: String,
    pub threads: usize,
    pub solver_iterations_baseline: usize,
    pub solver_iterations_chosen: usize,
    /// One robot, rapier's default 4 solver iterations, µs per 5 ms step.
    pub baseline_us_per_step: f64,
    /// One robot at our settings.
    pub chosen_us_per_step: f64,
    pub chosen_steps_per_second: f64,
    /// baseline / chosen time per step.
    pub speedup_vs_baseline: f64,
    pub parallel_robots: usize,
    /// Steps per second of all robots together.
    pub parallel_steps_per_second: f64,
    /// parallel rate / (threads × single-robot rate).
    pub parallel_efficiency: f64,
    /// Largest deviation of a locked FL calf from its lock angle during 5 s of trotting, rad.
    pub chosen_lock_deviation_rad: f64,
    pub baseline_lock_deviation_rad: f64,
}

/// The CPU's model name as the OS reports it (`/proc/cpuinfo` on Linux), or "unknown".
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, name)| name.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".to_string())
}

fn time_steps(config: SimConfig, steps: u64) -> f64 {
    let mut sim = Simulation::new(RobotSpec::go1(), config, 0).expect("bench config is valid");
    let start = Instant::now();
    for k in 0..steps {
        sim.step(&reference_trot(k as f32 * config.dt));
    }
    start.elapsed().as_secs_f64() / steps as f64
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Locks the FL calf after 1 s of the reference trot and returns its largest drift over 5 s.
pub fn lock_deviation(config: SimConfig) -> f64 {
    let mut sim = Simulation::new(RobotSpec::go1(), config, 0).expect("bench config is valid");
    let calf = JointId::from_index(2).expect("FL_calf");
    let mut worst: f32 = 0.0;
    for k in 0..1200u64 {
        if k == 200 {
            sim.set_joint_health(calf, JointHealth::Locked);
        }
        sim.step(&reference_trot(k as f32 * config.dt));
        if k >= 200 {
            worst = worst.max((sim.sensors().q[2] - sim.lock_angle(calf)).abs());
        }
    }
    worst as f64
}

pub fn measure(opts: &SimBenchOptions) -> SimBenchReport {
    let chosen = SimConfig::default();
    let baseline = SimConfig {
        solver_iterations: 4,
        ..chosen
    };
    let threads = rayon::current_num_threads();
    let robots = opts.robots.unwrap_or(2 * threads).max(1);
    let repeats = opts.repeats.max(1);
    // Interleave so both see the same machine state.
    let (mut base, mut ours, mut par) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..repeats {
        base.push(time_steps(baseline, opts.steps));
        ours.push(time_steps(chosen, opts.steps));
        let start = Instant::now();
        (0..robots).into_par_iter().for_each(|_| {
            time_steps(chosen, opts.steps);
        });
        par.push((robots as u64 * opts.steps) as f64 / start.elapsed().as_secs_f64());
    }
    let (base, ours, par) = (median(base), median(ours), median(par));
    SimBenchReport {
        cpu_model: cpu_model(),
        threads,
        solver_iterations_baseline: baseline.solver_iterations,
        solver_iterations_chosen: chosen.solver_iterations,
        baseline_us_per_step: base * 1e6,
        chosen_us_per_step: ours * 1e6,
        chosen_steps_per_second: 1.0 / ours,
        speedup_vs_baseline: base / ours,
        parallel_robots: robots,
        parallel_steps_per_second: par,
        parallel_efficiency: par / (threads as f64 / ours),
        chosen_lock_deviation_rad: lock_deviation(chosen),
        baseline_lock_deviation_rad: lock_deviation(baseline),
    }
}

pub fn run_sim_bench(opts: &SimBenchOptions) -> Result<()> {
    let r = measure(opts);
    if opts.json {
        println!("{}", serde_json::to_string(&r)?);
        return Ok(());
    }
    println!(
        "one Go1, reference trot, 5 ms steps, median of {} x {} steps, on {}",
        opts.repeats, opts.steps, r.cpu_model
    );
    println!(
        "  rapier defaults ({} iterations): {:8.1} us/step  {:8.0} steps/s   lock drift {:.2} mrad",
        r.solver_iterations_baseline,
        r.baseline_us_per_step,
        1e6 / r.baseline_us_per_step,
        r.baseline_lock_deviation_rad * 1e3
    );
    println!(
        "  ftcpg settings  ({} iteration):  {:8.1} us/step  {:8.0} steps/s   lock drift {:.2} mrad",
        r.solver_iterations_chosen,
        r.chosen_us_per_step,
        r.chosen_steps_per_second,
        r.chosen_lock_deviation_rad * 1e3
    );
    println!(
        "  speed-up over rapier defaults: {:.2}x",
        r.speedup_vs_baseline
    );
    println!(
        "{} robots on {} threads: {:.0} steps/s in all, parallel efficiency {:.0} %",
        r.parallel_robots,
        r.threads,
        r.parallel_steps_per_second,
        r.parallel_efficiency * 100.0
    );
    Ok(())
}
