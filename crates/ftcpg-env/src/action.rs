//! Eqs. (4)–(6) and (10) from the policies' side: actions in [−1, 1] → CPG signals and Δq.

use ftcpg_cpg::{CpgParams, Modulation};
use ftcpg_robot::NUM_JOINTS;

fn clip(a: f32) -> f32 {
    if a.is_finite() {
        a.clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

/// a^h ∈ [−1, 1]^12 → μ^h_x, μ^h_y, ω^h, each mapped linearly onto its clip range.
pub fn healthy_modulation(params: &CpgParams, action: &[f32; 12]) -> Modulation {
    let map = |a: f32, [lo, hi]: [f32; 2]| lo + 0.5 * (clip(a) + 1.0) * (hi - lo);
    let leg = |offset: usize, range| core::array::from_fn(|i| map(action[offset + i], range));
    Modulation {
        mu_x: leg(0, params.mu_range),
        mu_y: leg(4, params.mu_range),
        omega: leg(8, params.omega_range),
    }
}

/// What π^f adds: CPG offsets (up to ± half of each range) and residual joint positions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultAction {
    pub offsets: Modulation,
    /// Δq of eq. (10), rad, within ±0.5.
    pub residual: [f32; NUM_JOINTS],
}

impl FaultAction {
    pub fn from_action(params: &CpgParams, action: &[f32; 24]) -> Self {
        let half = |[lo, hi]: [f32; 2]| 0.5 * (hi - lo);
        let leg =
            |offset: usize, range| core::array::from_fn(|i| clip(action[offset + i]) * half(range));
        Self {
            offsets: Modulation {
                mu_x: leg(0, params.mu_range),
                mu_y: leg(4, params.mu_range),
                omega: leg(8, params.omega_range),
            },
            residual: core::array::from_fn(|i| 0.5 * clip(action[12 + i])),
        }
    }

    /// The masked action of the FT-CPG controller: nothing from π^f.
    pub fn none() -> Self {
        Self {
            offsets: Modulation::default(),
            residual: [0.0; NUM_JOINTS],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn actions_map_onto_the_clip_ranges() {
        let p = CpgParams::default();
        let mut a = [0.0; 12];
        a[0] = -1.0;
        a[1] = 1.0;
        a[8] = 1.0;
        a[9] = 7.0;
        a[10] = f32::NAN;
        let m = healthy_modulation(&p, &a);
        assert_eq!(m.mu_x[0], p.mu_range[0]);
        assert_eq!(m.mu_x[1], p.mu_range[1]);
        assert_eq!(m.mu_x[2], 0.5 * (p.mu_range[0] + p.mu_range[1]));
        assert_eq!(m.omega[0], p.omega_range[1]);
        assert_eq!(m.omega[1], p.omega_range[1]);
        assert_eq!(m.omega[2], 0.5 * p.omega_range[1]);
    }

    #[test]
    fn fault_residuals_stay_within_half_a_radian() {
        let p = CpgParams::default();
        let mut a = [3.0; 24];
        a[12] = -9.0;
        let f = FaultAction::from_action(&p, &a);
        assert_eq!(f.residual[0], -0.5);
        assert!(f.residual.iter().all(|r| r.abs() <= 0.5));
        assert_eq!(f.offsets.mu_x[0], 0.5);
        assert_eq!(f.offsets.omega[0], 2.25);
    }
}
