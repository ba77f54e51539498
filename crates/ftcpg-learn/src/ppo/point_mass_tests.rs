//! PPO learns a tiny task in seconds: steer a point mass onto a random target.

use super::{Ppo, PpoConfig, VecEnvironment};
use ftcpg_env::{EpisodeStats, VecStep};
use ftcpg_rand::SplitMix64;

const EPISODE: u32 = 30;

struct PointMass {
    pos: Vec<[f32; 2]>,
    target: Vec<[f32; 2]>,
    steps: Vec<u32>,
    returns: Vec<f32>,
    rng: SplitMix64,
}

impl PointMass {
    fn new(n: usize) -> Self {
        let mut env = Self {
            pos: vec![[0.0; 2]; n],
            target: vec![[0.0; 2]; n],
            steps: vec![0; n],
            returns: vec![0.0; n],
            rng: SplitMix64::new(3),
        };
        for k in 0..n {
            env.reset(k);
        }
        env
    }

    fn reset(&mut self, k: usize) {
        self.pos[k] = [self.rng.range(-1.0, 1.0), self.rng.range(-1.0, 1.0)];
        self.target[k] = [self.rng.range(-1.0, 1.0), self.rng.range(-1.0, 1.0)];
        self.steps[k] = 0;
        self.returns[k] = 0.0;
    }

    fn distance(&self, k: usize) -> f32 {
        let (p, t) = (self.pos[k], self.target[k]);
        ((p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2)).sqrt()
    }
}

impl VecEnvironment for PointMass {
    fn num_envs(&self) -> usize {
        self.pos.len()
    }
    fn obs_dim(&self) -> usize {
        4
    }
    fn act_dim(&self) -> usize {
        2
    }
    fn observe(&self, out: &mut [f32]) {
        for (k, row) in out.chunks_exact_mut(4).enumerate() {
            row.copy_from_slice(&[
                self.pos[k][0],
                self.pos[k][1],
                self.target[k][0],
                self.target[k][1],
            ]);
        }
    }
    fn step(&mut self, actions: &[f32]) -> VecStep {
        let mut out = VecStep::default();
        for k in 0..self.num_envs() {
            for i in 0..2 {
                self.pos[k][i] += 0.1 * actions[2 * k + i].clamp(-1.0, 1.0);
            }
            let reward = -0.1 * self.distance(k);
            self.returns[k] += reward;
            self.steps[k] += 1;
            let truncated = self.steps[k] >= EPISODE;
            if truncated {
                out.finished.push(EpisodeStats {
                    reward: self.returns[k],
                    steps: EPISODE,
                    fell: false,
                    tracking_rmse: [self.distance(k), 0.0, 0.0],
                    leg_state: Default::default(),
                    fault_leg: None,
                });
                self.reset(k);
            }
            out.rewards.push(reward);
            out.terminated.push(false);
            out.truncated.push(truncated);
        }
        out
    }
}

#[test]
fn ppo_learns_to_reach_a_target() {
    let mut env = PointMass::new(64);
    let config = PpoConfig {
        hidden: vec![32, 32],
        init_noise_std: 0.5,
        ..PpoConfig::default()
    };
    let mut ppo = Ppo::new(config, 4, 2, 1);
    let mut first = None;
    let mut last = None;
    for _ in 0..60 {
        let s = ppo.iterate(&mut env);
        if let Some(r) = s.mean_episode_reward {
            first.get_or_insert(r);
            last = Some((r, s.tracking_rmse.unwrap()[0]));
        }
    }
    let (first, (last, final_distance)) = (first.unwrap(), last.unwrap());
    eprintln!("episode reward {first} -> {last}, final distance {final_distance}");
    // A random policy ends about 0.75 from the target and collects about −2.2; reaching it
    // within ~10 steps and staying there collects about −0.6.
    assert!(
        last > first + 0.8,
        "episode reward went from {first} to {last}"
    );
    assert!(
        final_distance < 0.25,
        "ends {final_distance} from the target"
    );
}

#[test]
fn a_critic_step_size_moves_the_critic_alone() {
    // Without gradient clipping nothing couples the two networks' updates within an iteration.
    let config = PpoConfig {
        hidden: vec![16],
        max_grad_norm: 1e6,
        ..PpoConfig::default()
    };
    let mut shared = Ppo::new(config.clone(), 4, 2, 1);
    let mut own = Ppo::new(config, 4, 2, 1);
    own.critic_learning_rate = Some(1e-1);
    let start = shared.model.critic.params.clone();
    shared.iterate(&mut PointMass::new(16));
    own.iterate(&mut PointMass::new(16));
    assert_eq!(own.model.actor.params, shared.model.actor.params);
    assert_eq!(own.model.log_std, shared.model.log_std);
    let moved = |p: &[f32]| -> f32 { p.iter().zip(&start).map(|(a, b)| (a - b).abs()).sum() };
    let (by_own, by_shared) = (
        moved(&own.model.critic.params),
        moved(&shared.model.critic.params),
    );
    assert!(
        by_own > 5.0 * by_shared,
        "critic moved {by_own} with its own step size, {by_shared} with the actor's"
    );
}
