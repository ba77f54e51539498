//! What the robot can measure, plus the ground-truth base state that rewards and tests need.

use ftcpg_robot::NUM_JOINTS;

/// One reading of every sensor, taken after a physics step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sensors {
    /// Simulated time, s.
    pub time: f64,
    /// Joint angles, rad, in joint order.
    pub q: [f32; NUM_JOINTS],
    /// Joint velocities, rad/s.
    pub qd: [f32; NUM_JOINTS],
    /// Actuator torque applied during the last step, N·m (zero for locked and unpowered joints).
    pub torque: [f32; NUM_JOINTS],
    /// Trunk position in the world, m.
    pub base_position: [f32; 3],
    /// Trunk orientation as a unit quaternion (x, y, z, w).
    pub base_orientation: [f32; 4],
    /// Trunk linear velocity in the trunk frame, m/s.
    pub base_linear_velocity: [f32; 3],
    /// Trunk angular velocity in the trunk frame, rad/s.
    pub base_angular_velocity: [f32; 3],
    /// Gravity's direction (unit) in the trunk frame: (0, 0, −1) when level.
    pub projected_gravity: [f32; 3],
    /// Height of the trunk above the terrain directly below it, m.
    pub base_height: f32,
    /// Normal force on each foot during the last step, N.
    pub foot_forces: [f32; 4],
    /// Foot force above the contact threshold.
    pub foot_contacts: [bool; 4],
    /// The trunk touched the ground during the last step.
    pub trunk_contact: bool,
}

impl Sensors {
    pub fn is_finite(&self) -> bool {
        let all = [
            &self.q[..],
            &self.qd,
            &self.torque,
            &self.base_position,
            &self.base_orientation,
            &self.base_linear_velocity,
            &self.base_angular_velocity,
            &self.foot_forces,
        ];
        all.iter().all(|s| s.iter().all(|v| v.is_finite())) && self.base_height.is_finite()
    }

    /// The robot has fallen: its trunk touches the ground or it is tilted more than 60°.
    pub fn fallen(&self) -> bool {
        self.trunk_contact || self.projected_gravity[2] > -0.5
    }

    /// Yaw of the trunk, rad (rotation about world z).
    pub fn yaw(&self) -> f32 {
        let [x, y, z, w] = self.base_orientation;
        libm::atan2f(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    }
}
