//! The PPO model: a Gaussian policy (MLP mean, learned state-independent log-std) and a value
//! MLP, with the clipped-surrogate loss and its analytic gradients.

use serde::{Deserialize, Serialize};

use super::mlp::{Mlp, MlpCache};
use ftcpg_rand::SplitMix64;

const LOG_2PI: f32 = 1.837_877_1;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActorCritic {
    pub actor: Mlp,
    pub critic: Mlp,
    pub log_std: Vec<f32>,
    /// Outputs that act on nothing (a removed part of the action): left out of the
    /// distribution's log-probability, entropy and KL, so they get no gradient. Empty: every
    /// output is used. Not in checkpoints: the run sets it at every start and resume.
    #[serde(skip)]
    unused: Vec<bool>,
}

/// One minibatch of PPO data (observations already normalised).
#[derive(Clone, Copy, Debug)]
pub struct PpoBatch<'a> {
    pub obs: &'a [f32],
    pub actions: &'a [f32],
    pub old_log_prob: &'a [f32],
    pub old_mean: &'a [f32],
    /// The policy's log-std when the data was collected.
    pub old_log_std: &'a [f32],
    pub old_values: &'a [f32],
    pub advantages: &'a [f32],
    pub returns: &'a [f32],
}

/// The loss coefficients of rsl_rl's PPO.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LossCoefficients {
    pub clip: f32,
    pub value: f32,
    pub entropy: f32,
    pub clipped_value_loss: bool,
}

/// Gradients of the PPO loss, shaped like the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Gradients {
    pub actor: Vec<f32>,
    pub critic: Vec<f32>,
    pub log_std: Vec<f32>,
}

pub use ftcpg_schema::LossStats;

impl ActorCritic {
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        hidden: &[usize],
        init_std: f32,
        rng: &mut SplitMix64,
    ) -> Self {
        let sizes = |out: usize| [&[obs_dim][..], hidden, &[out]].concat();
        Self {
            actor: Mlp::new(&sizes(act_dim), 0.01, rng),
            critic: Mlp::new(&sizes(1), 1.0, rng),
            log_std: vec![libm::logf(init_std); act_dim],
            unused: Vec::new(),
        }
    }

    /// Which outputs act on nothing: one flag per output, or none at all (every one used).
    pub fn set_unused(&mut self, unused: Vec<bool>) {
        assert!(
            unused.is_empty() || unused.len() == self.act_dim(),
            "{} unused flags for {} outputs",
            unused.len(),
            self.act_dim()
        );
        self.unused = unused;
    }

    /// Whether output `i` is part of the distribution.
    pub fn used(&self, i: usize) -> bool {
        !self.unused.get(i).copied().unwrap_or(false)
    }

    pub fn act_dim(&self) -> usize {
        self.log_std.len()
    }

    pub fn obs_dim(&self) -> usize {
        self.actor.input_dim()
    }

    pub fn mean(&self, obs: &[f32], batch: usize) -> Vec<f32> {
        self.actor.forward(obs, batch, None)
    }

    pub fn value(&self, obs: &[f32], batch: usize) -> Vec<f32> {
        self.critic.forward(obs, batch, None)
    }

    /// log π(a | mean, σ) of each row.
    pub fn log_prob(&self, mean: &[f32], actions: &[f32]) -> Vec<f32> {
        let d = self.act_dim();
        let used: Vec<usize> = (0..d).filter(|i| self.used(*i)).collect();
        let base: f32 =
            -used.iter().map(|i| self.log_std[*i]).sum::<f32>() - 0.5 * used.len() as f32 * LOG_2PI;
        let inv_std: Vec<f32> = self.log_std.iter().map(|s| libm::expf(-s)).collect();
        mean.chunks_exact(d)
            .zip(actions.chunks_exact(d))
            .map(|(m, a)| {
                let q: f32 = used
                    .iter()
                    .map(|&i| {
                        let z = (a[i] - m[i]) * inv_std[i];
                        z * z
                    })
                    .sum();
                base - 0.5 * q
            })
            .collect()
    }

    pub fn entropy(&self) -> f32 {
        (0..self.act_dim())
            .filter(|i| self.used(*i))
            .map(|i| self.log_std[i] + 0.5 * (LOG_2PI + 1.0))
            .sum()
    }

    /// The PPO loss on one minibatch and its gradient with respect to every parameter.
    pub fn ppo_loss(&self, b: &PpoBatch, c: &LossCoefficients) -> (LossStats, Gradients) {
        // Actor and critic share no parameters, so their passes run side by side: a learning
        // minibatch's products are too small for `gemm` to keep both cores busy on one network.
        let ((mut stats, actor, log_std), (value, critic)) =
            rayon::join(|| self.policy_loss(b, c), || self.value_loss(b, c));
        stats.value = value;
        stats.loss = stats.surrogate + c.value * stats.value - c.entropy * stats.entropy;
        let grads = Gradients {
            actor,
            critic,
            log_std,
        };
        (stats, grads)
    }

    /// The clipped surrogate, entropy and KL terms, and the actor's and log-std's gradients.
    fn policy_loss(&self, b: &PpoBatch, c: &LossCoefficients) -> (LossStats, Vec<f32>, Vec<f32>) {
        let d = self.act_dim();
        let n = b.returns.len();
        let nf = n as f32;
        let mut cache = MlpCache::default();
        let mean = self.actor.forward(b.obs, n, Some(&mut cache));
        let log_prob = self.log_prob(&mean, b.actions);
        let inv_var: Vec<f32> = self.log_std.iter().map(|s| libm::expf(-2.0 * s)).collect();
        let old_var: Vec<f32> = b.old_log_std.iter().map(|s| libm::expf(2.0 * s)).collect();
        let used: Vec<usize> = (0..d).filter(|i| self.used(*i)).collect();

        let mut stats = LossStats {
            entropy: self.entropy(),
            ..LossStats::default()
        };
        let mut d_mean = vec![0.0; n * d];
        let mut d_log_std = vec![0.0; d];
        for k in 0..n {
            let ratio = libm::expf(log_prob[k] - b.old_log_prob[k]);
            let adv = b.advantages[k];
            let clipped = ratio.clamp(1.0 - c.clip, 1.0 + c.clip);
            let (unclipped_loss, clipped_loss) = (-adv * ratio, -adv * clipped);
            stats.surrogate += unclipped_loss.max(clipped_loss) / nf;
            if clipped != ratio {
                stats.clip_fraction += 1.0 / nf;
            }
            // The max picks the unclipped term, or the clipped one whose slope is 0 when the
            // ratio is outside the clip range and the same as unclipped inside it.
            let d_logp = if unclipped_loss >= clipped_loss || clipped == ratio {
                -adv * ratio / nf
            } else {
                0.0
            };
            for &i in &used {
                let diff = b.actions[k * d + i] - mean[k * d + i];
                d_mean[k * d + i] = d_logp * diff * inv_var[i];
                d_log_std[i] += d_logp * (diff * diff * inv_var[i] - 1.0);
            }

            // KL(old ‖ new) of diagonal Gaussians.
            let mut kl = 0.0;
            for &i in &used {
                let (s_old, s_new) = (b.old_log_std[i], self.log_std[i]);
                let dm = b.old_mean[k * d + i] - mean[k * d + i];
                kl += s_new - s_old + (old_var[i] + dm * dm) * 0.5 * inv_var[i] - 0.5;
            }
            stats.kl += kl / nf;
        }
        for &i in &used {
            d_log_std[i] -= c.entropy;
        }
        let mut grad = vec![0.0; self.actor.params.len()];
        self.actor.backward(&cache, &d_mean, &mut grad);
        (stats, grad, d_log_std)
    }

    /// The (optionally clipped) value loss and the critic's gradient.
    fn value_loss(&self, b: &PpoBatch, c: &LossCoefficients) -> (f32, Vec<f32>) {
        let n = b.returns.len();
        let nf = n as f32;
        let mut cache = MlpCache::default();
        let values = self.critic.forward(b.obs, n, Some(&mut cache));
        let mut loss = 0.0;
        let mut d_value = vec![0.0; n];
        for k in 0..n {
            let (v, v_old, ret) = (values[k], b.old_values[k], b.returns[k]);
            let plain = (v - ret) * (v - ret);
            let dv = if c.clipped_value_loss {
                let v_clip = v_old + (v - v_old).clamp(-c.clip, c.clip);
                let clipped_sq = (v_clip - ret) * (v_clip - ret);
                loss += plain.max(clipped_sq) / nf;
                if plain >= clipped_sq {
                    2.0 * (v - ret)
                } else if (v - v_old).abs() < c.clip {
                    2.0 * (v_clip - ret)
                } else {
                    0.0
                }
            } else {
                loss += plain / nf;
                2.0 * (v - ret)
            };
            d_value[k] = c.value * dv / nf;
        }
        let mut grad = vec![0.0; self.critic.params.len()];
        self.critic.backward(&cache, &d_value, &mut grad);
        (loss, grad)
    }
}

#[cfg(test)]
mod tests;
