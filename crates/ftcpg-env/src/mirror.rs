//! The trunk's sagittal mirror (y → −y) on observations and actions, so that a fault policy
//! and discriminator trained for one leg serve the same leg on the other side (FL's for FR,
//! HR's for HL).
//!
//! Reflecting the world through the trunk's x–z plane swaps left and right legs; hip angles
//! (about x) change sign, thigh and calf angles (about y) do not; v_y, ω_z, the roll and yaw
//! rates and gravity's y component change sign. The lateral CPG amplitude r_y steps the foot
//! along y for both sides alike (eq. 8), so it reflects about the middle of its range, and the
//! actions that drive it change sign. Phases only swap with their legs: trot's phase biases
//! are 0 or π, which a swap leaves as they are. Every map here is its own inverse.

use ftcpg_cpg::CpgParams;
use ftcpg_robot::{Leg, NUM_JOINTS};

use crate::layout::{self, FAULT_ACTION_DIM, FAULT_OBS_DIM, HEALTHY_ACTION_DIM, HEALTHY_OBS_DIM};

/// Index of the mirrored leg for each leg index.
fn leg(i: usize) -> usize {
    Leg::ALL[i].mirror().index()
}

/// Per-leg quantities (one value per leg): swapped.
fn swap_legs(values: &mut [f32], from: &[f32]) {
    for i in 0..4 {
        values[leg(i)] = from[i];
    }
}

/// Per-leg phases of the mirror image: FL starts where FR did, and so on.
pub fn mirror_phases(theta: [f32; 4]) -> [f32; 4] {
    let mut out = [0.0; 4];
    swap_legs(&mut out, &theta);
    out
}

/// Joint-order quantities (angles, velocities, Δq): legs swapped, hips negated.
pub fn mirror_joints(q: &[f32; NUM_JOINTS]) -> [f32; NUM_JOINTS] {
    let mut out = [0.0; NUM_JOINTS];
    mirror_joints_into(&mut out, q);
    out
}

fn mirror_joints_into(out: &mut [f32], q: &[f32]) {
    for i in 0..4 {
        for k in 0..3 {
            let v = q[3 * i + k];
            out[3 * leg(i) + k] = if k == 0 { -v } else { v };
        }
    }
}

/// [μ_x (4), μ_y (4), ω (4)] in [−1, 1] (a^h, or π^f's offsets): legs swapped, μ_y negated.
fn mirror_modulation_into(out: &mut [f32], a: &[f32]) {
    swap_legs(&mut out[0..4], &a[0..4]);
    swap_legs(&mut out[4..8], &a[4..8]);
    for v in &mut out[4..8] {
        *v = -*v;
    }
    swap_legs(&mut out[8..12], &a[8..12]);
}

pub fn mirror_healthy_action(a: &[f32; HEALTHY_ACTION_DIM]) -> [f32; HEALTHY_ACTION_DIM] {
    let mut out = [0.0; HEALTHY_ACTION_DIM];
    mirror_modulation_into(&mut out, a);
    out
}

/// a^f: the CPG offsets as a^h, the residuals Δq as joint angles.
pub fn mirror_fault_action(a: &[f32; FAULT_ACTION_DIM]) -> [f32; FAULT_ACTION_DIM] {
    let mut out = [0.0; FAULT_ACTION_DIM];
    mirror_modulation_into(&mut out[..12], &a[..12]);
    mirror_joints_into(&mut out[12..], &a[12..]);
    out
}

/// s^h seen from the other side.
pub fn mirror_healthy_observation(
    o: &[f32; HEALTHY_OBS_DIM],
    params: &CpgParams,
) -> [f32; HEALTHY_OBS_DIM] {
    let mut out = [0.0; HEALTHY_OBS_DIM];
    mirror_healthy_into(&mut out, o, params);
    out
}

/// s^f seen from the other side; Z describes the faulty leg and stays as it is.
pub fn mirror_fault_observation(
    o: &[f32; FAULT_OBS_DIM],
    params: &CpgParams,
) -> [f32; FAULT_OBS_DIM] {
    let mut out = [0.0; FAULT_OBS_DIM];
    mirror_healthy_into(&mut out[..HEALTHY_OBS_DIM], &o[..HEALTHY_OBS_DIM], params);
    let last = layout::LAST_FAULT_ACTION;
    mirror_modulation_into(
        &mut out[last.start..last.start + 12],
        &o[last.start..last.start + 12],
    );
    mirror_joints_into(
        &mut out[last.start + 12..last.end],
        &o[last.start + 12..last.end],
    );
    out[layout::LEG_STATE].copy_from_slice(&o[layout::LEG_STATE]);
    out
}

fn mirror_healthy_into(out: &mut [f32], o: &[f32], params: &CpgParams) {
    let w = &o[layout::BASE_ANGULAR_VELOCITY];
    // Angular velocity is a pseudovector: under a reflection its in-plane parts flip.
    out[layout::BASE_ANGULAR_VELOCITY].copy_from_slice(&[-w[0], w[1], -w[2]]);
    let g = &o[layout::PROJECTED_GRAVITY];
    out[layout::PROJECTED_GRAVITY].copy_from_slice(&[g[0], -g[1], g[2]]);
    let c = &o[layout::COMMAND];
    out[layout::COMMAND].copy_from_slice(&[c[0], -c[1], -c[2]]);
    for range in [layout::JOINT_POSITIONS, layout::JOINT_VELOCITIES] {
        mirror_joints_into(&mut out[range.clone()], &o[range]);
    }
    swap_legs(&mut out[layout::FOOT_CONTACTS], &o[layout::FOOT_CONTACTS]);
    mirror_modulation_into(&mut out[layout::LAST_ACTION], &o[layout::LAST_ACTION]);
    // CPG state: r_x, ṙ_x, r_y, ṙ_y, θ, θ̇, four legs each.
    let cpg = layout::CPG_STATE.start;
    let [lo, hi] = params.mu_range;
    for part in 0..6 {
        let at = cpg + 4 * part;
        swap_legs(&mut out[at..at + 4], &o[at..at + 4]);
        for v in &mut out[at..at + 4] {
            match part {
                2 => *v = lo + hi - *v,
                3 => *v = -*v,
                _ => {}
            }
        }
    }
}
