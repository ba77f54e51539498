//! `ftcpg walk`: the Go1 under an open-loop CPG gait, with optional timed faults.

use std::io::Write;
use std::time::Instant;

use anyhow::{Context, Result};
use ftcpg_cpg::{CpgParams, Modulation, OpenLoopGait};
use ftcpg_robot::RobotSpec;
use ftcpg_scenario::trajectory::{write_csv_header, write_csv_row};
use ftcpg_sim::{FaultEvent, FaultSchedule, SimConfig, Simulation};
use serde::Serialize;

/// Everything one walk needs.
#[derive(Clone, Debug)]
pub struct WalkSpec {
    pub cpg: CpgParams,
    pub modulation: Modulation,
    pub sim: SimConfig,
    pub seconds: f64,
    pub seed: u64,
    pub faults: Vec<FaultEvent>,
}

/// The summary `ftcpg walk --json` prints.
#[derive(Clone, Debug, Serialize)]
pub struct WalkReport {
    /// Forward displacement of the trunk along the world x axis (the start heading), m.
    pub distance_m: f64,
    /// Lateral displacement along world y, m.
    pub lateral_m: f64,
    /// Mean forward velocity in the trunk frame, m/s.
    pub mean_vx: f64,
    pub min_base_height_m: f64,
    pub fell: bool,
    /// Simulated time of the fall, s (absent if it did not fall).
    pub fell_at_s: Option<f64>,
    pub final_yaw_rad: f64,
    pub sim_seconds: f64,
    pub wall_seconds: f64,
    /// Physics steps per wall-clock second.
    pub steps_per_second: f64,
    pub gait: String,
    pub terrain: String,
    pub seed: u64,
    pub faults: Vec<String>,
}

/// Runs the walk; with `csv`, writes one row per physics step.
pub fn run_walk(spec: &WalkSpec, mut csv: Option<&mut dyn Write>) -> Result<WalkReport> {
    let robot = RobotSpec::go1();
    let mut sim = Simulation::new(robot.clone(), spec.sim, spec.seed)?;
    let mut gait = OpenLoopGait::new(spec.cpg, spec.modulation, &robot)?;
    let mut faults = FaultSchedule::new(spec.faults.clone());
    if let Some(out) = csv.as_deref_mut() {
        write_csv_header(out)?;
    }
    let dt = spec.sim.dt;
    let steps = (spec.seconds / dt as f64).round() as u64;
    let start = sim.sensors().base_position;
    let (mut sum_vx, mut min_height, mut fell_at) = (0.0f64, f64::MAX, None);
    let clock = Instant::now();
    for _ in 0..steps {
        faults.apply_due(&mut sim);
        let targets = gait.step(dt);
        sim.step(&targets);
        let s = sim.sensors();
        sum_vx += s.base_linear_velocity[0] as f64;
        min_height = min_height.min(s.base_height as f64);
        if fell_at.is_none() && s.fallen() {
            fell_at = Some(s.time);
        }
        if let Some(out) = csv.as_deref_mut() {
            write_csv_row(out, &sim, &gait.oscillators().observation(), &targets)
                .context("writing the trajectory CSV")?;
        }
    }
    let wall = clock.elapsed().as_secs_f64();
    let s = sim.sensors();
    Ok(WalkReport {
        distance_m: round4((s.base_position[0] - start[0]) as f64),
        lateral_m: round4((s.base_position[1] - start[1]) as f64),
        mean_vx: round4(sum_vx / steps.max(1) as f64),
        min_base_height_m: round4(if steps == 0 {
            s.base_height as f64
        } else {
            min_height
        }),
        fell: fell_at.is_some(),
        fell_at_s: fell_at,
        final_yaw_rad: round4(s.yaw() as f64),
        sim_seconds: sim.time(),
        wall_seconds: wall,
        steps_per_second: steps as f64 / wall.max(1e-9),
        gait: spec.cpg.gait.to_string(),
        terrain: spec.sim.terrain.to_string(),
        seed: spec.seed,
        faults: spec.faults.iter().map(ToString::to_string).collect(),
    })
}

/// f32 state printed as f64 carries noise digits; four decimals is 0.1 mm.
fn round4(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}
