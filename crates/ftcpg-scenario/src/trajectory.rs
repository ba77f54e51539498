//! The trajectory CSV (`ftcpg walk --csv`, `ftcpg replay --csv`, the playground's download):
//! one row per physics step with the state after it, that step's joint targets and the CPG's
//! oscillators.

use std::io::Write;

use ftcpg_robot::NUM_JOINTS;
use ftcpg_sim::Simulation;

use crate::ScenarioError;
use crate::format::Scenario;
use crate::models::ModelSource;
use crate::replay_state::Outcome;
use crate::session::Session;

/// The trajectory CSV's columns (`ftcpg walk --csv`, `ftcpg replay --csv`).
pub fn write_csv_header(out: &mut dyn Write) -> std::io::Result<()> {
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

/// One row: the state after a physics step, the joint targets of that step and the CPG's
/// oscillator state (r_x, ṙ_x, r_y, ṙ_y, θ, θ̇ per leg).
pub fn write_csv_row(
    out: &mut dyn Write,
    sim: &Simulation,
    oscillators: &[f32],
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
    row.extend(oscillators.iter().map(|v| format!("{v:.6}")));
    writeln!(out, "{}", row.join(","))
}

/// Replays `scenario`, writing its trajectory CSV to `out` as it goes.
pub fn replay_csv(
    scenario: &Scenario,
    models: &dyn ModelSource,
    out: &mut dyn Write,
) -> Result<Outcome, ScenarioError> {
    let mut session = Session::replay(scenario, models)?;
    let mut written = write_csv_header(out);
    let outcome = session.run_to_end(|s| {
        if written.is_ok() {
            let (_, oscillators) = s.controller().cpg();
            written = write_csv_row(out, s.sim(), &oscillators.observation(), s.joint_targets());
        }
    });
    written.map_err(|e| ScenarioError::Write(e.to_string()))?;
    Ok(outcome)
}
