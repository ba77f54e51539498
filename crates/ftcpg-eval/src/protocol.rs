//! The paper's evaluation protocol (Section IV.A): per leg state, N robots on ±4 cm terrain
//! track 0–5 s v_x = ±0.5 m/s, 5–10 s v_y = ±0.4 m/s, 10–15 s ω_z = ±0.6 rad/s; survival and
//! RMSE of each axis against the command, as in Tables I and II. What the paper leaves open —
//! each robot's terrain, signs and physics — comes from [`RobotDraw`].

use ftcpg_control::{ControlError, Controller, RecoveryClock};
use ftcpg_env::VelocityCommand;
use ftcpg_robot::{JointId, JointKind, Leg, LegState};
use ftcpg_sim::{SimConfig, Simulation, TerrainKind};
use rayon::prelude::*;
use serde::Serialize;

pub use ftcpg_schema::eval::{EvalReport, Fall, GroupResult, Recovery, StateResult};

use crate::robot_draw::{PROTOCOL_VERSION, RobotDraw, seed_set};

/// Length of each command segment, s.
pub const SEGMENT_SECONDS: f32 = 5.0;
const POLICY_DT: f32 = 0.02;
const DECIMATION: usize = 4;

/// The protocol's command at time `t` for a robot whose three segments have `signs`.
pub fn protocol_command(t: f32, signs: [f32; 3]) -> VelocityCommand {
    match (t / SEGMENT_SECONDS) as u32 {
        0 => VelocityCommand::new(0.5 * signs[0], 0.0, 0.0),
        1 => VelocityCommand::new(0.0, 0.4 * signs[1], 0.0),
        _ => VelocityCommand::new(0.0, 0.0, 0.6 * signs[2]),
    }
}

/// The sudden-fault protocol's onsets: robot r's fault strikes in command segment r mod 3 —
/// while walking forward, sideways, turning — at this time plus a draw within
/// [`ONSET_SPREAD_SECONDS`], s.
pub const PROTOCOL_ONSETS: [f32; 3] = [3.0, 7.0, 12.0];
/// One gait period at the CPG's 2 Hz: the draw puts onsets at every phase of the stride, s.
pub const ONSET_SPREAD_SECONDS: f32 = 0.5;

/// When a sudden fault strikes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaultOnset {
    /// Every robot at this time, s.
    At(f32),
    /// [`PROTOCOL_ONSETS`]: each robot in one command segment, at a gait phase of its own.
    Protocol,
}

impl FaultOnset {
    /// Seconds from the start at which robot `robot`, with its `draw`, is struck; the
    /// protocol's phase is the robot's own draw.
    pub fn seconds(self, draw: &RobotDraw, robot: usize) -> f32 {
        match self {
            FaultOnset::At(t) => t,
            FaultOnset::Protocol => {
                PROTOCOL_ONSETS[robot % 3] + draw.onset_phase * ONSET_SPREAD_SECONDS
            }
        }
    }
}

impl std::fmt::Display for FaultOnset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FaultOnset::At(t) => write!(f, "at {t} s"),
            FaultOnset::Protocol => write!(
                f,
                "robot r at {:?}[r mod 3] s + U[0, {ONSET_SPREAD_SECONDS}) s",
                PROTOCOL_ONSETS
            ),
        }
    }
}

/// What to evaluate.
#[derive(Clone, Debug)]
pub struct EvalSpec {
    pub robots: usize,
    pub seed: u64,
    /// The leg whose states are evaluated.
    pub leg: Leg,
    pub states: Vec<LegState>,
    pub terrain: TerrainKind,
    /// Sudden faults (Section IV.B): the leg is healthy until its onset, then takes its state.
    pub onset: Option<FaultOnset>,
    /// A constant command instead of the protocol's schedule (e.g. 0.5 m/s forward).
    pub command: Option<VelocityCommand>,
    /// Each robot with its own friction, trunk mass and motor strength from the training's
    /// ranges, instead of the nominal robot.
    pub randomize: bool,
}

/// One robot's run.
struct RobotRun {
    survived: bool,
    sq: [f64; 3],
    samples: usize,
    /// Seconds from a sudden fault until the robot tracked again.
    recovery: Option<f32>,
    fall: Option<Fall>,
}

/// One policy step of a traced robot: the command and the measured base velocity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TracePoint {
    pub t: f32,
    pub command: [f32; 3],
    /// v_x, v_y (m/s) and ω_z (rad/s) in the base frame.
    pub measured: [f32; 3],
}

/// One robot's run with every step recorded (as in the paper's Fig. 4); it stops where the
/// robot falls.
pub fn trace(
    controller: &mut dyn Controller,
    spec: &EvalSpec,
    leg_state: LegState,
    robot: usize,
) -> Result<Vec<TracePoint>, ControlError> {
    let mut points = Vec::new();
    run_robot(controller, spec, leg_state, robot, Some(&mut points))?;
    Ok(points)
}

fn run_robot(
    controller: &mut dyn Controller,
    spec: &EvalSpec,
    leg_state: LegState,
    robot: usize,
    mut trace: Option<&mut Vec<TracePoint>>,
) -> Result<RobotRun, ControlError> {
    let draw = RobotDraw::new(spec.seed, robot);
    let nominal = SimConfig {
        terrain: spec.terrain,
        ..SimConfig::default()
    };
    let (robot_spec, config) = draw.robot(nominal, spec.randomize);
    // The draws stay within the ranges training validates; a failure is a bug here.
    let mut sim = Simulation::new(robot_spec, config, draw.terrain_seed)
        .expect("the default config, randomised within the training's ranges, is valid");
    let apply_faults = |sim: &mut Simulation| {
        for (kind, health) in JointKind::ALL.into_iter().zip(leg_state.0) {
            sim.set_joint_health(JointId::new(spec.leg, kind), health);
        }
    };
    let onset = spec.onset.map(|o| o.seconds(&draw, robot));
    if onset.is_none() {
        apply_faults(&mut sim);
    }
    controller.reset();
    let steps = (3.0 * SEGMENT_SECONDS / POLICY_DT).round() as usize;
    let mut clock = RecoveryClock::new(POLICY_DT);
    let mut run = RobotRun {
        survived: true,
        sq: [0.0; 3],
        samples: 0,
        recovery: None,
        fall: None,
    };
    let mut faulted_at = None;
    for k in 0..steps {
        let t = k as f32 * POLICY_DT;
        if let Some(at) = onset
            && faulted_at.is_none()
            && t >= at
        {
            apply_faults(&mut sim);
            faulted_at = Some(t);
        }
        let command = spec
            .command
            .unwrap_or_else(|| protocol_command(t, draw.signs));
        controller.observe_faults(sim.health());
        controller.update(sim.sensors(), command)?;
        for _ in 0..DECIMATION {
            let targets = controller.joint_targets(config.dt);
            sim.step(&targets);
        }
        let s = sim.sensors();
        if s.fallen() || !s.is_finite() {
            run.survived = false;
            run.fall = Some(Fall {
                robot,
                at_s: t + POLICY_DT,
                command: command.to_array(),
            });
            return Ok(run);
        }
        let measured = [
            s.base_linear_velocity[0],
            s.base_linear_velocity[1],
            s.base_angular_velocity[2],
        ];
        let c = command.to_array();
        if let Some(points) = trace.as_deref_mut() {
            points.push(TracePoint {
                t: t + POLICY_DT,
                command: c,
                measured,
            });
        }
        for (axis, (c, m)) in c.iter().zip(measured).enumerate() {
            run.sq[axis] += ((c - m) as f64).powi(2);
        }
        run.samples += 1;
        if let Some(t0) = faulted_at {
            run.recovery = clock.observe(t - t0, c, measured);
        }
    }
    Ok(run)
}

fn recovery_of(runs: &[&RobotRun]) -> Recovery {
    let mut times: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.recovery.map(f64::from))
        .collect();
    times.sort_by(f64::total_cmp);
    let n = times.len();
    Recovery {
        recovered: n,
        robots: runs.len(),
        mean_seconds: (n > 0).then(|| times.iter().sum::<f64>() / n as f64),
        median_seconds: (n > 0).then(|| times[n / 2]),
        p95_seconds: (n > 0).then(|| times[(95 * n).div_ceil(100) - 1]),
        max_seconds: times.last().copied(),
    }
}

/// The 95 % Wilson score interval of `successes` in `n` trials, in percent ([0, 100] for none).
pub fn wilson_interval_pct(successes: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 100.0];
    }
    const Z: f64 = 1.959_963_984_540_054;
    let (n, p) = (n as f64, successes as f64 / n as f64);
    let denominator = 1.0 + Z * Z / n;
    let centre = (p + Z * Z / (2.0 * n)) / denominator;
    let half = Z * (p * (1.0 - p) / n + Z * Z / (4.0 * n * n)).sqrt() / denominator;
    [
        100.0 * (centre - half).max(0.0),
        100.0 * (centre + half).min(1.0),
    ]
}

fn group(faulty_joints: Option<usize>, parts: &[(usize, usize, [f64; 3], usize)]) -> GroupResult {
    let robots: usize = parts.iter().map(|p| p.0).sum();
    let survived: usize = parts.iter().map(|p| p.1).sum();
    let samples: usize = parts.iter().map(|p| p.3).sum::<usize>().max(1);
    let rmse: [f64; 3] = core::array::from_fn(|a| {
        (parts.iter().map(|p| p.2[a]).sum::<f64>() / samples as f64).sqrt()
    });
    GroupResult {
        faulty_joints,
        states: parts.len(),
        survival_pct: 100.0 * survived as f64 / robots.max(1) as f64,
        survival_ci95_pct: Some(wilson_interval_pct(survived, robots)),
        rmse,
        rmse_avg: rmse.iter().sum::<f64>() / 3.0,
    }
}

/// Runs the protocol; `make` builds one controller per worker.
pub fn evaluate(
    name: &str,
    make: &(dyn Fn() -> Box<dyn Controller> + Sync),
    spec: &EvalSpec,
) -> Result<EvalReport, ControlError> {
    let jobs: Vec<(usize, usize)> = (0..spec.states.len())
        .flat_map(|s| (0..spec.robots).map(move |r| (s, r)))
        .collect();
    let results: Vec<(usize, RobotRun)> = jobs
        .par_iter()
        .map_init(make, |controller, &(s, r)| {
            run_robot(controller.as_mut(), spec, spec.states[s], r, None).map(|run| (s, run))
        })
        .collect::<Result<_, _>>()?;
    // (robots, survived, Σ sq, samples) per state.
    let mut per_state = vec![(0usize, 0usize, [0.0f64; 3], 0usize); spec.states.len()];
    for (s, run) in &results {
        let p = &mut per_state[*s];
        p.0 += 1;
        p.1 += usize::from(run.survived);
        for a in 0..3 {
            p.2[a] += run.sq[a];
        }
        p.3 += run.samples;
    }
    let states = spec
        .states
        .iter()
        .zip(&per_state)
        .enumerate()
        .map(|(k, (state, p))| StateResult {
            state: state.to_string(),
            robots: p.0,
            figures: group(Some(state.num_faulty()), std::slice::from_ref(p)),
            recovery: spec.onset.map(|_| {
                let runs: Vec<&RobotRun> = results
                    .iter()
                    .filter(|(s, _)| *s == k)
                    .map(|(_, r)| r)
                    .collect();
                recovery_of(&runs)
            }),
            falls: results
                .iter()
                .filter(|(s, _)| *s == k)
                .filter_map(|(_, r)| r.fall)
                .collect(),
        })
        .collect();
    let groups = (0..=3)
        .filter_map(|k| {
            let parts: Vec<_> = spec
                .states
                .iter()
                .zip(&per_state)
                .filter(|(s, _)| s.num_faulty() == k)
                .map(|(_, p)| *p)
                .collect();
            (!parts.is_empty()).then(|| group(Some(k), &parts))
        })
        .collect();
    Ok(EvalReport {
        controller: name.to_owned(),
        leg: spec.leg,
        robots_per_state: spec.robots,
        seed: spec.seed,
        protocol: Some(PROTOCOL_VERSION),
        seed_set: Some(seed_set(spec.seed).to_owned()),
        randomized: spec.randomize,
        terrain: spec.terrain.to_string(),
        onset: spec.onset.map(|o| o.to_string()),
        states,
        groups,
        total: group(None, &per_state),
    })
}

#[cfg(test)]
mod tests;
