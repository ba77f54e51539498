//! What the playground can change while the robot walks: a push on the trunk, and the three
//! quantities training randomises per episode — friction, added trunk mass, motor strength.

use rapier3d::prelude::*;

use crate::SimConfig;

/// The physics a user can change mid-run; the default is the robot as [`SimConfig::default`]
/// builds it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LivePhysics {
    /// Friction coefficient of feet, knees, trunk and ground.
    pub friction: f32,
    /// Mass added to the trunk, kg (a payload; negative takes some off).
    pub added_trunk_mass: f32,
    /// Factor on Kp and Kd.
    pub motor_strength: f32,
}

impl LivePhysics {
    /// The robot as `config` builds it.
    pub fn of(config: &SimConfig) -> Self {
        Self {
            friction: config.friction,
            added_trunk_mass: 0.0,
            motor_strength: 1.0,
        }
    }
}

impl LivePhysics {
    /// The robot and config of a new simulation with these physics on the nominal `spec` and
    /// `config`: how an episode's reset (and a randomised evaluation) applies its draws.
    pub fn apply(&self, spec: &mut ftcpg_robot::RobotSpec, config: &mut SimConfig) {
        spec.trunk.mass += self.added_trunk_mass;
        config.friction = self.friction;
        config.kp *= self.motor_strength;
        config.kd *= self.motor_strength;
    }
}

impl Default for LivePhysics {
    fn default() -> Self {
        Self::of(&SimConfig::default())
    }
}

/// A force on the trunk's centre of mass for some steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Push {
    pub force: Vector,
    pub steps_left: u32,
}
