//! The CPG side of the MDP — observations, action mapping, oscillators, IK — shared by the
//! training environment and the deployed controllers so both compute exactly the same.

use ftcpg_cpg::{CpgParams, Drive, Modulation, Oscillators, foot_targets, joint_targets};
use ftcpg_robot::{Leg, LegGeometry, LegState, NUM_JOINTS, RobotHealth, RobotSpec};
use ftcpg_sim::Sensors;

use crate::action::{FaultAction, healthy_modulation};
use crate::command::VelocityCommand;
use crate::layout::{
    self, ANY_LEG_FAULT_OBS_DIM, FAULT_ACTION_DIM, FAULT_OBS_DIM, HEALTHY_ACTION_DIM,
    HEALTHY_OBS_DIM,
};

fn clip(a: f32) -> f32 {
    if a.is_finite() {
        a.clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

/// The part of s^h (and s^pd) that is sensors and command: everything before the last action.
pub(crate) fn write_sensor_observation(s: &Sensors, command: VelocityCommand, o: &mut [f32]) {
    o[layout::BASE_ANGULAR_VELOCITY].copy_from_slice(&s.base_angular_velocity);
    o[layout::PROJECTED_GRAVITY].copy_from_slice(&s.projected_gravity);
    o[layout::COMMAND].copy_from_slice(&command.to_array());
    o[layout::JOINT_POSITIONS].copy_from_slice(&s.q);
    o[layout::JOINT_VELOCITIES].copy_from_slice(&s.qd);
    for (v, c) in o[layout::FOOT_CONTACTS].iter_mut().zip(s.foot_contacts) {
        *v = if c { 1.0 } else { 0.0 };
    }
}

/// What the latest policy actions ask of the CPG until the next policy step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CpgPlan {
    pub healthy: Modulation,
    pub fault: Option<FaultAction>,
    pub drive: Drive,
}

/// Oscillators, leg geometry and the last actions: the controller state behind s^h and s^f.
#[derive(Clone, Debug)]
pub struct CpgActuator {
    params: CpgParams,
    legs: [LegGeometry; 4],
    oscillators: Oscillators,
    last_action: [f32; HEALTHY_ACTION_DIM],
    last_fault_action: [f32; FAULT_ACTION_DIM],
    plan: CpgPlan,
}

impl CpgActuator {
    pub fn new(params: CpgParams, spec: &RobotSpec) -> Self {
        let mut actuator = Self {
            legs: Leg::ALL.map(|l| spec.leg_geometry(l)),
            oscillators: Oscillators::at_gait(&params),
            last_action: [0.0; HEALTHY_ACTION_DIM],
            last_fault_action: [0.0; FAULT_ACTION_DIM],
            plan: CpgPlan {
                healthy: Modulation::default(),
                fault: None,
                drive: Drive::new(&params, &Modulation::default(), None),
            },
            params,
        };
        actuator.reset();
        actuator
    }

    /// Back to rest at the gait's phases, with zero last actions.
    pub fn reset(&mut self) {
        self.oscillators = Oscillators::at_gait(&self.params);
        self.last_action = [0.0; HEALTHY_ACTION_DIM];
        self.last_fault_action = [0.0; FAULT_ACTION_DIM];
        self.set_actions(&[0.0; HEALTHY_ACTION_DIM], None);
        self.last_fault_action = [0.0; FAULT_ACTION_DIM];
    }

    pub fn params(&self) -> &CpgParams {
        &self.params
    }

    pub fn oscillators(&self) -> &Oscillators {
        &self.oscillators
    }

    pub fn plan(&self) -> &CpgPlan {
        &self.plan
    }

    pub fn last_action(&self) -> &[f32; HEALTHY_ACTION_DIM] {
        &self.last_action
    }

    /// s^h, laid out as [`layout`] documents.
    pub fn healthy_observation(
        &self,
        s: &Sensors,
        command: VelocityCommand,
    ) -> [f32; HEALTHY_OBS_DIM] {
        let mut o = [0.0; HEALTHY_OBS_DIM];
        write_sensor_observation(s, command, &mut o);
        o[layout::LAST_ACTION].copy_from_slice(&self.last_action);
        o[layout::CPG_STATE].copy_from_slice(&self.oscillators.observation());
        o
    }

    /// s^f: s^h, the last fault action, and a leg-state matrix (true Z in training, the
    /// discriminator's ẑ when deployed).
    pub fn fault_observation(
        &self,
        s: &Sensors,
        command: VelocityCommand,
        leg_state: LegState,
    ) -> [f32; FAULT_OBS_DIM] {
        let mut o = [0.0; FAULT_OBS_DIM];
        self.write_fault_observation(s, command, &leg_state.matrix(), &mut o);
        o
    }

    /// s^f_any: s^h, the last fault action, and the whole robot's leg-state matrix.
    pub fn any_leg_fault_observation(
        &self,
        s: &Sensors,
        command: VelocityCommand,
        health: &RobotHealth,
    ) -> [f32; ANY_LEG_FAULT_OBS_DIM] {
        let mut o = [0.0; ANY_LEG_FAULT_OBS_DIM];
        self.write_fault_observation(s, command, &health.matrix(), &mut o);
        o
    }

    fn write_fault_observation(
        &self,
        s: &Sensors,
        command: VelocityCommand,
        z: &[[f32; 3]],
        o: &mut [f32],
    ) {
        o[..HEALTHY_OBS_DIM].copy_from_slice(&self.healthy_observation(s, command));
        o[layout::LAST_FAULT_ACTION].copy_from_slice(&self.last_fault_action);
        o[layout::LEG_STATE.start..].copy_from_slice(z.as_flattened());
    }

    /// Takes the policies' actions (clipped to [−1, 1]) for the next policy step: eqs. (4)–(6).
    pub fn set_actions(
        &mut self,
        healthy: &[f32; HEALTHY_ACTION_DIM],
        fault: Option<&[f32; FAULT_ACTION_DIM]>,
    ) {
        self.last_action = healthy.map(clip);
        let modulation = healthy_modulation(&self.params, &self.last_action);
        let fault = fault.map(|a| {
            self.last_fault_action = a.map(clip);
            FaultAction::from_action(&self.params, &self.last_fault_action)
        });
        let drive = Drive::new(
            &self.params,
            &modulation,
            fault.as_ref().map(|f| &f.offsets),
        );
        self.plan = CpgPlan {
            healthy: modulation,
            fault,
            drive,
        };
    }

    /// Advances the oscillators by `dt` and returns the joint targets of eqs. (7)–(10).
    pub fn joint_targets(&mut self, dt: f32) -> [f32; NUM_JOINTS] {
        self.oscillators.step(&self.params, &self.plan.drive, dt);
        let residual = self.plan.fault.as_ref().map(|f| &f.residual);
        joint_targets(
            &foot_targets(&self.params, &self.oscillators),
            &self.legs,
            residual,
        )
    }
}
