//! What the user chose: the controller and the CPG lab's settings.

use ftcpg_cpg::{CpgParams, Gait, Modulation};

/// Which controller drives the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerChoice {
    /// FT-CPG: π^h + π^f masked by the discriminator's ẑ, for faults of one leg (FL as
    /// bundled, FR through the mirror; another leg with a server's models) or, with a server's
    /// models for any leg, of every leg.
    FtCpg,
    /// π^h driving the CPG (needs the bundled healthy model).
    Healthy,
    /// The CPG with the CPG lab's settings; ignores the command.
    OpenLoop,
}

impl std::str::FromStr for ControllerChoice {
    type Err = String;

    /// "ft-cpg", "healthy" or "open-loop".
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ft-cpg" => Ok(Self::FtCpg),
            "healthy" => Ok(Self::Healthy),
            "open-loop" => Ok(Self::OpenLoop),
            _ => Err(format!(
                "unknown controller {s:?}: ft-cpg, healthy or open-loop"
            )),
        }
    }
}

impl ControllerChoice {
    pub fn label(self) -> &'static str {
        match self {
            ControllerChoice::FtCpg => "FT-CPG",
            ControllerChoice::Healthy => "healthy policy",
            ControllerChoice::OpenLoop => "open-loop CPG",
        }
    }
}

/// The CPG lab's settings: what the open-loop controller runs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabSettings {
    pub params: CpgParams,
    /// g(μ_x), g(μ_y) and g(ω), the same for every leg.
    pub mu_x: f32,
    pub mu_y: f32,
    pub frequency: f32,
    pub coupling: f32,
}

impl Default for LabSettings {
    fn default() -> Self {
        Self {
            params: CpgParams::default(),
            mu_x: 1.85,
            mu_y: 1.5,
            frequency: 2.0,
            coupling: 1.0,
        }
    }
}

impl LabSettings {
    pub fn modulation(&self) -> Modulation {
        Modulation {
            mu_x: [self.mu_x; 4],
            mu_y: [self.mu_y; 4],
            omega: [self.frequency; 4],
        }
    }

    pub fn cpg_params(&self) -> CpgParams {
        self.params.with_uniform_coupling(self.coupling)
    }

    pub fn set_gait(&mut self, gait: Gait) {
        self.params = self.params.with_gait(gait);
    }
}
