//! `ftcpg walk`: the Go1 under an open-loop CPG gait, with optional timed faults.

use std::io::Write;
use std::time::Instant;

use anyhow::{Context, Result};
use ftcpg_cpg::{CpgParams, Modulation, OpenLoopGait};
use ftcpg_robot::{NUM_JOINTS, RobotSpec};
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
            write_csv_row(out, &sim, &gait, &targets).context("writing the trajectory CSV")?;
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

fn write_csv_header(out: &mut dyn Write) -> std::io::Result<()> {
    let mut cols: Vec<String> = [
        "t", "x", "y", "z", "qx", "qy", "qz", "qw", "vx", "vy", "vz", "wx", "wy", "wz",
    ]
    .map(String::from)
    .to_vec();
    let joints: Vec<String> = ftcpg_robot::JointId::all().map(|j| j.to_string()).collect();
    cols.extend(joints.iter().map(|j| format!("q_{j}")));
    cols.extend(joints.iter().map(|j| format!("target_{j}")));
    cols.extend(joints.iter().map(|j| format!("tau_{j}")));
    cols.extend(joints.iter().map(|j| format!("health_{j}")));
    cols.extend(ftcpg_robot::Leg::ALL.iter().map(|l| format!("contact_{l}")));
    for part in ["r_x", "r_x_dot", "r_y", "r_y_dot", "theta", "theta_dot"] {
        cols.extend(ftcpg_robot::Leg::ALL.iter().map(|l| format!("{part}_{l}")));
    }
    writeln!(out, "{}", cols.join(","))
}

fn write_csv_row(
    out: &mut dyn Write,
    sim: &Simulation,
    gait: &OpenLoopGait,
    targets: &[f32; NUM_JOINTS],
) -> std::io::Result<()> {
    let s = sim.sensors();
    let mut row = vec![format!("{:.3}", s.time)];
    let floats = s
        .base_position
        .iter()
        .chain(&s.base_orientation)
        .chain(&s.base_linear_velocity)
        .chain(&s.base_angular_velocity)
        .chain(&s.q)
        .chain(targets)
        .chain(&s.torque);
    row.extend(floats.map(|v| format!("{v:.6}")));
    row.extend(sim.health().0.iter().map(|h| h.label().to_string()));
    row.extend(s.foot_contacts.iter().map(|c| u8::from(*c).to_string()));
    row.extend(
        gait.oscillators()
            .observation()
            .iter()
            .map(|v| format!("{v:.6}")),
    );
    writeln!(out, "{}", row.join(","))
}
