//! Settings of the simulated robot and world.

use std::fmt;
use std::str::FromStr;

/// The ground under the robot.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum TerrainKind {
    Flat,
    /// Smooth seeded undulations within ±`amplitude` metres (the paper: ±4 cm).
    Rough {
        amplitude: f32,
    },
}

impl TerrainKind {
    /// The paper's training terrain.
    pub const PAPER_ROUGH: TerrainKind = TerrainKind::Rough { amplitude: 0.04 };
}

impl fmt::Display for TerrainKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TerrainKind::Flat => f.write_str("flat"),
            TerrainKind::Rough { amplitude } => write!(f, "rough (±{:.0} cm)", amplitude * 100.0),
        }
    }
}

impl FromStr for TerrainKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "flat" => Ok(TerrainKind::Flat),
            "rough" => Ok(TerrainKind::PAPER_ROUGH),
            _ => Err(format!("unknown terrain '{s}' (expected flat or rough)")),
        }
    }
}

/// Physics and actuator settings.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// Physics step, s (the paper: 5 ms, 200 Hz).
    pub dt: f32,
    /// PD stiffness, N·m/rad (the paper: 30).
    pub kp: f32,
    /// PD damping, N·m·s/rad (the paper: 0.6).
    pub kd: f32,
    /// rapier solver iterations per step; each one is a substep of the contact and limit solve.
    pub solver_iterations: usize,
    /// Implicit spring that holds a locked joint at its lock angle, N·m/rad. It acts with the
    /// `[q, q]` joint limit; being part of the implicit mass matrix it stays stable at any
    /// stiffness and keeps the lock tight with few solver iterations.
    pub lock_stiffness: f32,
    /// Passive damping of every joint, N·m·s/rad: rapier's default 0.1, which is also in the
    /// range of a geared motor's drag.
    pub joint_damping: f32,
    /// Passive damping of a joint that lost power, N·m·s/rad (the gearbox's drag).
    pub power_loss_damping: f32,
    /// Normal force above which a foot counts as in contact, N (the paper's Fig. 6: 10 N).
    pub contact_threshold: f32,
    /// Friction coefficient of feet and ground.
    pub friction: f32,
    pub terrain: TerrainKind,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt: 0.005,
            kp: 30.0,
            kd: 0.6,
            solver_iterations: 1,
            lock_stiffness: 1.0e5,
            joint_damping: 0.1,
            power_loss_damping: 0.1,
            contact_threshold: 10.0,
            friction: 0.8,
            terrain: TerrainKind::Flat,
        }
    }
}

/// A setting outside the range the simulation supports.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("simulation setting {name} = {value} is out of range: {reason}")]
pub struct SimConfigError {
    pub name: &'static str,
    pub value: String,
    pub reason: &'static str,
}

impl SimConfig {
    pub fn validate(&self) -> Result<(), SimConfigError> {
        let check = |name, v: f32, lo: f32, hi: f32, reason| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(SimConfigError {
                    name,
                    value: v.to_string(),
                    reason,
                })
            }
        };
        check("dt", self.dt, 1e-4, 0.02, "must be within 0.1–20 ms")?;
        check("kp", self.kp, 0.0, 500.0, "must be within 0–500 N·m/rad")?;
        check("kd", self.kd, 0.0, 20.0, "must be within 0–20 N·m·s/rad")?;
        check(
            "lock_stiffness",
            self.lock_stiffness,
            0.0,
            1e7,
            "must be within 0–1e7",
        )?;
        check(
            "joint_damping",
            self.joint_damping,
            0.0,
            10.0,
            "must be within 0–10",
        )?;
        check(
            "power_loss_damping",
            self.power_loss_damping,
            0.0,
            10.0,
            "must be within 0–10",
        )?;
        check(
            "contact_threshold",
            self.contact_threshold,
            0.0,
            1000.0,
            "must be within 0–1000 N",
        )?;
        check("friction", self.friction, 0.0, 5.0, "must be within 0–5")?;
        if !(1..=32).contains(&self.solver_iterations) {
            return Err(SimConfigError {
                name: "solver_iterations",
                value: self.solver_iterations.to_string(),
                reason: "must be within 1–32",
            });
        }
        if let TerrainKind::Rough { amplitude } = self.terrain {
            check(
                "terrain amplitude",
                amplitude,
                0.0,
                0.1,
                "must be within 0–10 cm",
            )?;
        }
        Ok(())
    }
}
