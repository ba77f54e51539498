//! The named fields of every vector a policy.json lays out: s^h, s^pd, s^f and the actions,
//! each field's range, unit and meaning.

use core::ops::Range;

use ftcpg_cpg::CpgParams;
use ftcpg_robot::Leg;

use super::Field;
use crate::layout::*;

pub(super) fn field(name: &str, range: Range<usize>, unit: &str, meaning: &str) -> Field {
    Field {
        name: name.into(),
        start: range.start,
        end: range.end,
        unit: unit.into(),
        meaning: meaning.into(),
    }
}

pub(super) fn shifted(fields: Vec<Field>, by: usize) -> Vec<Field> {
    fields
        .into_iter()
        .map(|f| Field {
            start: f.start + by,
            end: f.end + by,
            ..f
        })
        .collect()
}

/// s^h's fields (Section III.D).
pub(super) fn healthy_observation() -> Vec<Field> {
    let joints = "FL, FR, HL, HR × hip, thigh, calf";
    vec![
        field(
            "base_angular_velocity",
            BASE_ANGULAR_VELOCITY,
            "rad/s",
            "trunk frame",
        ),
        field(
            "projected_gravity",
            PROJECTED_GRAVITY,
            "1",
            "gravity's unit vector in the trunk frame",
        ),
        field(
            "command",
            COMMAND,
            "m/s, m/s, rad/s",
            "v_x, v_y, ω_z asked for",
        ),
        field("joint_positions", JOINT_POSITIONS, "rad", joints),
        field("joint_velocities", JOINT_VELOCITIES, "rad/s", joints),
        field(
            "foot_contacts",
            FOOT_CONTACTS,
            "0 or 1",
            "FL, FR, HL, HR: normal force above 10 N",
        ),
        field(
            "last_healthy_action",
            LAST_ACTION,
            "1",
            "π^h's previous output, clipped to [−1, 1]",
        ),
        field(
            "cpg_state",
            CPG_STATE,
            "1, 1/s, 1, 1/s, rad, rad/s",
            "per leg FL, FR, HL, HR: r_x, ṙ_x, r_y, ṙ_y, θ ∈ [0, 2π), θ̇",
        ),
    ]
}

/// s^pd's fields: s^h's sensors, then the last joint action.
pub(super) fn joint_pd_observation() -> Vec<Field> {
    let mut fields: Vec<Field> = healthy_observation()
        .into_iter()
        .filter(|f| f.end <= FOOT_CONTACTS.end)
        .collect();
    fields.push(field(
        "last_joint_action",
        LAST_ACTION,
        "1",
        &format!(
            "the previous output, clipped to ±{}",
            crate::JOINT_ACTION_CLIP
        ),
    ));
    fields
}

/// s^jm: s^pd and the whole robot's Z.
pub(super) fn joint_masking_observation() -> Vec<Field> {
    let mut fields = joint_pd_observation();
    fields.push(field(
        "robot_state",
        JOINT_MASKING_STATE,
        "1",
        "Z of all 12 joints in the joint order, one-hot over healthy, locked, power loss \
         (the true state in training, the joint-state estimate when deployed)",
    ));
    fields
}

pub(super) fn joint_pd_action(scale: f32) -> Vec<Field> {
    vec![field(
        "joint_offsets",
        0..JOINT_PD_ACTION_DIM,
        "rad",
        &format!("q* = standing pose + {scale} · a, held for the policy step, in the joint order"),
    )]
}

fn leg_state_meaning(leg: Option<Leg>) -> String {
    let leg = leg.map_or_else(|| "the guarded leg".to_owned(), |l| l.to_string());
    format!("Z of {leg}: hip, thigh, calf rows, one-hot over healthy, locked, power loss")
}

pub(super) fn fault_observation(leg: Option<Leg>, any_leg: bool) -> Vec<Field> {
    let mut fields = healthy_observation();
    fields.push(field(
        "last_fault_action",
        LAST_FAULT_ACTION,
        "1",
        "π^f's previous output, clipped to [−1, 1]",
    ));
    fields.push(if any_leg {
        field(
            "robot_state",
            ROBOT_STATE,
            "1",
            "Z of all 12 joints in the joint order, one-hot over healthy, locked, power loss",
        )
    } else {
        field("leg_state", LEG_STATE, "1", &leg_state_meaning(leg))
    });
    fields
}

pub(super) fn healthy_action(cpg: &CpgParams) -> Vec<Field> {
    let [lo, hi] = cpg.mu_range;
    let [wlo, whi] = cpg.omega_range;
    let map = |what: &str, lo: f32, hi: f32| {
        format!(
            "{what} per leg FL, FR, HL, HR = {lo} + (a + 1) / 2 · {}",
            hi - lo
        )
    };
    vec![
        field("mu_x", 0..4, "1", &map("g(μ_x), eqs. (4), (7)", lo, hi)),
        field("mu_y", 4..8, "1", &map("g(μ_y), eqs. (5), (8)", lo, hi)),
        field("omega", 8..12, "Hz", &map("g(ω), eqs. (3), (6)", wlo, whi)),
    ]
}

/// a^f's fields; a mixed policy's offsets act on the middle of each range, with no π^h.
pub(super) fn fault_action(cpg: &CpgParams, mixed: bool) -> Vec<Field> {
    let offset = |what: &str, [lo, hi]: [f32; 2]| {
        let half = 0.5 * (hi - lo);
        if mixed {
            format!(
                "per leg: {what} = {} + a · {half} (no π^h beneath it, never masked)",
                lo + half
            )
        } else {
            format!(
                "per leg: a · {half} added to π^h's {what} (masked to 0 while the leg is healthy)"
            )
        }
    };
    vec![
        field("mu_x_offset", 0..4, "1", &offset("g(μ_x)", cpg.mu_range)),
        field("mu_y_offset", 4..8, "1", &offset("g(μ_y)", cpg.mu_range)),
        field(
            "omega_offset",
            8..12,
            "Hz",
            &offset("g(ω)", cpg.omega_range),
        ),
        field(
            "residual",
            12..24,
            "rad",
            "Δq = 0.5 · a added to the CPG's joint targets, eq. (10), in the joint order",
        ),
    ]
}
