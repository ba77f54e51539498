//! Recording the discriminator's data: the phase-2 setting (π^h and π^f with the true Z) walking
//! with random commands, each step's s^h and the leg's true state — for one leg, or (with
//! `faults = "any_leg"`) for whichever leg the episode drew, walked by a π^f for any leg; or,
//! for the joint-state estimator of [8] (`[env.joint_masking]`), its joint-masking policy on
//! the true joint status, each step's s^pd and the masked joint.

use ftcpg_control::{DISCRIMINATOR_HISTORY, FtCpgOptions, masked_fault_action};
use ftcpg_env::layout::{
    FAULT_ACTION_DIM, HEALTHY_ACTION_DIM, HEALTHY_OBS_DIM, JOINT_PD_ACTION_DIM,
};
use ftcpg_env::{EnvConfig, EnvConfigError, FaultSampling, LocomotionEnv};
use ftcpg_nn::Network;
use ftcpg_rand::SplitMix64;
use ftcpg_robot::{Leg, LegState, NUM_JOINTS, RobotHealth};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Steps into an episode at which a sudden fault may appear (the recorder's own draw; with
/// `[env.sudden_faults]` the environment draws them).
const SUDDEN_AFTER_STEPS: std::ops::Range<u64> = 25..600;

/// Recorded steps, in episodes laid end to end.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LegStateData {
    /// s^h per step [steps × 73] (s^pd [steps × 49] for the joint-state estimator).
    pub observations: Vec<f32>,
    /// The leg's true state per step, as [`LegState::index`].
    pub states: Vec<u8>,
    /// Which leg `states` describes per step, as [`Leg::index`] (the other legs are healthy).
    pub legs: Vec<u8>,
    /// Recorded for a discriminator of any leg: labels cover all 12 joints, not one leg's 3.
    pub any_leg: bool,
    /// Index of the first step of each step's episode.
    pub episode_start: Vec<u32>,
    /// Steps the current state has lasted when the step was recorded (0: it just changed).
    pub since_change: Vec<u32>,
    /// Whether the state at this step arrived in the middle of the episode.
    pub sudden: Vec<bool>,
}

impl LegStateData {
    pub fn len(&self) -> usize {
        self.states.len()
    }

    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    pub fn state(&self, i: usize) -> LegState {
        LegState::from_index(self.states[i] as usize).expect("recorded from a LegState")
    }

    /// Values of one step's observation: 73 (s^h), or 49 (s^pd).
    pub fn obs_dim(&self) -> usize {
        if self.is_empty() {
            HEALTHY_OBS_DIM
        } else {
            self.observations.len() / self.len()
        }
    }

    /// Joints a label row holds: 3 (one leg), or 12 for any leg.
    pub fn joints(&self) -> usize {
        if self.any_leg { NUM_JOINTS } else { 3 }
    }

    /// The true health of every joint at step `i`.
    pub fn health(&self, i: usize) -> RobotHealth {
        let mut health = RobotHealth::HEALTHY;
        let leg = Leg::from_index(self.legs[i] as usize).expect("recorded from a Leg");
        health.set_leg(leg, self.state(i));
        health
    }

    /// Appends step `i`'s labels ([`Self::joints`] of them, 0 healthy, 1 locked, 2 power
    /// loss) to `out`.
    pub fn push_labels(&self, i: usize, out: &mut Vec<u8>) {
        if self.any_leg {
            out.extend(self.health(i).0.iter().map(|h| h.label() as u8));
        } else {
            out.extend(self.state(i).labels().iter().map(|&l| l as u8));
        }
    }

    /// The window ending at step `i` (oldest first), padded at an episode start with the
    /// episode's first step, as the controller pads its history.
    pub fn window(&self, i: usize, out: &mut [f32]) {
        let (start, dim) = (self.episode_start[i] as usize, self.obs_dim());
        for (k, chunk) in out.chunks_exact_mut(dim).enumerate() {
            let j = (i + k + 1).saturating_sub(DISCRIMINATOR_HISTORY).max(start);
            chunk.copy_from_slice(&self.observations[j * dim..(j + 1) * dim]);
        }
    }

    /// One epoch's steps before shuffling: every step once, and those recorded fewer than
    /// `onset_steps` after their leg state took effect `repeats` times in all.
    pub fn epoch_steps(&self, onset_steps: u32, repeats: u32) -> Vec<usize> {
        let mut steps: Vec<usize> = (0..self.len()).collect();
        for _ in 1..repeats {
            steps.extend((0..self.len()).filter(|&i| self.since_change[i] < onset_steps));
        }
        steps
    }

    /// Appends `other`'s episodes after these.
    pub fn append(&mut self, mut other: LegStateData) {
        let offset = self.len() as u32;
        other.episode_start.iter_mut().for_each(|s| *s += offset);
        self.observations.append(&mut other.observations);
        self.states.append(&mut other.states);
        self.legs.append(&mut other.legs);
        self.any_leg |= other.any_leg;
        self.episode_start.append(&mut other.episode_start);
        self.since_change.append(&mut other.since_change);
        self.sudden.append(&mut other.sudden);
    }
}

/// The policies that walk the robot while it is recorded.
#[derive(Clone, Debug)]
pub enum Walkers {
    /// FT-CPG's π^h and π^f.
    FtCpg { healthy: Network, fault: Network },
    /// A joint-masking policy of [8] on s^jm.
    JointMasking { policy: Network },
}

/// A discriminator in the loop: maps the last 10 s^h (730 values, oldest first) to ẑ of every
/// joint (a one-leg discriminator's on its leg, the rest healthy). With one, π^f sees ẑ and the
/// mask follows ẑ, exactly as FT-CPG runs, while the labels stay the true state (DAgger-style
/// data on the states the discriminator itself leads to).
pub type Estimator<'a> = &'a (dyn Fn(&[f32]) -> RobotHealth + Sync);

/// One environment's plan for its episode: the state it will switch to, and when.
struct Episode {
    start: u32,
    switch: Option<(u32, Leg, LegState)>,
}

fn begin_episode(
    env: &mut LocomotionEnv,
    rng: &mut SplitMix64,
    sudden: f32,
    start: u32,
) -> Episode {
    let drawn = env.leg_state();
    // A joint-masking episode that kept every joint healthy has no faulty leg.
    let leg = env.fault_leg().unwrap_or(Leg::FrontLeft);
    let switch = if rng.range(0.0, 1.0) < sudden {
        env.set_leg_state(leg, LegState::HEALTHY);
        let at =
            SUDDEN_AFTER_STEPS.start + rng.below(SUDDEN_AFTER_STEPS.end - SUDDEN_AFTER_STEPS.start);
        Some((at as u32, leg, drawn))
    } else {
        None
    };
    Episode { start, switch }
}

fn run(net: &Network, x: &[f32]) -> Vec<f32> {
    net.run(x).expect("the walkers were checked when loaded")
}

/// The walkers' actions for this step, acting on `acted_on` (the true health, or ẑ).
fn step_walkers(
    env: &mut LocomotionEnv,
    walkers: &Walkers,
    acted_on: &RobotHealth,
    any_leg: bool,
) -> ftcpg_env::StepOutcome {
    let (sensors, command) = (env.sim().sensors(), env.command());
    match walkers {
        Walkers::FtCpg { healthy, fault } => {
            let s_h = env.healthy_observation();
            let a_h: [f32; HEALTHY_ACTION_DIM] =
                run(healthy, &s_h).try_into().expect("π^h gives 12");
            let leg = env.fault_leg().expect("phase 2 draws a leg at every reset");
            let s_f: Vec<f32> = if any_leg {
                let s_f = env
                    .actuator()
                    .any_leg_fault_observation(sensors, command, acted_on);
                s_f.to_vec()
            } else {
                let s_f = env
                    .actuator()
                    .fault_observation(sensors, command, acted_on.leg(leg));
                s_f.to_vec()
            };
            let a_f: [f32; FAULT_ACTION_DIM] = run(fault, &s_f).try_into().expect("π^f gives 24");
            let options = FtCpgOptions::default();
            let a_f = masked_fault_action(&a_f, acted_on.num_faulty() == 0, options);
            env.step(&a_h, Some(&a_f))
        }
        Walkers::JointMasking { policy } => {
            let pd = env.joint_pd().expect("joint masking drives the joints");
            let s_jm = pd.joint_masking_observation(sensors, command, &acted_on.matrix());
            let a: [f32; JOINT_PD_ACTION_DIM] =
                run(policy, &s_jm).try_into().expect("the policy gives 12");
            env.step(&a, None)
        }
    }
}

fn record_env(
    config: EnvConfig,
    walkers: &Walkers,
    steps: usize,
    seed: u64,
    sudden: f32,
    estimator: Option<Estimator>,
) -> Result<LegStateData, EnvConfigError> {
    let mut env = LocomotionEnv::new(config, seed)?;
    let mut rng = SplitMix64::new(seed ^ 0x5DEE_CE66_D1CE_4E5B);
    let joint_masking = matches!(walkers, Walkers::JointMasking { .. });
    let mut data = LegStateData {
        any_leg: config.faults == FaultSampling::AnyLeg || joint_masking,
        ..LegStateData::default()
    };
    let mut episode = begin_episode(&mut env, &mut rng, sudden, 0);
    let (mut in_episode, mut since, mut is_sudden) = (0u32, 0u32, false);
    let mut window = Vec::new();
    for i in 0..steps {
        if let Some((at, leg, state)) = episode.switch
            && at == in_episode
        {
            env.set_leg_state(leg, state);
            (since, is_sudden) = (0, true);
        }
        match env.joint_pd_observation() {
            Some(s_pd) if joint_masking => data.observations.extend_from_slice(&s_pd),
            _ => data
                .observations
                .extend_from_slice(&env.healthy_observation()),
        }
        let leg = env.fault_leg().unwrap_or(Leg::FrontLeft);
        data.states.push(env.leg_state().index() as u8);
        data.legs.push(leg.index() as u8);
        data.episode_start.push(episode.start);
        data.since_change.push(since);
        data.sudden.push(is_sudden);
        let acted_on = match estimator {
            Some(estimate) => {
                window.resize(DISCRIMINATOR_HISTORY * data.obs_dim(), 0.0);
                data.window(i, &mut window);
                estimate(&window)
            }
            None => env.sim().health(),
        };
        let pending = env.pending_fault().is_some();
        let outcome = step_walkers(&mut env, walkers, &acted_on, data.any_leg);
        in_episode += 1;
        since += 1;
        // `[env.sudden_faults]` struck during this step: the next observation is its first.
        if pending && env.pending_fault().is_none() {
            (since, is_sudden) = (0, true);
        }
        if outcome.terminated || outcome.truncated {
            env.reset();
            episode = begin_episode(&mut env, &mut rng, sudden, i as u32 + 1);
            (in_episode, since, is_sudden) = (0, 0, false);
        }
    }
    Ok(data)
}

/// Records `steps` policy steps over `num_envs` environments in parallel (deterministic for a
/// seed, whatever the number of threads).
pub fn record(
    config: EnvConfig,
    walkers: &Walkers,
    num_envs: usize,
    steps: usize,
    sudden: f32,
    seed: u64,
    estimator: Option<Estimator>,
) -> Result<LegStateData, EnvConfigError> {
    if config.faults == FaultSampling::None && config.joint_masking.is_none() {
        return Err(EnvConfigError::Range {
            name: "faults",
            value: "none".into(),
            reason: "recording leg states needs env.faults = { leg = ... } or \"any_leg\" (or [env.joint_masking])",
        });
    }
    if matches!(walkers, Walkers::JointMasking { .. }) != config.joint_masking.is_some() {
        return Err(EnvConfigError::Range {
            name: "joint_masking",
            value: format!("{:?}", config.joint_masking.map(|m| m.share)),
            reason: "a joint-masking policy walks with [env.joint_masking] set, and only then",
        });
    }
    let per_env = steps.div_ceil(num_envs);
    let parts: Vec<Result<LegStateData, EnvConfigError>> = (0..num_envs)
        .into_par_iter()
        .map(|e| {
            let seed =
                SplitMix64::new(seed ^ (e as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)).next_u64();
            record_env(config, walkers, per_env, seed, sudden, estimator)
        })
        .collect();
    let mut data = LegStateData::default();
    for part in parts {
        data.append(part?);
    }
    Ok(data)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_epoch_repeats_only_the_steps_near_an_onset() {
        let data = LegStateData {
            since_change: vec![0, 1, 2, 3, 0, 1],
            states: vec![0; 6],
            ..LegStateData::default()
        };
        assert_eq!(data.epoch_steps(2, 1), vec![0, 1, 2, 3, 4, 5]);
        assert_eq!(
            data.epoch_steps(2, 3),
            vec![0, 1, 2, 3, 4, 5, 0, 1, 4, 5, 0, 1, 4, 5]
        );
    }
}
