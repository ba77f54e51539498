//! Eqs. (7)–(10): oscillator state → foot targets in each hip frame → joint targets.

use ftcpg_robot::{FootPosition, Leg, LegGeometry, NUM_JOINTS};

use crate::oscillator::Oscillators;
use crate::params::CpgParams;

/// Foot targets of the four legs, each in its hip frame.
pub type FootTargets = [FootPosition; 4];

/// Eqs. (7)–(9). The paper's l_1 is the foot's lateral offset; it is + for left legs and −
/// for right legs, so both sides stand under their hips.
pub fn foot_targets(params: &CpgParams, osc: &Oscillators) -> FootTargets {
    let [mu_min, mu_max] = params.mu_range;
    let scale = |r: f32| 2.0 * (r - mu_min) / (mu_max - mu_min) - 1.0;
    core::array::from_fn(|i| {
        let side = Leg::ALL[i].side();
        let (s, c) = (libm::sinf(osc.theta[i]), libm::cosf(osc.theta[i]));
        let x = -params.step_length * scale(osc.r_x[i]) * c;
        let y = side * params.hip_length + params.step_length * scale(osc.r_y[i]) * c;
        let lift = if s > 0.0 {
            params.swing_height
        } else {
            params.stance_depth
        };
        [x, y, -params.body_height + lift * s]
    })
}

/// Eq. (10): IK of the foot targets plus residuals Δq (clipped to ±0.5 rad), in joint order,
/// each clamped to its joint's limits.
pub fn joint_targets(
    feet: &FootTargets,
    legs: &[LegGeometry; 4],
    residual: Option<&[f32; NUM_JOINTS]>,
) -> [f32; NUM_JOINTS] {
    let mut q = [0.0; NUM_JOINTS];
    for (i, (foot, geometry)) in feet.iter().zip(legs).enumerate() {
        let angles = geometry.inverse(*foot);
        for k in 0..3 {
            let dq = residual.map_or(0.0, |r| {
                let v = r[3 * i + k];
                if v.is_finite() {
                    v.clamp(-0.5, 0.5)
                } else {
                    0.0
                }
            });
            let [lo, hi] = geometry.limits[k];
            q[3 * i + k] = (angles[k] + dq).clamp(lo, hi);
        }
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::{FRAC_PI_2, PI};
    use ftcpg_robot::RobotSpec;

    fn osc_at(r_x: f32, r_y: f32, theta: f32) -> Oscillators {
        let mut o = Oscillators::new(&CpgParams::default(), [theta; 4]);
        o.r_x = [r_x; 4];
        o.r_y = [r_y; 4];
        o
    }

    #[test]
    fn feet_follow_equations_7_to_9() {
        let p = CpgParams::default();
        let (d, h) = (p.step_length, p.body_height);
        // Full forward amplitude at θ = 0: foot at the back of its stroke (x = −d), on the ground.
        let f = foot_targets(&p, &osc_at(2.0, 1.5, 0.0));
        for (i, foot) in f.iter().enumerate() {
            assert!((foot[0] + d).abs() < 1e-6);
            assert!((foot[1] - Leg::ALL[i].side() * p.hip_length).abs() < 1e-6);
            assert!((foot[2] + h).abs() < 1e-6);
        }
        // Mid-swing (θ = π/2): x = 0, highest point −h + g_c.
        let f = foot_targets(&p, &osc_at(2.0, 1.5, FRAC_PI_2));
        assert!(f[0][0].abs() < 1e-6 && (f[0][2] - (-h + p.swing_height)).abs() < 1e-6);
        // Mid-stance (θ = 3π/2): lowest point −h − g_p.
        let f = foot_targets(&p, &osc_at(2.0, 1.5, 1.5 * PI));
        assert!((f[0][2] - (-h - p.stance_depth)).abs() < 1e-6);
        // r at the middle of the range: no step; r_y = 1 steps sideways by d·cos θ·(−1).
        let f = foot_targets(&p, &osc_at(1.5, 1.0, 0.0));
        assert!(f[0][0].abs() < 1e-6);
        assert!((f[0][1] - (p.hip_length - d)).abs() < 1e-6);
    }

    #[test]
    fn joint_targets_reach_the_feet_and_clip_residuals() {
        let spec = RobotSpec::go1();
        let legs = Leg::ALL.map(|l| spec.leg_geometry(l));
        let p = CpgParams::default();
        let feet = foot_targets(&p, &osc_at(1.8, 1.5, 1.0));
        let q = joint_targets(&feet, &legs, None);
        for i in 0..4 {
            let reached = legs[i].forward([q[3 * i], q[3 * i + 1], q[3 * i + 2]]);
            for k in 0..3 {
                assert!((reached[k] - feet[i][k]).abs() < 1e-5);
            }
        }
        let residual = [2.0; NUM_JOINTS];
        let q2 = joint_targets(&feet, &legs, Some(&residual));
        assert!((q2[1] - (q[1] + 0.5)).abs() < 1e-6);
    }
}
