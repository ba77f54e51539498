//! One rapier world with one Go1: PD actuation, faults and stepping (what it reports: `readout`).

use ftcpg_robot::{JointHealth, JointId, Leg, NUM_JOINTS, RobotHealth, RobotSpec};
use rapier3d::parry::query::{DefaultQueryDispatcher, QueryDispatcher as _};
use rapier3d::prelude::*;

use crate::config::{SimConfig, SimConfigError};
use crate::contacts::BallOnHeightfield;
use crate::live_physics::{LivePhysics, Push};
use crate::model::{self, RobotModel};
use crate::sensors::Sensors;
use crate::terrain::Terrain;

/// The rapier axis of a revolute joint's free coordinate.
const REVOLUTE_DOF: usize = 3;
/// Gap between the lowest foot and the ground at reset, m.
const DROP_CLEARANCE: f32 = 0.002;

/// World pose of one rigid link, for drawing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkPose {
    pub translation: [f32; 3],
    /// Unit quaternion (x, y, z, w).
    pub rotation: [f32; 4],
}

/// A Go1 in a rapier world.
pub struct Simulation {
    pub(crate) spec: RobotSpec,
    pub(crate) config: SimConfig,
    terrain: Terrain,
    pub(crate) world: PhysicsWorld,
    ground: ColliderHandle,
    pub(crate) model: RobotModel,
    health: RobotHealth,
    lock_angles: [f32; NUM_JOINTS],
    steps: u64,
    torque: [f32; NUM_JOINTS],
    sensors: Sensors,
    /// The push on the trunk still to come, if any (`live.rs`).
    pub(crate) push: Option<Push>,
    pub(crate) physics: LivePhysics,
    /// Kp and Kd as constructed, which the motor strength scales.
    pub(crate) nominal_gains: (f32, f32),
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("config", &self.config)
            .field("steps", &self.steps)
            .field("health", &self.health)
            .finish_non_exhaustive()
    }
}

impl Simulation {
    /// A new world with the robot standing (all joints healthy) on terrain made from `seed`.
    pub fn new(spec: RobotSpec, config: SimConfig, seed: u64) -> Result<Self, SimConfigError> {
        config.validate()?;
        let terrain = Terrain::new(config.terrain, seed);
        let (world, ground, model) = Self::build_world(&spec, &config, &terrain);
        let (physics, nominal_gains) = (LivePhysics::of(&config), (config.kp, config.kd));
        let mut sim = Self {
            spec,
            config,
            terrain,
            world,
            ground,
            model,
            health: RobotHealth::HEALTHY,
            lock_angles: [0.0; NUM_JOINTS],
            steps: 0,
            torque: [0.0; NUM_JOINTS],
            sensors: Sensors::default(),
            push: None,
            physics,
            nominal_gains,
        };
        sim.refresh_sensors();
        Ok(sim)
    }

    /// Starts over: new terrain from `seed`, robot standing, every joint healthy, time zero.
    /// The world is rebuilt, so no solver state survives and a seed always replays the same.
    pub fn reset(&mut self, seed: u64) {
        self.terrain = Terrain::new(self.config.terrain, seed);
        (self.world, self.ground, self.model) =
            Self::build_world(&self.spec, &self.config, &self.terrain);
        self.health = RobotHealth::HEALTHY;
        self.lock_angles = [0.0; NUM_JOINTS];
        self.steps = 0;
        self.torque = [0.0; NUM_JOINTS];
        self.push = None;
        // Friction and gains live in the config the world was rebuilt from; the trunk's
        // added mass does not.
        if self.physics.added_trunk_mass != 0.0 {
            self.set_physics(self.physics);
        }
        self.refresh_sensors();
    }

    fn build_world(
        spec: &RobotSpec,
        config: &SimConfig,
        terrain: &Terrain,
    ) -> (PhysicsWorld, ColliderHandle, RobotModel) {
        let mut world = PhysicsWorld::new();
        world.narrow_phase =
            NarrowPhase::with_query_dispatcher(BallOnHeightfield.chain(DefaultQueryDispatcher));
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = config.dt;
        world.integration_parameters.num_solver_iterations = config.solver_iterations;

        // Stand the feet on the highest ground below them.
        let mut foot_depth: f32 = 0.0;
        let mut ground_top = f32::MIN;
        for leg in Leg::ALL {
            let hip = spec.hip_position(leg);
            let foot = spec.leg_geometry(leg).forward(spec.standing_pose_leg(leg));
            foot_depth = foot_depth.max(-foot[2]);
            ground_top = ground_top.max(terrain.height(hip[0] + foot[0], hip[1] + foot[1]));
        }
        let radius = 0.02;
        let trunk_height = ground_top + foot_depth + radius + DROP_CLEARANCE;
        let (ground, model) = model::build(
            &mut world,
            spec,
            terrain.collider(),
            config.friction,
            trunk_height,
        );

        let mb = world
            .multibody_joints
            .get_multibody_mut(model.multibody)
            .expect("robot multibody exists");
        let mut displacement = vec![0.0; mb.ndofs()];
        for i in 0..NUM_JOINTS {
            displacement[model.dofs[i]] = spec.standing_pose[i];
            mb.armature_mut()[model.dofs[i]] = spec.armature;
            mb.damping_mut()[model.dofs[i]] = config.joint_damping;
        }
        mb.apply_displacements(&displacement);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&world.bodies, true);
        mb.update_rigid_bodies(&mut world.bodies, true);
        (world, ground, model)
    }

    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// Simulated time since the last reset, s.
    pub fn time(&self) -> f64 {
        // dt is an f32 for rapier; round it to whole nanoseconds so 2000 × 5 ms is 10 s.
        let dt = (self.config.dt as f64 * 1e9).round() / 1e9;
        self.steps as f64 * dt
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The latest sensor reading.
    pub fn sensors(&self) -> &Sensors {
        &self.sensors
    }

    pub fn health(&self) -> RobotHealth {
        self.health
    }

    /// The angle a locked joint is held at (meaningful only while it is locked).
    pub fn lock_angle(&self, id: JointId) -> f32 {
        self.lock_angles[id.index()]
    }

    /// Changes one joint's health now. Locking holds the joint at its current angle; power
    /// loss removes its actuator torque; healthy restores PD control.
    pub fn set_joint_health(&mut self, id: JointId, health: JointHealth) {
        let i = id.index();
        if self.health.0[i] == health {
            return;
        }
        let (dof, link_id) = (self.model.dofs[i], self.model.link_ids[i]);
        let spec_limits = self.spec.joint(id).limits;
        let config = self.config;
        let mb = self
            .world
            .multibody_joints
            .get_multibody_mut(self.model.multibody)
            .expect("robot multibody exists");
        let joint = &mut mb.link_mut(link_id).expect("joint link exists").joint;
        let q = joint.coords()[REVOLUTE_DOF];
        let damping = match health {
            JointHealth::Locked => {
                joint.data.set_limits(JointAxis::AngX, [q, q]);
                joint.set_spring(REVOLUTE_DOF, config.lock_stiffness, q);
                self.lock_angles[i] = q;
                config.joint_damping
            }
            JointHealth::PowerLoss | JointHealth::Healthy => {
                joint.data.set_limits(JointAxis::AngX, spec_limits);
                joint.set_spring(REVOLUTE_DOF, 0.0, 0.0);
                if health == JointHealth::PowerLoss {
                    config.power_loss_damping
                } else {
                    config.joint_damping
                }
            }
        };
        if health == JointHealth::Locked {
            mb.generalized_velocity_mut()[dof] = 0.0;
        }
        mb.damping_mut()[dof] = damping;
        self.health.0[i] = health;
    }

    /// Sets every joint's health at once.
    pub fn set_health(&mut self, health: RobotHealth) {
        for id in JointId::all() {
            self.set_joint_health(id, health.joint(id));
        }
    }

    fn multibody(&self) -> &Multibody {
        self.world
            .multibody_joints
            .get_multibody(self.model.multibody)
            .expect("robot multibody exists")
    }

    /// Joint angles and velocities straight from the multibody.
    fn joint_state(&self) -> ([f32; NUM_JOINTS], [f32; NUM_JOINTS]) {
        let mb = self.multibody();
        let v = mb.generalized_velocity();
        let q = core::array::from_fn(|i| {
            mb.link(self.model.link_ids[i])
                .expect("joint link exists")
                .joint()
                .coords()[REVOLUTE_DOF]
        });
        let qd = core::array::from_fn(|i| v[self.model.dofs[i]]);
        (q, qd)
    }

    /// One physics step of `dt` with PD control towards `targets` (rad, joint order). A
    /// non-finite target holds the joint where it is.
    pub fn step(&mut self, targets: &[f32; NUM_JOINTS]) {
        let (q, qd) = self.joint_state();
        let limits = self.spec.torque_limits();
        let (kp, kd) = (self.config.kp, self.config.kd);
        for i in 0..NUM_JOINTS {
            self.torque[i] = match self.health.0[i] {
                JointHealth::Healthy => {
                    let target = if targets[i].is_finite() {
                        targets[i]
                    } else {
                        q[i]
                    };
                    (kp * (target - q[i]) - kd * qd[i]).clamp(-limits[i], limits[i])
                }
                JointHealth::Locked | JointHealth::PowerLoss => 0.0,
            };
        }
        self.apply_torques();
        self.apply_push();
        self.world.step();
        self.steps += 1;
        self.refresh_sensors();
    }

    /// rapier has no generalized-force input: a joint torque is an equal and opposite pair of
    /// body torques about the joint's world axis, which the multibody maps onto that DoF.
    fn apply_torques(&mut self) {
        let bodies = &mut self.world.bodies;
        bodies[self.model.trunk].reset_torques(false);
        for link in self.model.links {
            bodies[link].reset_torques(false);
        }
        for i in 0..NUM_JOINTS {
            if self.torque[i] == 0.0 {
                continue;
            }
            let axis = *bodies[self.model.links[i]].rotation() * self.model.axes[i];
            let torque = axis * self.torque[i];
            bodies[self.model.links[i]].add_torque(torque, false);
            bodies[self.model.parents[i]].add_torque(-torque, false);
        }
    }
}

mod readout;
