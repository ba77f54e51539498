//! The parts of a robot description: links with their shapes and mass, joints, legs. The
//! URDF reader fills them in and `RobotSpec` holds them.

use crate::joint::{JointId, Leg};

/// A primitive shape, sized in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Box { size: [f32; 3] },
    Cylinder { radius: f32, length: f32 },
    Sphere { radius: f32 },
}

/// A shape placed in its link's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub shape: Shape,
    pub origin: [f32; 3],
    /// Roll, pitch, yaw (URDF convention: extrinsic x, y, z).
    pub rpy: [f32; 3],
}

/// One rigid link: mass properties and the shapes that draw it or collide.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkSpec {
    pub name: String,
    pub mass: f32,
    /// Centre of mass in the link frame.
    pub com: [f32; 3],
    /// Principal moments of inertia about the centre of mass (the URDF's diagonal).
    pub inertia: [f32; 3],
    pub visual: Option<Geometry>,
    pub collision: Option<Geometry>,
}

/// One revolute joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpec {
    pub id: JointId,
    /// Position of the joint in its parent link's frame.
    pub origin: [f32; 3],
    /// Unit axis in the joint frame.
    pub axis: [f32; 3],
    /// `[lower, upper]`, radians.
    pub limits: [f32; 2],
    /// Torque limit, N·m (the URDF's `effort`; rapier's URDF loader ignores it, we do not).
    pub torque_limit: f32,
    /// Velocity limit, rad/s.
    pub velocity_limit: f32,
}

/// One leg: its three links and joints and the foot fixed under the calf.
#[derive(Clone, Debug, PartialEq)]
pub struct LegSpec {
    pub leg: Leg,
    /// Hip, thigh, calf.
    pub links: [LinkSpec; 3],
    /// Hip, thigh, calf joints.
    pub joints: [JointSpec; 3],
    pub foot: LinkSpec,
    /// The foot's position in the calf frame.
    pub foot_offset: [f32; 3],
}
