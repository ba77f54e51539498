//! One FT-CPG environment: a simulated Go1 driven through the CPG by policy actions.

use ftcpg_cpg::{Drive, Oscillators, foot_targets, joint_targets};
use ftcpg_robot::{
    JointHealth, JointId, JointKind, Leg, LegGeometry, LegState, NUM_JOINTS, RobotSpec,
};
use ftcpg_sim::{Simulation, SplitMix64};

use crate::action::{FaultAction, healthy_modulation};
use crate::command::VelocityCommand;
use crate::config::{EnvConfig, EnvConfigError, FaultSampling};
use crate::layout::{self, FAULT_ACTION_DIM, FAULT_OBS_DIM, HEALTHY_ACTION_DIM, HEALTHY_OBS_DIM};
use crate::reward::RewardTerms;

/// What one policy step produced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutcome {
    pub reward: f32,
    pub terms: RewardTerms,
    /// The robot fell: the episode ends and its value is zero from here.
    pub terminated: bool,
    /// The episode reached its time limit: it ends, but its value would go on.
    pub truncated: bool,
    /// Squared velocity-tracking errors of v_x, v_y, ω_z at this step.
    pub tracking_sq_error: [f32; 3],
}

/// A simulated Go1 whose CPG is driven by policy actions at 50 Hz.
#[derive(Debug)]
pub struct LocomotionEnv {
    config: EnvConfig,
    spec: RobotSpec,
    legs: [LegGeometry; 4],
    sim: Simulation,
    oscillators: Oscillators,
    rng: SplitMix64,
    command: VelocityCommand,
    last_action: [f32; HEALTHY_ACTION_DIM],
    last_fault_action: [f32; FAULT_ACTION_DIM],
    fault_leg: Option<Leg>,
    steps: u32,
}

fn clip(a: f32) -> f32 {
    if a.is_finite() {
        a.clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

impl LocomotionEnv {
    /// A new environment, already reset; `seed` fixes every random draw it will make.
    pub fn new(config: EnvConfig, seed: u64) -> Result<Self, EnvConfigError> {
        config.validate()?;
        let spec = RobotSpec::go1();
        let sim = Simulation::new(spec.clone(), config.sim, 0)?;
        let mut env = Self {
            legs: Leg::ALL.map(|l| spec.leg_geometry(l)),
            oscillators: Oscillators::at_gait(&config.cpg),
            config,
            spec,
            sim,
            rng: SplitMix64::new(seed),
            command: VelocityCommand::default(),
            last_action: [0.0; HEALTHY_ACTION_DIM],
            last_fault_action: [0.0; FAULT_ACTION_DIM],
            fault_leg: None,
            steps: 0,
        };
        env.reset();
        Ok(env)
    }

    /// A new episode: fresh terrain, randomised robot, new command, and (in phase 2) a new
    /// leg state drawn 1:1:1 per joint.
    pub fn reset(&mut self) {
        let r = self.config.randomization;
        let mut draw = |[lo, hi]: [f32; 2]| if hi > lo { self.rng.range(lo, hi) } else { lo };
        let friction = draw(r.friction);
        let mass = draw(r.added_trunk_mass);
        let strength = draw(r.motor_strength);
        let mut spec = self.spec.clone();
        spec.trunk.mass += mass;
        let sim_config = ftcpg_sim::SimConfig {
            friction,
            kp: self.config.sim.kp * strength,
            kd: self.config.sim.kd * strength,
            ..self.config.sim
        };
        let seed = self.rng.next_u64();
        // Randomised values stay inside what validate() allowed; a failure is a bug here.
        self.sim = Simulation::new(spec, sim_config, seed).expect("randomised config stays valid");
        self.oscillators = Oscillators::at_gait(&self.config.cpg);
        self.command = self.config.commands.sample(&mut self.rng);
        self.last_action = [0.0; HEALTHY_ACTION_DIM];
        self.last_fault_action = [0.0; FAULT_ACTION_DIM];
        self.steps = 0;
        self.fault_leg = None;
        if let FaultSampling::Leg(leg) = self.config.faults {
            let state = LegState::from_index(self.rng.below(LegState::COUNT as u64) as usize)
                .expect("index below COUNT");
            self.set_leg_state(leg, state);
        }
    }

    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    pub fn oscillators(&self) -> &Oscillators {
        &self.oscillators
    }

    pub fn command(&self) -> VelocityCommand {
        self.command
    }

    /// Overrides the command (evaluation schedules, keyboard steering).
    pub fn set_command(&mut self, command: VelocityCommand) {
        self.command = command;
    }

    /// Sets one leg's joints now; the leg becomes the one whose state s^f reports.
    pub fn set_leg_state(&mut self, leg: Leg, state: LegState) {
        for (kind, health) in JointKind::ALL.into_iter().zip(state.0) {
            self.sim.set_joint_health(JointId::new(leg, kind), health);
        }
        self.fault_leg = Some(leg);
    }

    /// The true state of the leg s^f reports (the configured faulty leg, or FL).
    pub fn leg_state(&self) -> LegState {
        self.sim
            .health()
            .leg(self.fault_leg.unwrap_or(Leg::FrontLeft))
    }

    /// Seconds since the episode started.
    pub fn time(&self) -> f32 {
        self.steps as f32 * self.config.policy_dt()
    }

    /// s^h, laid out as [`layout`] documents.
    pub fn healthy_observation(&self) -> [f32; HEALTHY_OBS_DIM] {
        let s = self.sim.sensors();
        let mut o = [0.0; HEALTHY_OBS_DIM];
        o[layout::BASE_ANGULAR_VELOCITY].copy_from_slice(&s.base_angular_velocity);
        o[layout::PROJECTED_GRAVITY].copy_from_slice(&s.projected_gravity);
        o[layout::COMMAND].copy_from_slice(&self.command.to_array());
        o[layout::JOINT_POSITIONS].copy_from_slice(&s.q);
        o[layout::JOINT_VELOCITIES].copy_from_slice(&s.qd);
        for (v, c) in o[layout::FOOT_CONTACTS].iter_mut().zip(s.foot_contacts) {
            *v = if c { 1.0 } else { 0.0 };
        }
        o[layout::LAST_ACTION].copy_from_slice(&self.last_action);
        o[layout::CPG_STATE].copy_from_slice(&self.oscillators.observation());
        o
    }

    /// s^f: s^h, the last fault action, and the true leg-state matrix Z.
    pub fn fault_observation(&self) -> [f32; FAULT_OBS_DIM] {
        let mut o = [0.0; FAULT_OBS_DIM];
        o[..HEALTHY_OBS_DIM].copy_from_slice(&self.healthy_observation());
        o[layout::LAST_FAULT_ACTION].copy_from_slice(&self.last_fault_action);
        let z = self.leg_state().matrix();
        for (j, row) in z.iter().enumerate() {
            o[layout::LEG_STATE.start + 3 * j..layout::LEG_STATE.start + 3 * j + 3]
                .copy_from_slice(row);
        }
        o
    }

    /// One policy step: a^h (and in phase 2 a^f) drive the CPG for `decimation` physics steps.
    pub fn step(
        &mut self,
        healthy: &[f32; HEALTHY_ACTION_DIM],
        fault: Option<&[f32; FAULT_ACTION_DIM]>,
    ) -> StepOutcome {
        let cfg = self.config;
        self.last_action = healthy.map(clip);
        let modulation = healthy_modulation(&cfg.cpg, &self.last_action);
        let fault = fault.map(|a| {
            self.last_fault_action = a.map(clip);
            FaultAction::from_action(&cfg.cpg, &self.last_fault_action)
        });
        let drive = Drive::new(&cfg.cpg, &modulation, fault.as_ref().map(|f| &f.offsets));
        let residual = fault.as_ref().map(|f| &f.residual);
        let mut power = 0.0;
        for _ in 0..cfg.decimation {
            self.oscillators.step(&cfg.cpg, &drive, cfg.sim.dt);
            let targets = joint_targets(
                &foot_targets(&cfg.cpg, &self.oscillators),
                &self.legs,
                residual,
            );
            self.sim.step(&targets);
            let s = self.sim.sensors();
            power += (0..NUM_JOINTS)
                .map(|i| (s.torque[i] * s.qd[i]).abs())
                .sum::<f32>();
        }
        power /= cfg.decimation as f32;
        self.steps += 1;

        let s = self.sim.sensors();
        let terms = RewardTerms::compute(&cfg.rewards, self.command, s, power, cfg.policy_dt());
        let c = self.command;
        let err = [
            c.vx - s.base_linear_velocity[0],
            c.vy - s.base_linear_velocity[1],
            c.wz - s.base_angular_velocity[2],
        ];
        let outcome = StepOutcome {
            reward: terms.total(),
            terms,
            terminated: s.fallen() || !s.is_finite(),
            truncated: self.steps >= cfg.episode_steps(),
            tracking_sq_error: err.map(|e| e * e),
        };
        let resample = (cfg.commands.resample_seconds / cfg.policy_dt())
            .round()
            .max(1.0) as u32;
        if self.steps.is_multiple_of(resample) {
            self.command = cfg.commands.sample(&mut self.rng);
        }
        outcome
    }

    /// Joint health of every joint, for evaluation and display.
    pub fn joint_health(&self, id: JointId) -> JointHealth {
        self.sim.health().joint(id)
    }
}
