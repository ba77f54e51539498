//! Phase-bias matrices of the classic quadruped gaits.

use core::f32::consts::PI;
use std::fmt;
use std::str::FromStr;

/// A gait, given by each leg's phase offset ψ (FL, FR, HL, HR). The coupling's phase bias is
/// φ_ij = ψ_j − ψ_i, so eq. (3) pulls θ_j − θ_i towards it.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Gait {
    /// Diagonal pairs together: FL+HR, FR+HL.
    #[default]
    Trot,
    /// Lateral pairs together: FL+HL, FR+HR.
    Pace,
    /// Front pair, then hind pair.
    Bound,
    /// Lateral-sequence walk: HL, FL, HR, FR a quarter period apart.
    Walk,
    /// All four together.
    Pronk,
}

impl Gait {
    pub const ALL: [Gait; 5] = [Gait::Trot, Gait::Pace, Gait::Bound, Gait::Walk, Gait::Pronk];

    /// Phase offset ψ of each leg, radians.
    pub fn phase_offsets(self) -> [f32; 4] {
        match self {
            Gait::Trot => [0.0, PI, PI, 0.0],
            Gait::Pace => [0.0, PI, 0.0, PI],
            Gait::Bound => [0.0, 0.0, PI, PI],
            Gait::Walk => [0.0, PI, 1.5 * PI, 0.5 * PI],
            Gait::Pronk => [0.0; 4],
        }
    }

    /// The phase-bias matrix φ of eq. (3); φ_ij = ψ_j − ψ_i.
    pub fn phase_biases(self) -> [[f32; 4]; 4] {
        let psi = self.phase_offsets();
        core::array::from_fn(|i| core::array::from_fn(|j| psi[j] - psi[i]))
    }

    pub fn name(self) -> &'static str {
        match self {
            Gait::Trot => "trot",
            Gait::Pace => "pace",
            Gait::Bound => "bound",
            Gait::Walk => "walk",
            Gait::Pronk => "pronk",
        }
    }
}

impl fmt::Display for Gait {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Gait {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Gait::ALL
            .into_iter()
            .find(|g| g.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                format!("unknown gait '{s}' (expected trot, pace, bound, walk or pronk)")
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trot_matches_the_cpg_rl_matrix() {
        // π·[[0,1,1,0],[−1,0,0,−1],[−1,0,0,−1],[0,1,1,0]] (CPG-RL's trot), compared modulo 2π.
        let expected = [
            [0., 1., 1., 0.],
            [-1., 0., 0., -1.],
            [-1., 0., 0., -1.],
            [0., 1., 1., 0.],
        ];
        let phi = Gait::Trot.phase_biases();
        for i in 0..4 {
            for j in 0..4 {
                let d = libm::sinf(0.5 * (phi[i][j] - PI * expected[i][j]));
                assert!(d.abs() < 1e-6, "φ[{i}][{j}] = {}", phi[i][j]);
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for g in Gait::ALL {
            assert_eq!(g.name().parse::<Gait>().unwrap(), g);
        }
        assert!("gallop".parse::<Gait>().unwrap_err().contains("gallop"));
    }
}
