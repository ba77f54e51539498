//! What PPO needs from a batch of environments.

use ftcpg_env::{VecEnv, VecStep};

/// A batch of environments that reset themselves when an episode ends.
pub trait VecEnvironment {
    fn num_envs(&self) -> usize;
    fn obs_dim(&self) -> usize;
    fn act_dim(&self) -> usize;
    /// Writes the current observations (num_envs × obs_dim, row-major).
    fn observe(&self, out: &mut [f32]);
    /// Steps every environment with its action row.
    fn step(&mut self, actions: &[f32]) -> VecStep;
}

/// Phase 1: the healthy Go1, driven through the CPG (π^h) or, for the comparison baseline,
/// through the joints' PD.
impl VecEnvironment for VecEnv {
    fn num_envs(&self) -> usize {
        self.len()
    }

    fn obs_dim(&self) -> usize {
        self.envs()
            .first()
            .map_or(ftcpg_env::layout::HEALTHY_OBS_DIM, |e| {
                e.config().phase_one_obs_dim()
            })
    }

    fn act_dim(&self) -> usize {
        ftcpg_env::layout::HEALTHY_ACTION_DIM
    }

    fn observe(&self, out: &mut [f32]) {
        self.phase_one_observations(out);
    }

    fn step(&mut self, actions: &[f32]) -> VecStep {
        self.step_healthy(actions)
    }
}
