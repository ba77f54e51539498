//! One FT-CPG environment: a simulated Go1 driven through the CPG by policy actions.

use ftcpg_cpg::Oscillators;
use ftcpg_rand::SplitMix64;
use ftcpg_robot::{
    JointHealth, JointId, JointKind, Leg, LegState, NUM_JOINTS, NUM_LEGS, RobotSpec,
};
use ftcpg_sim::Simulation;

use crate::actuator::CpgActuator;
use crate::command::VelocityCommand;
use crate::config::{EnvConfig, EnvConfigError, FaultSampling};
use crate::joint_masking::JointMasking;
use crate::joint_pd::{ActionSpace, JointPdActuator};
use crate::layout::{FAULT_ACTION_DIM, HEALTHY_ACTION_DIM};
use crate::reward::RewardTerms;
use crate::sudden::PendingFault;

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
    sim: Simulation,
    actuator: CpgActuator,
    /// `action = { joint_targets = … }`: the actions drive this instead of the CPG.
    joint_pd: Option<JointPdActuator>,
    rng: SplitMix64,
    command: VelocityCommand,
    fault_leg: Option<Leg>,
    leg_state_weights: Option<Vec<f32>>,
    /// `[env.sudden_faults]`: the episode's drawn fault, until it strikes.
    pending: Option<PendingFault>,
    /// The policy step from which π^f sees a struck fault: until then s^f reads the leg
    /// healthy and a^f is masked (`sudden_faults.detection_delay_steps`; 0 when none).
    unseen_until: u32,
    /// `[env.joint_masking]`: the share of new episodes with a masked joint, which the trainer
    /// ramps up; the config's final share until it does.
    masked_share: f32,
    steps: u32,
}

impl LocomotionEnv {
    /// A new environment, already reset; `seed` fixes every random draw it will make.
    pub fn new(config: EnvConfig, seed: u64) -> Result<Self, EnvConfigError> {
        config.validate()?;
        let spec = RobotSpec::go1();
        let sim = Simulation::new(spec.clone(), config.sim, 0)?;
        let mut env = Self {
            actuator: CpgActuator::new(config.cpg, &spec),
            joint_pd: match config.action {
                ActionSpace::Cpg => None,
                ActionSpace::JointTargets { scale } => Some(JointPdActuator::new(scale, &spec)),
            },
            config,
            spec,
            sim,
            rng: SplitMix64::new(seed),
            command: VelocityCommand::default(),
            fault_leg: None,
            leg_state_weights: None,
            pending: None,
            unseen_until: 0,
            masked_share: config.joint_masking.map_or(0.0, |m| m.share),
            steps: 0,
        };
        env.reset();
        Ok(env)
    }

    /// A new episode: fresh terrain, randomised robot, new command, and (in phase 2) a new
    /// leg state drawn 1:1:1 per joint, or by the weights a curriculum set (with
    /// `faults = "any_leg"`, on a leg drawn uniformly first).
    pub fn reset(&mut self) {
        let physics = self.config.randomization.draw(&mut self.rng);
        let (mut spec, mut sim_config) = (self.spec.clone(), self.config.sim);
        physics.apply(&mut spec, &mut sim_config);
        let seed = self.rng.next_u64();
        // Randomised values stay inside what validate() allowed; a failure is a bug here.
        self.sim = Simulation::new(spec, sim_config, seed).expect("randomised config stays valid");
        self.actuator.reset();
        if let Some(pd) = &mut self.joint_pd {
            pd.reset();
        }
        self.command = self.config.commands.sample(&mut self.rng);
        self.steps = 0;
        self.fault_leg = None;
        let faults = self.config.faults;
        let case = match (faults, &self.leg_state_weights) {
            (FaultSampling::None, _) => None,
            (_, Some(weights)) => Some(weighted_index(weights, self.rng.next_f32())),
            (FaultSampling::Leg(_), None) => Some(self.rng.below(LegState::COUNT as u64) as usize),
            (FaultSampling::AnyLeg, None) => {
                let leg = self.rng.below(NUM_LEGS as u64) as usize;
                let state = self.rng.below(LegState::COUNT as u64) as usize;
                Some(LegState::COUNT * leg + state)
            }
        };
        self.pending = None;
        self.unseen_until = 0;
        if let Some((leg, state)) = case.and_then(|c| faults.case_leg_state(c)) {
            // Only a config with sudden faults draws their numbers: other runs keep their bits.
            self.pending = self
                .config
                .sudden_faults
                .and_then(|s| s.draw(&mut self.rng, leg, state, self.config.policy_dt()));
            let now = self.pending.map_or(state, |_| LegState::HEALTHY);
            self.apply_leg_state(leg, now);
            self.steer_segment_of_pending_fault();
        }
        // Only a config with joint masking draws for it: other runs keep their bits.
        if self.config.joint_masking.is_some()
            && let Some((joint, health)) = JointMasking::draw(&mut self.rng, self.masked_share)
        {
            let mut state = LegState::HEALTHY;
            state.0[joint.kind.index()] = health;
            self.apply_leg_state(joint.leg, state);
        }
    }

    /// `[env.joint_masking]`: the share of later episodes that start with a masked joint.
    pub fn set_masked_share(&mut self, share: f32) {
        self.masked_share = share;
    }

    /// The fault this episode drew that has not struck yet (`[env.sudden_faults]`).
    pub fn pending_fault(&self) -> Option<PendingFault> {
        self.pending
    }

    /// The leg state this episode drew, struck or still pending: what the curriculum and the
    /// episode statistics count an episode under.
    pub fn episode_leg_state(&self) -> LegState {
        self.pending.map_or_else(|| self.leg_state(), |p| p.state)
    }

    /// Phase 2: draw the fault case of later episodes in proportion to `weights` (one per
    /// [`FaultSampling::cases`], indexed as [`FaultSampling::case`]) instead of 1:1:1 per
    /// joint; `None`, or weights of another length or that cannot be normalised, restore 1:1:1.
    pub fn set_leg_state_weights(&mut self, weights: Option<&[f32]>) {
        let cases = self.config.faults.cases();
        // A curriculum sized for another setting would silently fall back to 1:1:1.
        debug_assert!(
            weights.is_none_or(|w| w.len() == cases),
            "{cases} fault cases, weights for another number"
        );
        self.leg_state_weights = weights
            .filter(|w| {
                w.len() == cases
                    && w.iter().all(|x| x.is_finite() && *x >= 0.0)
                    && w.iter().sum::<f32>() > 0.0
            })
            .map(<[f32]>::to_vec);
    }

    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    pub fn oscillators(&self) -> &Oscillators {
        self.actuator.oscillators()
    }

    pub fn actuator(&self) -> &CpgActuator {
        &self.actuator
    }

    pub fn command(&self) -> VelocityCommand {
        self.command
    }

    /// Overrides the command (evaluation schedules, keyboard steering).
    pub fn set_command(&mut self, command: VelocityCommand) {
        self.command = command;
    }

    /// Sets one leg's joints now; the leg becomes the one whose state s^f reports. A fault
    /// still pending (`[env.sudden_faults]`) is dropped: the caller decides the leg from here.
    pub fn set_leg_state(&mut self, leg: Leg, state: LegState) {
        self.pending = None;
        self.unseen_until = 0;
        self.apply_leg_state(leg, state);
    }

    fn apply_leg_state(&mut self, leg: Leg, state: LegState) {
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

    /// The leg whose state s^f reports and episode statistics record, once one was set.
    pub fn fault_leg(&self) -> Option<Leg> {
        self.fault_leg
    }

    /// One policy step: a^h (and in phase 2 a^f) drive the CPG for `decimation` physics steps;
    /// with `action = { joint_targets = … }`, `healthy` is a^pd and sets the PD's targets.
    pub fn step(
        &mut self,
        healthy: &[f32; HEALTHY_ACTION_DIM],
        fault: Option<&[f32; FAULT_ACTION_DIM]>,
    ) -> StepOutcome {
        let cfg = self.config;
        // The policy chose this step's a^f seeing a healthy leg: masked, as the controller
        // masks it while ẑ says healthy, even when the fault strikes now.
        let fault = match fault {
            Some(_) if self.pending.is_some() || self.fault_unseen() => {
                Some([0.0; FAULT_ACTION_DIM])
            }
            Some(a) => {
                let mut a = *a;
                cfg.fault_outputs.apply(&mut a);
                Some(a)
            }
            None => None,
        };
        if let Some(p) = self.pending
            && self.steps >= p.at_step
        {
            self.apply_leg_state(p.leg, p.state);
            self.pending = None;
            // With no delay the next step's s^f shows the fault, as before delays existed.
            self.unseen_until = self.steps + 1 + p.delay_steps;
        }
        // With joint targets, `healthy` is a^pd and the CPG stands still.
        if let Some(pd) = &mut self.joint_pd {
            pd.set_action(healthy);
        } else {
            self.actuator.set_actions(healthy, fault.as_ref());
        }
        let mut power = 0.0;
        for _ in 0..cfg.decimation {
            let targets = match &self.joint_pd {
                Some(pd) => pd.joint_targets(),
                None => self.actuator.joint_targets(cfg.sim.dt),
            };
            self.sim.step(&targets);
            let s = self.sim.sensors();
            power += (0..NUM_JOINTS)
                .map(|i| (s.torque[i] * s.qd[i]).abs())
                .sum::<f32>();
        }
        power /= cfg.decimation as f32;
        self.steps += 1;

        let s = self.sim.sensors();
        let terminated = s.fallen() || !s.is_finite();
        let terms = RewardTerms::compute(
            &cfg.rewards,
            self.command,
            s,
            power,
            cfg.policy_dt(),
            terminated,
        );
        let c = self.command;
        let err = [
            c.vx - s.base_linear_velocity[0],
            c.vy - s.base_linear_velocity[1],
            c.wz - s.base_angular_velocity[2],
        ];
        let outcome = StepOutcome {
            reward: terms.total(),
            terms,
            terminated,
            truncated: self.steps >= cfg.episode_steps(),
            tracking_sq_error: err.map(|e| e * e),
        };
        if self.steps.is_multiple_of(self.resample_steps()) {
            self.command = cfg.commands.sample(&mut self.rng);
            self.steer_segment_of_pending_fault();
        }
        outcome
    }

    /// `sudden_faults.toward_faulty_side` / `away_from_faulty_side`: the command segment
    /// (from now to the next resampling) in which a pending fault strikes walks sideways,
    /// towards its leg's side or away from it.
    fn steer_segment_of_pending_fault(&mut self) {
        let Some(p) = self.pending.filter(|p| p.sideways != 0.0) else {
            return;
        };
        let resample = self.resample_steps();
        if p.at_step / resample == self.steps / resample {
            let side = p.sideways * p.leg.side();
            self.command = self.config.commands.sideways(&mut self.rng, side);
        }
    }

    /// Policy steps between command resamplings.
    fn resample_steps(&self) -> u32 {
        let cfg = &self.config;
        (cfg.commands.resample_seconds / cfg.policy_dt())
            .round()
            .max(1.0) as u32
    }

    /// Joint health of every joint, for evaluation and display.
    pub fn joint_health(&self, id: JointId) -> JointHealth {
        self.sim.health().joint(id)
    }
}

/// The index whose share of the cumulative weights holds `u` ∈ [0, 1).
fn weighted_index(weights: &[f32], u: f32) -> usize {
    let total: f32 = weights.iter().sum();
    let mut target = u * total;
    for (i, w) in weights.iter().enumerate() {
        if target < *w {
            return i;
        }
        target -= w;
    }
    // Rounding can leave `target` a hair above the last weight: the last positive one.
    weights.iter().rposition(|w| *w > 0.0).unwrap_or(0)
}

mod observation;
#[cfg(test)]
mod tests;
