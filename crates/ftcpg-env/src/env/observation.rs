//! The observations a policy reads from a [`LocomotionEnv`]: s^h, s^pd, s^jm, s^f, s^f_any.

use ftcpg_robot::{LegState, RobotHealth};

use super::LocomotionEnv;
use crate::config::FaultSampling;
use crate::joint_pd::JointPdActuator;
use crate::layout::{
    ANY_LEG_FAULT_OBS_DIM, FAULT_OBS_DIM, HEALTHY_OBS_DIM, JOINT_MASKING_OBS_DIM, JOINT_PD_OBS_DIM,
};

impl LocomotionEnv {
    /// s^h, laid out as [`crate::layout`] documents.
    pub fn healthy_observation(&self) -> [f32; HEALTHY_OBS_DIM] {
        self.actuator
            .healthy_observation(self.sim.sensors(), self.command)
    }

    /// The joint-position actuator (`action = { joint_targets = … }`).
    pub fn joint_pd(&self) -> Option<&JointPdActuator> {
        self.joint_pd.as_ref()
    }

    /// s^pd (`action = { joint_targets = … }`): s^h without the CPG state.
    pub fn joint_pd_observation(&self) -> Option<[f32; JOINT_PD_OBS_DIM]> {
        let pd = self.joint_pd.as_ref()?;
        Some(pd.observation(self.sim.sensors(), self.command))
    }

    /// s^jm (`[env.joint_masking]`): s^pd and the true Z of every joint.
    pub fn joint_masking_observation(&self) -> Option<[f32; JOINT_MASKING_OBS_DIM]> {
        let pd = self.joint_pd.as_ref()?;
        let z = self.sim.health().matrix();
        Some(pd.joint_masking_observation(self.sim.sensors(), self.command, &z))
    }

    /// The observation of the policy phase 1 trains: s^h, s^pd with
    /// `action = { joint_targets = … }`, or s^jm with `[env.joint_masking]` as well; `out`
    /// holds [`EnvConfig::phase_one_obs_dim`] values.
    pub fn write_phase_one_observation(&self, out: &mut [f32]) {
        if self.config.joint_masking.is_some()
            && let Some(o) = self.joint_masking_observation()
        {
            out.copy_from_slice(&o);
            return;
        }
        match self.joint_pd_observation() {
            Some(o) => out.copy_from_slice(&o),
            None => out.copy_from_slice(&self.healthy_observation()),
        }
    }

    /// Whether a fault that struck is still unseen by π^f (`detection_delay_steps`).
    pub(super) fn fault_unseen(&self) -> bool {
        self.steps < self.unseen_until
    }

    /// s^f: s^h, the last fault action, and the true leg-state matrix Z (healthy while a
    /// struck fault is still unseen).
    pub fn fault_observation(&self) -> [f32; FAULT_OBS_DIM] {
        let state = if self.fault_unseen() {
            LegState::HEALTHY
        } else {
            self.leg_state()
        };
        self.actuator
            .fault_observation(self.sim.sensors(), self.command, state)
    }

    /// s^f_any: s^h, the last fault action, and the true Z of every joint (healthy while a
    /// struck fault is still unseen: it is the episode's only one).
    pub fn any_leg_fault_observation(&self) -> [f32; ANY_LEG_FAULT_OBS_DIM] {
        let health = if self.fault_unseen() {
            RobotHealth::HEALTHY
        } else {
            self.sim.health()
        };
        self.actuator
            .any_leg_fault_observation(self.sim.sensors(), self.command, &health)
    }

    /// The observation π^f sees in this configuration: s^f, or s^f_any with
    /// `faults = "any_leg"`; `out` holds [`FaultSampling::fault_obs_dim`] values.
    pub fn write_fault_observation(&self, out: &mut [f32]) {
        match self.config.faults {
            FaultSampling::AnyLeg => out.copy_from_slice(&self.any_leg_fault_observation()),
            FaultSampling::None | FaultSampling::Leg(_) => {
                out.copy_from_slice(&self.fault_observation());
            }
        }
    }
}
