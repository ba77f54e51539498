//! PPO as rsl_rl runs it: collect, GAE, epochs × minibatches of clipped-surrogate updates with
//! an adaptive learning rate.

use std::time::Instant;

use ftcpg_env::EpisodeStats;
use ftcpg_rand::SplitMix64;
use serde::{Deserialize, Serialize};

use super::config::{PpoConfig, Schedule};
use super::env::VecEnvironment;
use crate::nn::{
    ActorCritic, Adam, LossCoefficients, LossStats, Normalizer, PpoBatch, clip_grad_norm,
};

/// Everything that training state consists of: a checkpoint is this, serialised.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Ppo {
    pub config: PpoConfig,
    pub model: ActorCritic,
    pub normalizer: Normalizer,
    pub adam: [Adam; 3],
    pub learning_rate: f32,
    /// The critic's fixed step size (`[critic]`), else the actor's. Not in checkpoints, which
    /// predate it: the run's config sets it at every start and resume.
    #[serde(skip)]
    pub critic_learning_rate: Option<f32>,
    pub rng_state: u64,
    pub iteration: u64,
    pub samples: u64,
}

pub use ftcpg_schema::IterationStats;

/// One iteration's collected data.
struct Rollout {
    obs: Vec<f32>,
    actions: Vec<f32>,
    log_prob: Vec<f32>,
    mean: Vec<f32>,
    values: Vec<f32>,
    rewards: Vec<f32>,
    dones: Vec<bool>,
}

impl Ppo {
    pub fn new(config: PpoConfig, obs_dim: usize, act_dim: usize, seed: u64) -> Self {
        let mut rng = SplitMix64::new(seed);
        let model = ActorCritic::new(
            obs_dim,
            act_dim,
            &config.hidden,
            config.init_noise_std,
            &mut rng,
        );
        let adam = [
            Adam::new(model.actor.params.len()),
            Adam::new(model.critic.params.len()),
            Adam::new(act_dim),
        ];
        Self {
            learning_rate: config.learning_rate,
            normalizer: Normalizer::new(obs_dim),
            config,
            model,
            adam,
            critic_learning_rate: None,
            rng_state: rng.state(),
            iteration: 0,
            samples: 0,
        }
    }

    fn collect(
        &mut self,
        env: &mut dyn VecEnvironment,
        rng: &mut SplitMix64,
        finished: &mut Vec<EpisodeStats>,
    ) -> (Rollout, Vec<f32>) {
        let (n, od, ad) = (env.num_envs(), env.obs_dim(), env.act_dim());
        let t = self.config.steps_per_env;
        let mut r = Rollout {
            obs: Vec::with_capacity(t * n * od),
            actions: Vec::with_capacity(t * n * ad),
            log_prob: Vec::with_capacity(t * n),
            mean: Vec::with_capacity(t * n * ad),
            values: Vec::with_capacity(t * n),
            rewards: Vec::with_capacity(t * n),
            dones: Vec::with_capacity(t * n),
        };
        let mut obs = vec![0.0; n * od];
        // An unused output takes its mean: no spread (its draw is still made, so that the
        // stream of the used outputs does not depend on which are unused).
        let std: Vec<f32> = (0..ad)
            .map(|i| {
                if self.model.used(i) {
                    libm::expf(self.model.log_std[i])
                } else {
                    0.0
                }
            })
            .collect();
        for _ in 0..t {
            env.observe(&mut obs);
            self.normalizer.update(&obs);
            self.normalizer.apply(&mut obs);
            let (mean, values) =
                rayon::join(|| self.model.mean(&obs, n), || self.model.value(&obs, n));
            let actions: Vec<f32> = mean
                .iter()
                .enumerate()
                .map(|(k, m)| m + std[k % ad] * rng.normal())
                .collect();
            let step = env.step(&actions);
            for k in 0..n {
                let mut reward = step.rewards[k];
                if step.truncated[k] && !step.terminated[k] {
                    // A time-out is not a failure: bootstrap with the value of the state.
                    reward += self.config.gamma * values[k];
                }
                r.rewards.push(reward);
                r.dones.push(step.terminated[k] || step.truncated[k]);
            }
            r.log_prob.extend(self.model.log_prob(&mean, &actions));
            finished.extend(step.finished);
            r.obs.extend_from_slice(&obs);
            r.actions.extend(actions);
            r.mean.extend(mean);
            r.values.extend(values);
        }
        env.observe(&mut obs);
        self.normalizer.apply(&mut obs);
        let last_values = self.model.value(&obs, n);
        (r, last_values)
    }

    /// Generalised advantage estimation; returns (advantages normalised, returns).
    fn advantages(&self, r: &Rollout, last_values: &[f32]) -> (Vec<f32>, Vec<f32>) {
        let n = last_values.len();
        let t = r.rewards.len() / n;
        let (gamma, lambda) = (self.config.gamma, self.config.lambda);
        let mut adv = vec![0.0; t * n];
        let mut gae = vec![0.0; n];
        for step in (0..t).rev() {
            for k in 0..n {
                let i = step * n + k;
                let not_done = if r.dones[i] { 0.0 } else { 1.0 };
                let next_value = if step + 1 == t {
                    last_values[k]
                } else {
                    r.values[i + n]
                };
                let delta = r.rewards[i] + gamma * next_value * not_done - r.values[i];
                gae[k] = delta + gamma * lambda * not_done * gae[k];
                adv[i] = gae[k];
            }
        }
        let returns: Vec<f32> = adv.iter().zip(&r.values).map(|(a, v)| a + v).collect();
        let mean = adv.iter().sum::<f32>() / adv.len() as f32;
        let std =
            (adv.iter().map(|a| (a - mean) * (a - mean)).sum::<f32>() / adv.len() as f32).sqrt();
        adv.iter_mut().for_each(|a| *a = (*a - mean) / (std + 1e-8));
        (adv, returns)
    }

    fn learn(
        &mut self,
        r: &Rollout,
        adv: &[f32],
        returns: &[f32],
        rng: &mut SplitMix64,
    ) -> LossStats {
        let total = returns.len();
        let (od, ad) = (self.model.obs_dim(), self.model.act_dim());
        let mb_size = (total / self.config.minibatches).max(1);
        let coefficients = LossCoefficients {
            clip: self.config.clip,
            value: self.config.value_coef,
            entropy: self.config.entropy_coef,
            clipped_value_loss: self.config.clipped_value_loss,
        };
        let old_log_std = self.model.log_std.clone();
        let mut sum = LossStats::default();
        let mut updates = 0;
        let mut order: Vec<usize> = (0..total).collect();
        for _ in 0..self.config.epochs {
            for i in (1..total).rev() {
                order.swap(i, rng.below(i as u64 + 1) as usize);
            }
            for chunk in order.chunks(mb_size) {
                let gather = |src: &[f32], w: usize| -> Vec<f32> {
                    let mut rows = Vec::with_capacity(chunk.len() * w);
                    for &i in chunk {
                        rows.extend_from_slice(&src[i * w..(i + 1) * w]);
                    }
                    rows
                };
                let (obs, actions, mean) = (
                    gather(&r.obs, od),
                    gather(&r.actions, ad),
                    gather(&r.mean, ad),
                );
                let (log_prob, values) = (gather(&r.log_prob, 1), gather(&r.values, 1));
                let (advantages, rets) = (gather(adv, 1), gather(returns, 1));
                let batch = PpoBatch {
                    obs: &obs,
                    actions: &actions,
                    old_log_prob: &log_prob,
                    old_mean: &mean,
                    old_log_std: &old_log_std,
                    old_values: &values,
                    advantages: &advantages,
                    returns: &rets,
                };
                let (stats, mut g) = self.model.ppo_loss(&batch, &coefficients);
                if self.config.schedule == Schedule::Adaptive && stats.kl.is_finite() {
                    let kl_target = self.config.desired_kl;
                    if stats.kl > 2.0 * kl_target {
                        self.learning_rate = (self.learning_rate / 1.5).max(1e-5);
                    } else if stats.kl < 0.5 * kl_target && stats.kl > 0.0 {
                        self.learning_rate = (self.learning_rate * 1.5).min(1e-2);
                    }
                }
                clip_grad_norm(
                    &mut [&mut g.actor, &mut g.critic, &mut g.log_std],
                    self.config.max_grad_norm,
                );
                let lr = self.learning_rate;
                self.adam[0].step(&mut self.model.actor.params, &g.actor, lr);
                let critic_lr = self.critic_learning_rate.unwrap_or(lr);
                self.adam[1].step(&mut self.model.critic.params, &g.critic, critic_lr);
                self.adam[2].step(&mut self.model.log_std, &g.log_std, lr);
                sum.loss += stats.loss;
                sum.surrogate += stats.surrogate;
                sum.value += stats.value;
                sum.entropy += stats.entropy;
                sum.kl += stats.kl;
                sum.clip_fraction += stats.clip_fraction;
                updates += 1;
            }
        }
        let u = updates.max(1) as f32;
        LossStats {
            loss: sum.loss / u,
            surrogate: sum.surrogate / u,
            value: sum.value / u,
            entropy: sum.entropy / u,
            kl: sum.kl / u,
            clip_fraction: sum.clip_fraction / u,
        }
    }

    /// One PPO iteration: collect `steps_per_env` steps from every environment, then learn.
    pub fn iterate(&mut self, env: &mut dyn VecEnvironment) -> IterationStats {
        let mut rng = SplitMix64::new(self.rng_state);
        let mut finished = Vec::new();
        let clock = Instant::now();
        let (rollout, last_values) = self.collect(env, &mut rng, &mut finished);
        let collect_seconds = clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        let (adv, returns) = self.advantages(&rollout, &last_values);
        let loss = self.learn(&rollout, &adv, &returns, &mut rng);
        let learn_seconds = clock.elapsed().as_secs_f64();
        self.rng_state = rng.state();
        self.iteration += 1;
        self.samples += rollout.rewards.len() as u64;

        let episodes = finished.len();
        let mean_of = |f: &dyn Fn(&EpisodeStats) -> f32| {
            (episodes > 0).then(|| finished.iter().map(f).sum::<f32>() / episodes as f32)
        };
        IterationStats {
            iteration: self.iteration,
            samples: self.samples,
            mean_step_reward: rollout.rewards.iter().sum::<f32>() / rollout.rewards.len() as f32,
            episodes,
            mean_episode_reward: mean_of(&|e| e.reward),
            mean_episode_steps: mean_of(&|e| e.steps as f32),
            fall_rate: mean_of(&|e| if e.fell { 1.0 } else { 0.0 }),
            tracking_rmse: (episodes > 0).then(|| {
                core::array::from_fn(|k| {
                    finished.iter().map(|e| e.tracking_rmse[k]).sum::<f32>() / episodes as f32
                })
            }),
            loss,
            learning_rate: self.learning_rate,
            // Over the outputs in the distribution: an unused one keeps its initial spread.
            mean_noise_std: {
                let used = (0..self.model.act_dim()).filter(|i| self.model.used(*i));
                let (sum, n) = used.fold((0.0, 0), |(sum, n), i| {
                    (sum + libm::expf(self.model.log_std[i]), n + 1)
                });
                sum / n.max(1) as f32
            },
            collect_seconds,
            learn_seconds,
        }
    }
}
