//! Analytic leg kinematics in the hip frame (origin on the hip axis, x forward, y left, z up).

use crate::joint::{JointKind, Leg};

/// A foot position in the hip frame, metres.
pub type FootPosition = [f32; 3];
/// Hip, thigh and calf angles of one leg, radians.
pub type LegAngles = [f32; 3];

/// The lengths and limits that define one leg's kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegGeometry {
    /// Lateral offset of the thigh joint from the hip axis, signed: + for left legs (the paper's l_1).
    pub hip_offset: f32,
    /// Thigh joint to knee.
    pub thigh_length: f32,
    /// Knee to foot centre.
    pub calf_length: f32,
    /// `[lower, upper]` of hip, thigh and calf.
    pub limits: [[f32; 2]; 3],
}

impl LegGeometry {
    /// Foot position for the given joint angles.
    pub fn forward(&self, q: LegAngles) -> FootPosition {
        use libm::{cosf, sinf};
        let [hip, thigh, calf] = q;
        let (l1, l2) = (self.thigh_length, self.calf_length);
        let x = -l1 * sinf(thigh) - l2 * sinf(thigh + calf);
        let z_leg = -l1 * cosf(thigh) - l2 * cosf(thigh + calf);
        let y_leg = self.hip_offset;
        let (s, c) = (sinf(hip), cosf(hip));
        [x, y_leg * c - z_leg * s, y_leg * s + z_leg * c]
    }

    /// Shortest and longest hip-to-foot distance in the leg plane that the knee limits allow.
    pub fn reach(&self) -> [f32; 2] {
        let reach_at = |knee: f32| {
            let (l1, l2) = (self.thigh_length, self.calf_length);
            libm::sqrtf(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * libm::cosf(knee))
        };
        let [lo, hi] = self.limits[JointKind::Calf.index()];
        // The knee bends backwards (negative angles): the upper limit is the straightest leg.
        [reach_at(lo), reach_at(hi)]
    }

    /// Joint angles that put the foot at `p`, knee bent backwards. Targets out of reach are
    /// moved to the nearest reachable point and angles clamped to the joint limits, so the
    /// result is always finite.
    pub fn inverse(&self, p: FootPosition) -> LegAngles {
        use libm::{acosf, atan2f, sqrtf};
        let [x, y, z] = p.map(|v| if v.is_finite() { v } else { 0.0 });
        let offset = self.hip_offset;
        // Abduction: the foot's (y, z) is the leg plane's (offset, −len) rotated by the hip angle.
        let len_yz = sqrtf((y * y + z * z - offset * offset).max(1e-12));
        let hip = wrap_angle(atan2f(z, y) - atan2f(-len_yz, offset));
        // Sagittal plane: u points down the leg plane, v backwards.
        let (mut u, mut v) = (len_yz, -x);
        let r = sqrtf(u * u + v * v);
        let [r_min, r_max] = self.reach();
        let r_clamped = r.clamp(r_min, r_max);
        if r < 1e-9 {
            (u, v) = (r_clamped, 0.0);
        } else if r_clamped != r {
            (u, v) = (u * r_clamped / r, v * r_clamped / r);
        }
        let (l1, l2) = (self.thigh_length, self.calf_length);
        let cos_knee =
            ((r_clamped * r_clamped - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
        let calf = -acosf(cos_knee);
        let thigh = atan2f(v, u) - atan2f(l2 * libm::sinf(calf), l1 + l2 * libm::cosf(calf));
        let q = [hip, wrap_angle(thigh), calf];
        core::array::from_fn(|i| q[i].clamp(self.limits[i][0], self.limits[i][1]))
    }

    /// The leg's signed side, derived from its hip offset.
    pub fn side(&self) -> f32 {
        if self.hip_offset >= 0.0 { 1.0 } else { -1.0 }
    }
}

/// Wraps an angle into (−π, π].
fn wrap_angle(a: f32) -> f32 {
    use core::f32::consts::{PI, TAU};
    let mut a = libm::fmodf(a, TAU);
    if a > PI {
        a -= TAU;
    } else if a <= -PI {
        a += TAU;
    }
    a
}

/// Checks that a geometry belongs to the side its leg says, so mirrored legs cannot be mixed up.
pub(crate) fn side_matches(leg: Leg, geometry: &LegGeometry) -> bool {
    geometry.side() == leg.side()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RobotSpec;
    use proptest::prelude::*;

    fn geometries() -> Vec<LegGeometry> {
        let spec = RobotSpec::go1();
        Leg::ALL.iter().map(|l| spec.leg_geometry(*l)).collect()
    }

    fn dist(a: FootPosition, b: FootPosition) -> f32 {
        libm::sqrtf((0..3).map(|i| (a[i] - b[i]) * (a[i] - b[i])).sum())
    }

    #[test]
    fn standing_pose_puts_feet_below_hips() {
        let spec = RobotSpec::go1();
        for leg in Leg::ALL {
            let g = spec.leg_geometry(leg);
            let q = spec.standing_pose_leg(leg);
            let p = g.forward(q);
            assert!(p[2] < -0.28 && p[2] > -0.33, "{leg}: {p:?}");
            assert!(
                p[1] * leg.side() > 0.0,
                "{leg}: foot on the wrong side {p:?}"
            );
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// IK ∘ FK is the identity over the workspace where the foot is below the hip.
        #[test]
        fn ik_inverts_fk(leg in 0usize..4, hip in -0.86f32..0.86, thigh in -0.68f32..2.2, calf in -2.81f32..-0.89) {
            let g = geometries()[leg];
            let p = g.forward([hip, thigh, calf]);
            // The leg plane's "down" must point below the hip for the knee-back branch to apply.
            let down = g.thigh_length * libm::cosf(thigh) + g.calf_length * libm::cosf(thigh + calf);
            prop_assume!(down > 0.02);
            let q = g.inverse(p);
            let err = dist(g.forward(q), p);
            prop_assert!(err < 1e-5, "err {err} at q {:?} -> {:?}", [hip, thigh, calf], q);
        }

        /// Any target, however far or degenerate, gives finite angles within the limits.
        #[test]
        fn ik_clamps_unreachable_targets(leg in 0usize..4, x in -2.0f32..2.0, y in -2.0f32..2.0, z in -2.0f32..2.0) {
            let g = geometries()[leg];
            let q = g.inverse([x, y, z]);
            for (i, a) in q.iter().enumerate() {
                prop_assert!(a.is_finite());
                prop_assert!(*a >= g.limits[i][0] && *a <= g.limits[i][1]);
            }
        }
    }

    #[test]
    fn ik_survives_degenerate_targets() {
        for g in geometries() {
            for p in [
                [0.0; 3],
                [f32::NAN, 0.0, 0.0],
                [f32::INFINITY, -1.0, 0.0],
                [0.0, 0.0, -10.0],
            ] {
                assert!(g.inverse(p).iter().all(|a| a.is_finite()), "{p:?}");
            }
        }
    }
}
