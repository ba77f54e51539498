//! What a [`Simulation`] reports: its sensors, contacts, link and foot poses, and a digest of its state.

use rapier3d::prelude::*;

use super::{LinkPose, Simulation};
use crate::digest::StateDigest;
use crate::sensors::Sensors;

impl Simulation {
    fn contact_force(&self, collider: ColliderHandle) -> Option<f32> {
        self.world
            .narrow_phase
            .contact_pair(collider, self.ground)
            .filter(|pair| pair.has_any_active_contact())
            .map(|pair| pair.total_impulse_magnitude() / self.config.dt)
    }

    pub(super) fn refresh_sensors(&mut self) {
        let (q, qd) = self.joint_state();
        let trunk = &self.world.bodies[self.model.trunk];
        let rot = *trunk.rotation();
        let inv = rot.inverse();
        let p = trunk.translation();
        let v = inv * trunk.linvel();
        let w = inv * trunk.angvel();
        let g = inv * Vector::new(0.0, 0.0, -1.0);
        let foot_forces: [f32; 4] =
            core::array::from_fn(|l| self.contact_force(self.model.feet[l]).unwrap_or(0.0));
        self.sensors = Sensors {
            time: self.time(),
            q,
            qd,
            torque: self.torque,
            base_position: [p.x, p.y, p.z],
            base_orientation: [rot.x, rot.y, rot.z, rot.w],
            base_linear_velocity: [v.x, v.y, v.z],
            base_angular_velocity: [w.x, w.y, w.z],
            projected_gravity: [g.x, g.y, g.z],
            base_height: p.z - self.terrain.height(p.x, p.y),
            foot_forces,
            foot_contacts: foot_forces.map(|f| f > self.config.contact_threshold),
            trunk_contact: self.contact_force(self.model.trunk_collider).is_some(),
        };
    }

    /// Contact points the constraint solver gets this step (a diagnostic of contact cost: each
    /// is a normal and two friction rows).
    pub fn num_contacts(&self) -> usize {
        self.world
            .narrow_phase
            .contact_pairs()
            .flat_map(|p| p.solver_manifolds())
            .map(|m| m.data.solver_contacts.len())
            .sum()
    }

    pub fn num_manifolds(&self) -> usize {
        self.world
            .narrow_phase
            .contact_pairs()
            .map(|p| p.manifolds().len())
            .sum()
    }

    /// World poses of the trunk (first) and the 12 joint child links (hip, thigh, calf per leg).
    pub fn link_poses(&self) -> Vec<LinkPose> {
        core::iter::once(self.model.trunk)
            .chain(self.model.links)
            .map(|h| {
                let pose = self.world.bodies[h].position();
                let (t, r) = (pose.translation, pose.rotation);
                LinkPose {
                    translation: [t.x, t.y, t.z],
                    rotation: [r.x, r.y, r.z, r.w],
                }
            })
            .collect()
    }

    /// World positions of the four foot centres.
    pub fn foot_positions(&self) -> [[f32; 3]; 4] {
        core::array::from_fn(|l| {
            let calf = self.model.links[3 * l + 2];
            let p = *self.world.bodies[calf].position() * self.model.foot_offsets[l];
            [p.x, p.y, p.z]
        })
    }

    /// A digest of the full dynamic state: every body's pose and velocity, the generalized
    /// coordinates and velocities, joint health and the step count.
    pub fn digest(&self) -> u64 {
        let mut d = StateDigest::default();
        d.add_u64(self.steps);
        for h in core::iter::once(self.model.trunk).chain(self.model.links) {
            let rb = &self.world.bodies[h];
            let (t, r) = (rb.translation(), *rb.rotation());
            d.add_f32s(&[t.x, t.y, t.z, r.x, r.y, r.z, r.w]);
            let (v, w) = (rb.linvel(), rb.angvel());
            d.add_f32s(&[v.x, v.y, v.z, w.x, w.y, w.z]);
        }
        let (q, _) = self.joint_state();
        d.add_f32s(&q);
        d.add_f32s(self.multibody().generalized_velocity().as_slice());
        d.add_f32s(&self.torque);
        for h in self.health.0 {
            d.add_u64(h.label() as u64);
        }
        d.value()
    }
}
