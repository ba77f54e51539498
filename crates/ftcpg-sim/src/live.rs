//! Changing the physics while the robot walks: pushes and [`LivePhysics`] applied to a running
//! [`Simulation`].

use rapier3d::prelude::*;

use crate::live_physics::{LivePhysics, Push};
use crate::model::mass_properties;
use crate::simulation::Simulation;

impl Simulation {
    /// Pushes the trunk with `force` (world frame, N) at its centre of mass for the next
    /// `steps` physics steps: an impulse of `force` × `steps` × dt.
    pub fn push(&mut self, force: [f32; 3], steps: u32) {
        self.push = (steps > 0).then(|| Push {
            force: Vector::new(force[0], force[1], force[2]),
            steps_left: steps,
        });
    }

    /// Sets friction, added trunk mass and motor strength from the next step. The friction
    /// here replaces `SimConfig::friction`; the gains scale the config's Kp and Kd at
    /// construction.
    pub fn set_physics(&mut self, physics: LivePhysics) {
        for (_, collider) in self.world.colliders.iter_mut() {
            collider.set_friction(physics.friction);
        }
        // As training randomises it: the trunk's mass changes, its inertia does not.
        let mut trunk = self.spec.trunk.clone();
        trunk.mass = (trunk.mass + physics.added_trunk_mass).max(0.1);
        self.world.bodies[self.model.trunk]
            .set_additional_mass_properties(mass_properties(&trunk), true);
        self.config.friction = physics.friction;
        self.config.kp = self.nominal_gains.0 * physics.motor_strength;
        self.config.kd = self.nominal_gains.1 * physics.motor_strength;
        self.physics = physics;
    }

    /// The physics as [`Simulation::set_physics`] last set it.
    pub fn physics(&self) -> LivePhysics {
        self.physics
    }

    /// Puts this step's push force on the trunk; a step after the push ends clears it. Runs
    /// without a push touch nothing, so their bits stay as they were.
    pub(crate) fn apply_push(&mut self) {
        let Some(push) = &mut self.push else { return };
        let trunk = &mut self.world.bodies[self.model.trunk];
        trunk.reset_forces(false);
        if push.steps_left == 0 {
            self.push = None;
            return;
        }
        trunk.add_force(push.force, true);
        push.steps_left -= 1;
    }
}
