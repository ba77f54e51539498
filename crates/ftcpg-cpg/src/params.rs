//! Every parameter of eqs. (1)–(9), with the paper's values where it gives them.

use crate::gait::Gait;

/// Parameters of the CPG and of the foot-trajectory map.
///
/// Frequencies are in Hz (cycles per second): eq. (3) advances the phase by 2π·g(ω) rad/s.
/// The paper states ω ∈ [0, 120] Hz, which no leg can follow; we read 120 as a unit slip and
/// clip at 4.5 Hz like CPG-RL. `omega_range` is configurable for anyone who wants the literal
/// range.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CpgParams {
    /// Convergence factor a_x of eq. (1) (paper: 100).
    pub convergence_x: f32,
    /// Convergence factor a_y of eq. (2) (paper: 100).
    pub convergence_y: f32,
    /// [μ_min, μ_max] of eqs. (4)–(5) and (7)–(8) (paper: [1, 2]).
    pub mu_range: [f32; 2],
    /// [ω_min, ω_max] of eq. (6), Hz (see the type's docs).
    pub omega_range: [f32; 2],
    /// Maximum step length d, m.
    pub step_length: f32,
    /// Body height h, m: the foot's depth below the hip in the middle of stance.
    pub body_height: f32,
    /// Swing height g_c, m.
    pub swing_height: f32,
    /// Stance penetration g_p, m.
    pub stance_depth: f32,
    /// Hip length l_1, m: lateral offset of the foot from the hip axis (signed per side).
    pub hip_length: f32,
    /// Coupling weights w_ij of eq. (3).
    pub coupling_weights: [[f32; 4]; 4],
    /// The gait whose phase biases φ_ij eq. (3) uses.
    pub gait: Gait,
}

impl Default for CpgParams {
    fn default() -> Self {
        Self {
            convergence_x: 100.0,
            convergence_y: 100.0,
            mu_range: [1.0, 2.0],
            omega_range: [0.0, 4.5],
            step_length: 0.15,
            body_height: 0.26,
            swing_height: 0.08,
            stance_depth: 0.01,
            hip_length: 0.08,
            coupling_weights: uniform_coupling(1.0),
            gait: Gait::Trot,
        }
    }
}

/// w_ij = w for i ≠ j, 0 on the diagonal.
pub fn uniform_coupling(w: f32) -> [[f32; 4]; 4] {
    core::array::from_fn(|i| core::array::from_fn(|j| if i == j { 0.0 } else { w }))
}

/// A parameter outside the range where the equations make sense.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("CPG parameter {name} = {value} is out of range: {reason}")]
pub struct ParamError {
    pub name: &'static str,
    pub value: String,
    pub reason: &'static str,
}

impl CpgParams {
    /// Sets every off-diagonal coupling weight to `w`.
    pub fn with_uniform_coupling(mut self, w: f32) -> Self {
        self.coupling_weights = uniform_coupling(w);
        self
    }

    pub fn with_gait(mut self, gait: Gait) -> Self {
        self.gait = gait;
        self
    }

    /// Checks every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        let err = |name, value: f32, reason| ParamError {
            name,
            value: value.to_string(),
            reason,
        };
        let positive = |name, v: f32, max: f32| {
            if v.is_finite() && v > 0.0 && v <= max {
                Ok(())
            } else {
                Err(err(name, v, "must be positive and not absurdly large"))
            }
        };
        positive("a_x", self.convergence_x, 1000.0)?;
        positive("a_y", self.convergence_y, 1000.0)?;
        let [lo, hi] = self.mu_range;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(err("mu_max", hi, "needs mu_min < mu_max"));
        }
        let [lo, hi] = self.omega_range;
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi && hi <= 200.0) {
            return Err(err(
                "omega_max",
                hi,
                "needs 0 <= omega_min < omega_max <= 200 Hz",
            ));
        }
        let length = |name, v: f32, lo: f32, hi: f32| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(err(name, v, "outside the leg's reach"))
            }
        };
        length("d", self.step_length, 0.0, 0.3)?;
        length("h", self.body_height, 0.1, 0.38)?;
        length("g_c", self.swing_height, 0.0, 0.2)?;
        length("g_p", self.stance_depth, 0.0, 0.1)?;
        length("l_1", self.hip_length, 0.0, 0.2)?;
        for row in &self.coupling_weights {
            for w in row {
                if !(w.is_finite() && (0.0..=100.0).contains(w)) {
                    return Err(err("coupling weight", *w, "must be in [0, 100]"));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        CpgParams::default().validate().unwrap();
        let p = CpgParams {
            step_length: -1.0,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e.name, "d");
        assert!(e.to_string().contains("-1"), "{e}");
        let p = CpgParams {
            mu_range: [2.0, 1.0],
            ..Default::default()
        };
        assert_eq!(p.validate().unwrap_err().name, "mu_max");
        let p = CpgParams::default().with_uniform_coupling(f32::NAN);
        assert_eq!(p.validate().unwrap_err().name, "coupling weight");
    }
}
