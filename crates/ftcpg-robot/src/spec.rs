//! The typed robot description that the simulation, controllers and renderer share.

use crate::GO1_URDF;
use crate::joint::{JointId, JointKind, Leg, NUM_JOINTS, NUM_LEGS};
use crate::kinematics::{LegAngles, LegGeometry, side_matches};
use crate::parts::{JointSpec, LegSpec, LinkSpec};
use crate::urdf::{UrdfError, parse_urdf};

/// The whole robot.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    pub trunk: LinkSpec,
    pub legs: [LegSpec; NUM_LEGS],
    /// Joint angles of the nominal standing pose, in joint order.
    pub standing_pose: [f32; NUM_JOINTS],
    /// Rotor inertia reflected to each joint, kg·m² (MuJoCo Menagerie's Go1 uses 0.01).
    pub armature: f32,
}

/// Standing pose of legged_gym's Go1 config: hip ±0.1 (outwards), thigh 0.8 front / 1.0 rear,
/// calf −1.5.
fn go1_standing_pose() -> [f32; NUM_JOINTS] {
    core::array::from_fn(|i| {
        let j = JointId::from_index(i).expect("index below NUM_JOINTS");
        match j.kind {
            JointKind::Hip => 0.1 * j.leg.side(),
            JointKind::Thigh if j.leg.is_front() => 0.8,
            JointKind::Thigh => 1.0,
            JointKind::Calf => -1.5,
        }
    })
}

impl RobotSpec {
    /// The Go1 from the URDF shipped with the project.
    pub fn go1() -> Self {
        // The shipped URDF is covered by tests; failing here is a build defect, not user input.
        Self::from_urdf(GO1_URDF).expect("the shipped Go1 URDF is valid")
    }

    /// Builds a spec from URDF text with the Go1's link and joint names.
    pub fn from_urdf(text: &str) -> Result<Self, UrdfError> {
        let (trunk, legs) = parse_urdf(text)?;
        let spec = Self {
            trunk,
            legs,
            standing_pose: go1_standing_pose(),
            armature: 0.01,
        };
        for leg in Leg::ALL {
            if !side_matches(leg, &spec.leg_geometry(leg)) {
                return Err(UrdfError::Invalid(format!(
                    "{leg}: thigh joint offset points to the wrong side"
                )));
            }
        }
        Ok(spec)
    }

    pub fn leg(&self, leg: Leg) -> &LegSpec {
        &self.legs[leg.index()]
    }

    pub fn joint(&self, id: JointId) -> &JointSpec {
        &self.leg(id.leg).joints[id.kind.index()]
    }

    /// Kinematic parameters of one leg for IK/FK in its hip frame.
    pub fn leg_geometry(&self, leg: Leg) -> LegGeometry {
        let l = self.leg(leg);
        LegGeometry {
            hip_offset: l.joints[1].origin[1],
            thigh_length: -l.joints[2].origin[2],
            calf_length: -l.foot_offset[2],
            limits: [l.joints[0].limits, l.joints[1].limits, l.joints[2].limits],
        }
    }

    /// Position of a leg's hip joint in the trunk frame.
    pub fn hip_position(&self, leg: Leg) -> [f32; 3] {
        self.leg(leg).joints[0].origin
    }

    pub fn standing_pose_leg(&self, leg: Leg) -> LegAngles {
        let i = 3 * leg.index();
        [
            self.standing_pose[i],
            self.standing_pose[i + 1],
            self.standing_pose[i + 2],
        ]
    }

    pub fn torque_limits(&self) -> [f32; NUM_JOINTS] {
        core::array::from_fn(|i| {
            self.joint(JointId::from_index(i).expect("index"))
                .torque_limit
        })
    }

    pub fn joint_limits(&self) -> [[f32; 2]; NUM_JOINTS] {
        core::array::from_fn(|i| self.joint(JointId::from_index(i).expect("index")).limits)
    }

    pub fn total_mass(&self) -> f32 {
        self.trunk.mass
            + self
                .legs
                .iter()
                .map(|l| l.links.iter().map(|k| k.mass).sum::<f32>() + l.foot.mass)
                .sum::<f32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parts::Shape;

    #[test]
    fn go1_figures_come_through_the_urdf() {
        let spec = RobotSpec::go1();
        assert!((spec.total_mass() - (4.8 + 4.0 * (0.510 + 0.899 + 0.158 + 0.06))).abs() < 1e-4);
        let fl = spec.leg_geometry(Leg::FrontLeft);
        assert_eq!(fl.hip_offset, 0.08);
        assert_eq!(spec.leg_geometry(Leg::HindRight).hip_offset, -0.08);
        assert_eq!(fl.thigh_length, 0.213);
        assert_eq!(fl.calf_length, 0.213);
        assert_eq!(spec.hip_position(Leg::HindRight), [-0.1881, -0.04675, 0.0]);
        assert_eq!(spec.torque_limits()[2], 35.55);
        assert_eq!(spec.torque_limits()[0], 23.7);
        assert_eq!(spec.joint_limits()[1], [-0.686, 4.501]);
        assert_eq!(spec.standing_pose[3], -0.1);
        assert_eq!(spec.standing_pose[7], 1.0);
        assert!(matches!(
            spec.leg(Leg::FrontLeft).foot.collision.map(|g| g.shape),
            Some(Shape::Sphere { radius }) if radius == 0.02
        ));
    }
}
