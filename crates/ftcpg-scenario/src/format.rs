//! The scenario file: everything that decides a playground run — the set-up at its first step
//! and every input since, each at the physics step it took effect.

use ftcpg_env::Randomization;
use ftcpg_env::VelocityCommand;
use ftcpg_robot::{JointHealth, JointId, Leg, LegState};
use ftcpg_sim::{LivePhysics, TerrainKind};
use serde::{Deserialize, Serialize};

use crate::ScenarioError;
use crate::model_ref::{FaultScope, ModelRef};
use crate::settings::{ControllerChoice, LabSettings};

/// The format version this build writes and reads; a file of another version is refused by
/// name, not misread.
pub const SCENARIO_VERSION: u32 = 1;
/// The most events a scenario may carry (about an hour of steady key presses), so that a
/// crafted link cannot make a page allocate without bound.
pub const MAX_EVENTS: usize = 100_000;
/// The most physics steps a scenario may last: 6 hours of simulated time.
pub const MAX_STEPS: u64 = 6 * 3600 * 200;
/// The strongest push a scenario may hold, N, and its longest, physics steps (1 s).
pub const MAX_PUSH_FORCE: f32 = 500.0;
pub const MAX_PUSH_STEPS: u32 = 200;

/// A run, replayable bit for bit natively and in wasm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub version: u32,
    /// The simulation's seed (the rough terrain's and the robot's start).
    pub seed: u64,
    pub terrain: TerrainKind,
    /// The controller at the first step.
    pub controller: ControllerChoice,
    pub models: ModelRefs,
    /// FT-CPG guards the mirror image of its models' leg (FR with FL's models).
    #[serde(default, skip_serializing_if = "is_default")]
    pub guard_mirrored: bool,
    /// Friction, added trunk mass and motor strength at the first step; left out when nominal.
    #[serde(default, skip_serializing_if = "is_default")]
    pub physics: LivePhysics,
    /// The CPG lab's settings (what the open-loop controller runs); left out when default.
    #[serde(default, skip_serializing_if = "is_default")]
    pub lab: LabSettings,
    /// Physics steps the run lasted; the digest is taken after the last.
    pub steps: u64,
    pub events: Vec<Event>,
}

/// The models a run starts with, by name (bundled) or by the sha256 of their NNEF (a server's).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelRefs {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub healthy: Option<ModelRef>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fault: Option<ScopedRef>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discriminator: Option<ScopedRef>,
}

/// A fault policy or discriminator and the faults it was trained for.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScopedRef {
    pub model: ModelRef,
    pub scope: FaultScope,
}

/// One input, effective from physics step `step` (applied before that step runs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    pub step: u64,
    #[serde(flatten)]
    pub input: Input,
}

/// What the user did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "do", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Input {
    /// The command the keys (or a stick) ask for; the robot's command follows it at 2 units/s.
    Command {
        vx: f32,
        vy: f32,
        wz: f32,
    },
    /// One joint's health.
    Joint {
        #[serde(with = "text")]
        joint: JointId,
        #[serde(with = "text")]
        health: JointHealth,
    },
    /// A whole leg's health (the random-fault button).
    Leg {
        leg: Leg,
        #[serde(with = "text")]
        state: LegState,
    },
    /// Every joint healthy again.
    Heal,
    /// A sudden fault armed: it strikes at the leg's next touchdown.
    Sudden {
        leg: Leg,
        #[serde(with = "text")]
        state: LegState,
    },
    Controller {
        controller: ControllerChoice,
    },
    /// FT-CPG set to guard this leg (its models' or, mirrored, the other side's).
    Guard {
        leg: Leg,
    },
    Lab {
        lab: Box<LabSettings>,
    },
    /// A force on the trunk (world frame, N) for `steps` physics steps.
    Push {
        fx: f32,
        fy: f32,
        fz: f32,
        steps: u32,
    },
    /// Friction, added trunk mass and motor strength from this step on.
    Physics {
        #[serde(flatten)]
        physics: LivePhysics,
    },
    /// A server's model put in place.
    Model {
        role: ModelRole,
        model: ModelRef,
    },
}

/// Which network a model replaces, and the faults it covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum ModelRole {
    Healthy,
    Fault(FaultScope),
    Discriminator(FaultScope),
}

impl Input {
    pub fn command(command: VelocityCommand) -> Self {
        Input::Command {
            vx: command.vx,
            vy: command.vy,
            wz: command.wz,
        }
    }
}

impl Scenario {
    /// Reads a scenario file's JSON; another version, an unknown key, events out of order or
    /// past the end are errors that say which.
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| ScenarioError::Malformed(e.to_string()))?;
        match value.get("version").and_then(serde_json::Value::as_u64) {
            Some(v) if v == u64::from(SCENARIO_VERSION) => {}
            Some(v) => return Err(ScenarioError::Version(v)),
            None => return Err(ScenarioError::Malformed("no \"version\"".into())),
        }
        let scenario: Scenario =
            serde_json::from_value(value).map_err(|e| ScenarioError::Malformed(e.to_string()))?;
        scenario.validate()?;
        Ok(scenario)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a scenario is plain data")
    }

    pub fn validate(&self) -> Result<(), ScenarioError> {
        let bad = |what: String| Err(ScenarioError::Malformed(what));
        if self.steps > MAX_STEPS {
            return bad(format!("{} steps (at most {MAX_STEPS})", self.steps));
        }
        if self.events.len() > MAX_EVENTS {
            return bad(format!(
                "{} events (at most {MAX_EVENTS})",
                self.events.len()
            ));
        }
        if let TerrainKind::Rough { amplitude } = self.terrain
            && !(0.0..=0.2).contains(&amplitude)
        {
            return bad(format!("rough terrain of ±{amplitude} m (0 to 0.2)"));
        }
        if let Some(problem) = physics_problem(&self.physics) {
            return bad(problem);
        }
        let mut last = 0;
        for (i, event) in self.events.iter().enumerate() {
            if event.step < last {
                return bad(format!(
                    "event {i} at step {} comes before step {last}",
                    event.step
                ));
            }
            if event.step > self.steps {
                return bad(format!(
                    "event {i} at step {} is after the run's {} steps",
                    event.step, self.steps
                ));
            }
            if let Some(problem) = event.input.problem() {
                return bad(format!("event {i} at step {}: {problem}", event.step));
            }
            last = event.step;
        }
        Ok(())
    }
}

impl Input {
    /// Why this input cannot be replayed, if it cannot: values out of range or not finite.
    fn problem(&self) -> Option<String> {
        match *self {
            Input::Command { vx, vy, wz }
                if ![vx, vy, wz]
                    .iter()
                    .all(|v| v.is_finite() && v.abs() <= 10.0) =>
            {
                Some(format!("command ({vx}, {vy}, {wz})"))
            }
            Input::Push { fx, fy, fz, steps } => {
                let force = libm::sqrtf(fx * fx + fy * fy + fz * fz);
                let fits = force.is_finite()
                    && force <= MAX_PUSH_FORCE
                    && (1..=MAX_PUSH_STEPS).contains(&steps);
                (!fits).then(|| {
                    format!(
                        "push of ({fx}, {fy}, {fz}) N for {steps} steps (at most \
                         {MAX_PUSH_FORCE} N, 1 to {MAX_PUSH_STEPS} steps)"
                    )
                })
            }
            Input::Physics { ref physics } => physics_problem(physics),
            _ => None,
        }
    }
}

/// Refuses physics outside the training's randomisation ranges, which the policies never saw.
pub fn check_physics(p: &LivePhysics) -> Result<(), String> {
    physics_problem(p).map_or(Ok(()), Err)
}

fn physics_problem(p: &LivePhysics) -> Option<String> {
    let r = Randomization::default();
    let inside = |v: f32, [lo, hi]: [f32; 2]| v >= lo && v <= hi;
    (!(inside(p.friction, r.friction)
        && inside(p.added_trunk_mass, r.added_trunk_mass)
        && inside(p.motor_strength, r.motor_strength)))
    .then(|| {
        format!(
            "physics (friction {}, added trunk mass {} kg, motor strength {}) outside the \
             training's ranges ({:?}, {:?} kg, {:?})",
            p.friction,
            p.added_trunk_mass,
            p.motor_strength,
            r.friction,
            r.added_trunk_mass,
            r.motor_strength
        )
    })
}

fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

/// A field written as its `Display` text and read back with `FromStr` ("FL_calf", "power",
/// "002"), the names `window.ftcpg` and the CLI use.
mod text {
    use std::fmt::Display;
    use std::str::FromStr;

    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<T: Display, S: Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(value)
    }

    pub fn deserialize<'de, T, D>(d: D) -> Result<T, D::Error>
    where
        T: FromStr,
        T::Err: Display,
        D: Deserializer<'de>,
    {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}
