//! The Unitree Go1 description: joint order, limits, standing pose, leg IK/FK and fault states.
//!
//! Everything here is plain data and `libm` maths, so the browser and the trainer compute
//! exactly the same numbers.

mod health;
mod joint;
mod kinematics;
mod parts;
mod spec;
mod urdf;

pub use health::{JointHealth, LegState, RobotHealth};
pub use joint::{JointId, JointKind, Leg, NUM_JOINTS, NUM_LEGS, ParseJointError};
pub use kinematics::{FootPosition, LegAngles, LegGeometry};
pub use parts::{Geometry, JointSpec, LegSpec, LinkSpec, Shape};
pub use spec::RobotSpec;
pub use urdf::UrdfError;

/// The Go1 URDF shipped with the project (`assets/go1/go1.urdf`).
pub const GO1_URDF: &str = include_str!("../../../assets/go1/go1.urdf");
