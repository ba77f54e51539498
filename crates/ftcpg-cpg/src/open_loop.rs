//! The CPG alone, with fixed amplitudes and frequencies: an open-loop gait for any robot spec.

use ftcpg_robot::{Leg, LegGeometry, NUM_JOINTS, RobotSpec};

use crate::drive::{Drive, Modulation};
use crate::feet::{FootTargets, foot_targets, joint_targets};
use crate::oscillator::Oscillators;
use crate::params::{CpgParams, ParamError};

/// Oscillators driven by a constant [`Modulation`], mapped through IK to joint targets.
#[derive(Clone, Debug)]
pub struct OpenLoopGait {
    params: CpgParams,
    modulation: Modulation,
    oscillators: Oscillators,
    legs: [LegGeometry; 4],
}

impl OpenLoopGait {
    /// Starts at rest with the gait's phase offsets.
    pub fn new(
        params: CpgParams,
        modulation: Modulation,
        spec: &RobotSpec,
    ) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            oscillators: Oscillators::at_gait(&params),
            params,
            modulation,
            legs: Leg::ALL.map(|l| spec.leg_geometry(l)),
        })
    }

    pub fn params(&self) -> &CpgParams {
        &self.params
    }

    pub fn set_params(&mut self, params: CpgParams) -> Result<(), ParamError> {
        params.validate()?;
        self.params = params;
        Ok(())
    }

    pub fn modulation(&self) -> &Modulation {
        &self.modulation
    }

    pub fn set_modulation(&mut self, modulation: Modulation) {
        self.modulation = modulation;
    }

    pub fn oscillators(&self) -> &Oscillators {
        &self.oscillators
    }

    /// Integrates the oscillators by `dt` and returns the new joint targets.
    pub fn step(&mut self, dt: f32) -> [f32; NUM_JOINTS] {
        let drive = Drive::new(&self.params, &self.modulation, None);
        self.oscillators.step(&self.params, &drive, dt);
        self.joint_targets()
    }

    pub fn foot_targets(&self) -> FootTargets {
        foot_targets(&self.params, &self.oscillators)
    }

    /// Joint targets for the current oscillator state (eq. 10 with Δq = 0).
    pub fn joint_targets(&self) -> [f32; NUM_JOINTS] {
        joint_targets(&self.foot_targets(), &self.legs, None)
    }
}
