//! Eqs. (4)–(6): the intrinsic amplitudes and frequencies, healthy + fault signals, clipped.

use crate::params::CpgParams;

/// CPG signals from one policy: μ_x, μ_y (dimensionless) and ω (Hz) per leg.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Modulation {
    pub mu_x: [f32; 4],
    pub mu_y: [f32; 4],
    pub omega: [f32; 4],
}

impl Modulation {
    /// The same settings on all four legs.
    pub fn uniform(mu_x: f32, mu_y: f32, omega: f32) -> Self {
        Self {
            mu_x: [mu_x; 4],
            mu_y: [mu_y; 4],
            omega: [omega; 4],
        }
    }

    /// Flattened as the policies emit it: [μ_x(4), μ_y(4), ω(4)].
    pub fn to_array(&self) -> [f32; 12] {
        let mut a = [0.0; 12];
        a[..4].copy_from_slice(&self.mu_x);
        a[4..8].copy_from_slice(&self.mu_y);
        a[8..].copy_from_slice(&self.omega);
        a
    }

    pub fn from_array(a: &[f32; 12]) -> Self {
        let leg = |o: usize| core::array::from_fn(|i| a[o + i]);
        Self {
            mu_x: leg(0),
            mu_y: leg(4),
            omega: leg(8),
        }
    }
}

/// The clipped intrinsic values g(μ_x), g(μ_y), g(ω) that drive the oscillators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    pub mu_x: [f32; 4],
    pub mu_y: [f32; 4],
    pub omega: [f32; 4],
}

impl Drive {
    /// Eqs. (4)–(6): `healthy + fault`, clipped to the parameter ranges. A missing fault signal
    /// is phase 1's zero; non-finite inputs are treated as zero so a bad policy output cannot
    /// poison the oscillators.
    pub fn new(params: &CpgParams, healthy: &Modulation, fault: Option<&Modulation>) -> Self {
        let zero = Modulation::default();
        let fault = fault.unwrap_or(&zero);
        let clip = |h: [f32; 4], f: [f32; 4], [lo, hi]: [f32; 2]| {
            core::array::from_fn(|i| {
                let v = h[i] + f[i];
                if v.is_finite() { v.clamp(lo, hi) } else { lo }
            })
        };
        Self {
            mu_x: clip(healthy.mu_x, fault.mu_x, params.mu_range),
            mu_y: clip(healthy.mu_y, fault.mu_y, params.mu_range),
            omega: clip(healthy.omega, fault.omega, params.omega_range),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn healthy_and_fault_signals_add_then_clip() {
        let p = CpgParams::default();
        let h = Modulation::uniform(1.8, 1.5, 2.0);
        let f = Modulation {
            mu_x: [0.5, -0.1, 0.0, 0.0],
            omega: [10.0, -5.0, 0.5, f32::NAN],
            ..Default::default()
        };
        let d = Drive::new(&p, &h, Some(&f));
        assert_eq!(d.mu_x, [2.0, 1.8 - 0.1, 1.8, 1.8]);
        assert_eq!(d.omega, [4.5, 0.0, 2.5, 0.0]);
        assert_eq!(Drive::new(&p, &h, None).omega, [2.0; 4]);
        assert_eq!(Modulation::from_array(&h.to_array()), h);
    }
}
