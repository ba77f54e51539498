//! The comparison baseline [30] as a controller: a policy with no CPG whose actions are joint
//! position offsets for the PD, exactly as it trained (`ftcpg_env::JointPdActuator`).

use ftcpg_cpg::{CpgParams, Oscillators};
use ftcpg_env::layout::{JOINT_PD_ACTION_DIM, JOINT_PD_OBS_DIM};
use ftcpg_env::{JointPdActuator, VelocityCommand};
use ftcpg_nn::Network;
use ftcpg_robot::{NUM_JOINTS, RobotSpec};
use ftcpg_sim::Sensors;

use crate::{ControlError, Controller, check_shape, run_policy};

/// s^pd → a^pd, joint targets held for each policy step.
#[derive(Clone, Debug)]
pub struct JointPdPolicy {
    policy: Network,
    actuator: JointPdActuator,
    // It drives no CPG; plots and the phase circle show one at rest.
    params: CpgParams,
    resting: Oscillators,
}

impl JointPdPolicy {
    /// `policy` must map s^pd (49) to a^pd (12); `scale` is its card's action scale.
    pub fn new(policy: Network, scale: f32, spec: &RobotSpec) -> Result<Self, ControlError> {
        check_shape(
            &policy,
            "joint-position baseline",
            JOINT_PD_OBS_DIM,
            JOINT_PD_ACTION_DIM,
        )?;
        ftcpg_env::ActionSpace::JointTargets { scale }
            .validate()
            .map_err(|_| ControlError::Unsupported("the action scale must be within (0, 1]"))?;
        let params = CpgParams::default();
        Ok(Self {
            policy,
            actuator: JointPdActuator::new(scale, spec),
            resting: Oscillators::at_gait(&params),
            params,
        })
    }
}

impl Controller for JointPdPolicy {
    fn name(&self) -> &str {
        "joint-position baseline"
    }

    fn reset(&mut self) {
        self.actuator.reset();
    }

    fn update(&mut self, sensors: &Sensors, command: VelocityCommand) -> Result<(), ControlError> {
        let obs = self.actuator.observation(sensors, command);
        let action: [f32; JOINT_PD_ACTION_DIM] =
            run_policy(&self.policy, &obs, "joint-position baseline")?;
        self.actuator.set_action(&action);
        Ok(())
    }

    fn joint_targets(&mut self, _dt: f32) -> [f32; NUM_JOINTS] {
        self.actuator.joint_targets()
    }

    fn cpg(&self) -> (&CpgParams, &Oscillators) {
        (&self.params, &self.resting)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftcpg_env::{ActionSpace, EnvConfig, LocomotionEnv};
    use ftcpg_nn::MlpWeights;

    /// The controller and the training environment compute the same joint targets from the
    /// same network, so an evaluation runs the policy as it trained.
    #[test]
    fn the_controller_acts_as_the_training_environment() {
        let weights = MlpWeights::single_layer(JOINT_PD_OBS_DIM, 0.01, vec![0.1; 12]);
        let net = Network::from_nnef(&ftcpg_nn::write_nnef(&weights).unwrap()).unwrap();
        let config = EnvConfig {
            action: ActionSpace::LEGGED_GYM,
            ..EnvConfig::default()
        };
        let mut env = LocomotionEnv::new(config, 3).unwrap();
        let spec = RobotSpec::go1();
        let mut ctrl = JointPdPolicy::new(net.clone(), 0.25, &spec).unwrap();
        for _ in 0..5 {
            let obs = env.joint_pd_observation().unwrap();
            let sensors = env.sim().sensors();
            assert_eq!(ctrl.actuator.observation(sensors, env.command()), obs);
            ctrl.update(sensors, env.command()).unwrap();
            let a: [f32; 12] = net.run(&obs).unwrap().try_into().unwrap();
            env.step(&a, None);
            assert_eq!(ctrl.joint_targets(0.005), {
                let mut pd = JointPdActuator::new(0.25, &spec);
                pd.set_action(&a);
                pd.joint_targets()
            });
        }
        let wrong = Network::from_nnef(
            &ftcpg_nn::write_nnef(&MlpWeights::single_layer(73, 0.01, vec![0.0; 12])).unwrap(),
        )
        .unwrap();
        let e = JointPdPolicy::new(wrong, 0.25, &spec)
            .unwrap_err()
            .to_string();
        assert!(e.contains("49 → 12"), "{e}");
    }
}
