//! The sagittal mirror (y → −y) of sensors, commands and joint targets, so that a controller
//! trained for one leg serves the same leg on the other side (FL's models for FR, HR's for HL).
//!
//! A mirrored controller runs its whole loop, CPG included, for the robot's mirror image: it
//! reads mirrored sensors and commands, and its joint targets are mirrored back. The Go1 is
//! left–right symmetric, so this is exact up to rounding, where mirroring observations and
//! actions around an unmirrored CPG would not be: eq. (3) weighs the phase coupling by
//! r_x + r_y, which the mirror does not keep. Under the reflection left and right legs swap;
//! hip angles (about x) change sign, thigh and calf angles (about y) do not; v_y, ω_z, the
//! roll and yaw rates and gravity's y component change sign.

use ftcpg_cpg::{CpgParams, Oscillators};
use ftcpg_robot::{Leg, NUM_JOINTS};
use ftcpg_sim::Sensors;

use crate::VelocityCommand;

/// Per-leg values, legs swapped.
fn swap_legs<T: Copy>(values: [T; 4]) -> [T; 4] {
    Leg::ALL.map(|l| values[l.mirror().index()])
}

/// Joint-order quantities (angles, velocities, torques): legs swapped, hips negated.
pub fn mirror_joints(q: &[f32; NUM_JOINTS]) -> [f32; NUM_JOINTS] {
    core::array::from_fn(|i| {
        let (leg, kind) = (i / 3, i % 3);
        let v = q[3 * Leg::ALL[leg].mirror().index() + kind];
        if kind == 0 { -v } else { v }
    })
}

/// What the mirror image's sensors read; positions are reflected through the world's x–z
/// plane, where every episode starts.
pub fn mirror_sensors(s: &Sensors) -> Sensors {
    let [px, py, pz] = s.base_position;
    let [qx, qy, qz, qw] = s.base_orientation;
    let [vx, vy, vz] = s.base_linear_velocity;
    // Angular velocity is a pseudovector: under a reflection its in-plane parts flip.
    let [wx, wy, wz] = s.base_angular_velocity;
    let [gx, gy, gz] = s.projected_gravity;
    Sensors {
        time: s.time,
        q: mirror_joints(&s.q),
        qd: mirror_joints(&s.qd),
        torque: mirror_joints(&s.torque),
        base_position: [px, -py, pz],
        // A rotation about n by θ becomes one about (−n_x, n_y, −n_z) by θ.
        base_orientation: [-qx, qy, -qz, qw],
        base_linear_velocity: [vx, -vy, vz],
        base_angular_velocity: [-wx, wy, -wz],
        projected_gravity: [gx, -gy, gz],
        base_height: s.base_height,
        foot_forces: swap_legs(s.foot_forces),
        foot_contacts: swap_legs(s.foot_contacts),
        trunk_contact: s.trunk_contact,
    }
}

pub fn mirror_command(c: VelocityCommand) -> VelocityCommand {
    VelocityCommand::new(c.vx, -c.vy, -c.wz)
}

/// The mirror image's oscillators as the robot's own (for display): legs swapped, and r_y,
/// which steps every foot along +y alike (eq. 8), reflected about the middle of its range.
pub fn mirror_oscillators(osc: &Oscillators, params: &CpgParams) -> Oscillators {
    let [lo, hi] = params.mu_range;
    Oscillators {
        r_x: swap_legs(osc.r_x),
        r_x_dot: swap_legs(osc.r_x_dot),
        r_y: swap_legs(osc.r_y).map(|r| lo + hi - r),
        r_y_dot: swap_legs(osc.r_y_dot).map(|r| -r),
        theta: swap_legs(osc.theta),
        theta_dot: swap_legs(osc.theta_dot),
    }
}
