//! The environment's settings, as the trainer's TOML gives them.

use ftcpg_cpg::CpgParams;
use ftcpg_robot::{Leg, LegState, NUM_LEGS};
use ftcpg_schema::FaultOutputs;
use ftcpg_sim::{LivePhysics, SimConfig, TerrainKind};
use serde::{Deserialize, Serialize};

use crate::command::CommandRanges;
use crate::joint_masking::JointMasking;
use crate::joint_pd::ActionSpace;
use crate::reward::RewardScales;
use crate::sudden::SuddenFaults;

/// Which joints fail at each episode start.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultSampling {
    /// Phase 1: always healthy.
    #[default]
    None,
    /// Phase 2: every joint of this leg healthy / locked / power loss with probability 1:1:1.
    Leg(Leg),
    /// Beyond the paper: each episode picks one of the four legs uniformly, then its joints
    /// 1:1:1; π^f sees the whole robot's Z (s^f_any, [`crate::layout::ANY_LEG_FAULT_OBS_DIM`]).
    AnyLeg,
}

impl FaultSampling {
    /// The one leg whose faults phase 2 trains, if it trains one leg.
    pub fn leg(self) -> Option<Leg> {
        match self {
            FaultSampling::Leg(leg) => Some(leg),
            FaultSampling::None | FaultSampling::AnyLeg => None,
        }
    }

    /// Size of s^f in this setting (phase 1 has none, but reports the paper's).
    pub fn fault_obs_dim(self) -> usize {
        match self {
            FaultSampling::AnyLeg => crate::layout::ANY_LEG_FAULT_OBS_DIM,
            FaultSampling::None | FaultSampling::Leg(_) => crate::layout::FAULT_OBS_DIM,
        }
    }

    /// How many fault cases an episode can start in: the 27 leg states of the leg, or 4 × 27
    /// (leg, state) pairs for any leg (each leg's healthy state counted once per leg).
    pub fn cases(self) -> usize {
        match self {
            FaultSampling::None => 0,
            FaultSampling::Leg(_) => LegState::COUNT,
            FaultSampling::AnyLeg => NUM_LEGS * LegState::COUNT,
        }
    }

    /// The case an episode with `state` on `leg` is in: the state's index, or for any leg
    /// 27 · leg + state. `None` in phase 1.
    pub fn case(self, leg: Option<Leg>, state: LegState) -> Option<usize> {
        match (self, leg) {
            (FaultSampling::None, _) => None,
            (FaultSampling::Leg(_), _) => Some(state.index()),
            (FaultSampling::AnyLeg, Some(leg)) => {
                Some(LegState::COUNT * leg.index() + state.index())
            }
            (FaultSampling::AnyLeg, None) => None,
        }
    }

    /// The leg and state of case `case` (see [`Self::case`]).
    pub fn case_leg_state(self, case: usize) -> Option<(Leg, LegState)> {
        match self {
            FaultSampling::None => None,
            FaultSampling::Leg(leg) => Some((leg, LegState::from_index(case)?)),
            FaultSampling::AnyLeg => Some((
                Leg::from_index(case / LegState::COUNT)?,
                LegState::from_index(case % LegState::COUNT)?,
            )),
        }
    }
}

/// Domain randomisation, drawn at every reset.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Randomization {
    /// [lo, hi] of the friction coefficient of feet and ground.
    pub friction: [f32; 2],
    /// [lo, hi] of a mass added to the trunk, kg (payload, battery).
    pub added_trunk_mass: [f32; 2],
    /// [lo, hi] of a factor on Kp and Kd (motor strength).
    pub motor_strength: [f32; 2],
}

impl Default for Randomization {
    fn default() -> Self {
        Self {
            friction: [0.6, 1.2],
            added_trunk_mass: [-0.5, 1.5],
            motor_strength: [0.9, 1.1],
        }
    }
}

impl Randomization {
    /// One episode's (or one evaluated robot's) physics: friction, added trunk mass and motor
    /// strength, drawn in that order; a range with lo = hi draws nothing.
    pub fn draw(&self, rng: &mut ftcpg_rand::SplitMix64) -> LivePhysics {
        let mut draw = |[lo, hi]: [f32; 2]| if hi > lo { rng.range(lo, hi) } else { lo };
        LivePhysics {
            friction: draw(self.friction),
            added_trunk_mass: draw(self.added_trunk_mass),
            motor_strength: draw(self.motor_strength),
        }
    }

    /// No randomisation: the nominal robot (evaluation uses this).
    pub fn none() -> Self {
        Self {
            friction: [0.8, 0.8],
            added_trunk_mass: [0.0, 0.0],
            motor_strength: [1.0, 1.0],
        }
    }
}

/// Everything that defines the MDP.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvConfig {
    pub sim: SimConfig,
    pub cpg: CpgParams,
    /// Physics steps per policy step (the paper: 4, i.e. 200 Hz physics, 50 Hz policy).
    pub decimation: usize,
    pub episode_seconds: f32,
    pub commands: CommandRanges,
    pub rewards: RewardScales,
    pub randomization: Randomization,
    pub faults: FaultSampling,
    /// Phase 2, beyond the paper: a share of episodes get their leg state mid-episode.
    pub sudden_faults: Option<SuddenFaults>,
    /// Phase 2: the parts of a^f that act (the paper's ablations remove one).
    pub fault_outputs: FaultOutputs,
    /// What the policy's action drives: the CPG, or (the comparison baseline) the joints' PD.
    pub action: ActionSpace,
    /// With joint targets: "Random joint masking" [8], one joint masked in a share of episodes
    /// and the whole robot's Z in the observation (s^jm).
    pub joint_masking: Option<JointMasking>,
}

impl Default for EnvConfig {
    fn default() -> Self {
        Self {
            sim: SimConfig {
                terrain: TerrainKind::PAPER_ROUGH,
                ..SimConfig::default()
            },
            cpg: CpgParams::default(),
            decimation: 4,
            episode_seconds: 20.0,
            commands: CommandRanges::default(),
            rewards: RewardScales::default(),
            randomization: Randomization::default(),
            faults: FaultSampling::None,
            sudden_faults: None,
            fault_outputs: FaultOutputs::All,
            action: ActionSpace::Cpg,
            joint_masking: None,
        }
    }
}

pub use crate::config_error::EnvConfigError;

impl EnvConfig {
    /// Size of the observation of the policy phase 1 trains: s^h, s^pd for joint targets, or
    /// s^jm with joint masking.
    pub fn phase_one_obs_dim(&self) -> usize {
        match (self.action, self.joint_masking) {
            (ActionSpace::Cpg, _) => crate::layout::HEALTHY_OBS_DIM,
            (ActionSpace::JointTargets { .. }, None) => crate::layout::JOINT_PD_OBS_DIM,
            (ActionSpace::JointTargets { .. }, Some(_)) => crate::layout::JOINT_MASKING_OBS_DIM,
        }
    }

    pub fn policy_dt(&self) -> f32 {
        self.sim.dt * self.decimation as f32
    }

    pub fn episode_steps(&self) -> u32 {
        (self.episode_seconds / self.policy_dt()).round() as u32
    }

    pub fn validate(&self) -> Result<(), EnvConfigError> {
        self.sim.validate()?;
        self.cpg.validate()?;
        self.action.validate()?;
        if self.action != ActionSpace::Cpg
            && (self.faults != FaultSampling::None || self.sudden_faults.is_some())
        {
            return Err(EnvConfigError::Range {
                name: "action",
                value: "joint_targets".to_owned(),
                reason: "a joint-position policy trains in phase 1: it takes no faults or \
                         sudden_faults (joint_masking masks its joints)",
            });
        }
        if let Some(masking) = &self.joint_masking {
            if self.action == ActionSpace::Cpg {
                return Err(EnvConfigError::Range {
                    name: "joint_masking",
                    value: format!("share {}", masking.share),
                    reason: "is for a joint-position policy: set action = { joint_targets = … }",
                });
            }
            masking.validate()?;
        }
        let range = |name, value: String, reason| {
            Err(EnvConfigError::Range {
                name,
                value,
                reason,
            })
        };
        if !(1..=20).contains(&self.decimation) {
            return range(
                "decimation",
                self.decimation.to_string(),
                "must be within 1–20",
            );
        }
        if !(self.episode_seconds.is_finite()
            && self.episode_seconds > 0.0
            && self.episode_seconds <= 600.0)
        {
            return range(
                "episode_seconds",
                self.episode_seconds.to_string(),
                "must be within (0, 600]",
            );
        }
        let c = &self.commands;
        for (name, v) in [
            ("commands.vx", c.vx),
            ("commands.vy", c.vy),
            ("commands.wz", c.wz),
        ] {
            if !(v.is_finite() && (0.0..=3.0).contains(&v)) {
                return range(name, v.to_string(), "must be a half-width within [0, 3]");
            }
        }
        if !(0.0..=1.0).contains(&c.zero_probability) {
            return range(
                "commands.zero_probability",
                c.zero_probability.to_string(),
                "must be a probability",
            );
        }
        if !(0.0..=1.0).contains(&c.single_axis_probability) {
            return range(
                "commands.single_axis_probability",
                c.single_axis_probability.to_string(),
                "must be a probability",
            );
        }
        if !(0.0..=1.0).contains(&c.single_axis_min_fraction) {
            return range(
                "commands.single_axis_min_fraction",
                c.single_axis_min_fraction.to_string(),
                "must be a fraction within [0, 1]",
            );
        }
        if !(c.resample_seconds.is_finite() && c.resample_seconds > 0.0) {
            return range(
                "commands.resample_seconds",
                c.resample_seconds.to_string(),
                "must be positive",
            );
        }
        if let Some(sudden) = &self.sudden_faults {
            if self.faults == FaultSampling::None {
                return range(
                    "sudden_faults",
                    format!("share {}", sudden.share),
                    "needs phase 2 (faults names a leg or any_leg)",
                );
            }
            sudden.validate(self.episode_seconds)?;
        }
        if !self.fault_outputs.is_all() && self.faults == FaultSampling::None {
            return range(
                "fault_outputs",
                self.fault_outputs.as_str().to_owned(),
                "removes a part of a^f, so it needs phase 2 (faults names a leg or any_leg)",
            );
        }
        let w = &self.rewards;
        for (name, sigma) in [
            ("rewards.tracking_sigma", Some(w.tracking_sigma)),
            ("rewards.tracking_sigma_yaw_rate", w.tracking_sigma_yaw_rate),
        ] {
            if let Some(sigma) = sigma
                && !(sigma.is_finite() && sigma > 0.0)
            {
                return range(
                    name,
                    sigma.to_string(),
                    "must be positive (it divides the squared tracking error)",
                );
            }
        }
        for (name, v) in [
            ("rewards.tracking_vx", w.tracking_vx),
            ("rewards.tracking_vy", w.tracking_vy),
            ("rewards.tracking_yaw_rate", w.tracking_yaw_rate),
            ("rewards.vertical_velocity", w.vertical_velocity),
            ("rewards.roll_pitch_rate", w.roll_pitch_rate),
            ("rewards.power", w.power),
            ("rewards.termination", w.termination),
        ] {
            if !v.is_finite() {
                return range(name, v.to_string(), "must be a finite number");
            }
        }
        let r = &self.randomization;
        for (name, [lo, hi], min, max) in [
            ("randomization.friction", r.friction, 0.05, 3.0),
            (
                "randomization.added_trunk_mass",
                r.added_trunk_mass,
                -3.0,
                10.0,
            ),
            ("randomization.motor_strength", r.motor_strength, 0.1, 3.0),
        ] {
            if !(lo.is_finite() && hi.is_finite() && min <= lo && lo <= hi && hi <= max) {
                return range(
                    name,
                    format!("[{lo}, {hi}]"),
                    "needs lo <= hi within the allowed range",
                );
            }
        }
        // Every reset scales the PD gains by a draw of motor_strength: the range's ends must
        // still give a simulation that validates, or a reset would fail mid-run.
        for strength in r.motor_strength {
            let drawn = SimConfig {
                kp: self.sim.kp * strength,
                kd: self.sim.kd * strength,
                ..self.sim
            };
            if drawn.validate().is_err() {
                return range(
                    "randomization.motor_strength",
                    format!("[{}, {}]", r.motor_strength[0], r.motor_strength[1]),
                    "scales sim.kp or sim.kd beyond the simulation's limits (kp 0–500, kd 0–20)",
                );
            }
        }
        Ok(())
    }
}
