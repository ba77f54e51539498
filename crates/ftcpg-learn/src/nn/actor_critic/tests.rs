//! Tests of `ActorCritic`: PPO gradients against central differences, the Gaussian, removed outputs.

use super::*;

struct Data {
    obs: Vec<f32>,
    actions: Vec<f32>,
    old_log_prob: Vec<f32>,
    old_mean: Vec<f32>,
    old_log_std: Vec<f32>,
    old_values: Vec<f32>,
    advantages: Vec<f32>,
    returns: Vec<f32>,
}

impl Data {
    fn batch(&self) -> PpoBatch<'_> {
        PpoBatch {
            obs: &self.obs,
            actions: &self.actions,
            old_log_prob: &self.old_log_prob,
            old_mean: &self.old_mean,
            old_log_std: &self.old_log_std,
            old_values: &self.old_values,
            advantages: &self.advantages,
            returns: &self.returns,
        }
    }
}

/// Data whose old policy is a perturbed copy of `model`, so ratios are near 1 and a few
/// samples fall on either side of the clip range.
fn data(model: &ActorCritic, n: usize, rng: &mut SplitMix64) -> Data {
    let od = model.obs_dim();
    let obs: Vec<f32> = (0..n * od).map(|_| rng.range(-1.5, 1.5)).collect();
    let mut old = model.clone();
    old.actor
        .params
        .iter_mut()
        .for_each(|p| *p += rng.range(-0.05, 0.05));
    old.log_std
        .iter_mut()
        .for_each(|s| *s += rng.range(-0.1, 0.1));
    let old_mean = old.mean(&obs, n);
    let actions: Vec<f32> = old_mean.iter().map(|m| m + rng.range(-0.8, 0.8)).collect();
    let old_values: Vec<f32> = model
        .value(&obs, n)
        .iter()
        .map(|v| v + rng.range(-0.3, 0.3))
        .collect();
    Data {
        old_log_prob: old.log_prob(&old_mean, &actions),
        old_mean,
        old_log_std: old.log_std.clone(),
        returns: (0..n).map(|_| rng.range(-1.0, 1.0)).collect(),
        advantages: (0..n).map(|_| rng.range(-1.0, 1.0)).collect(),
        obs,
        actions,
        old_values,
    }
}

#[test]
fn ppo_gradients_match_central_differences() {
    let mut rng = SplitMix64::new(5);
    let mut model = ActorCritic::new(4, 3, &[6, 5], 0.7, &mut rng);
    // A larger last layer than the near-zero default, so the actor's gradients are not tiny.
    model.actor.params.iter_mut().for_each(|p| *p *= 3.0);
    let d = data(&model, 16, &mut rng);
    let c = LossCoefficients {
        clip: 0.2,
        value: 1.0,
        entropy: 0.01,
        clipped_value_loss: true,
    };
    let (_, g) = model.ppo_loss(&d.batch(), &c);
    let loss = |m: &ActorCritic| m.ppo_loss(&d.batch(), &c).0.loss as f64;
    let h = 1e-3f32;
    // Central differences of every parameter, group by group.
    let numeric = |get: &dyn Fn(&mut ActorCritic) -> &mut Vec<f32>| -> Vec<f64> {
        let len = get(&mut model.clone()).len();
        (0..len)
            .map(|i| {
                let (mut up, mut down) = (model.clone(), model.clone());
                get(&mut up)[i] += h;
                get(&mut down)[i] -= h;
                (loss(&up) - loss(&down)) / (2.0 * h as f64)
            })
            .collect()
    };
    for (name, num, analytic) in [
        ("actor", numeric(&|m| &mut m.actor.params), &g.actor),
        ("critic", numeric(&|m| &mut m.critic.params), &g.critic),
        ("log_std", numeric(&|m| &mut m.log_std), &g.log_std),
    ] {
        // f32 rounding makes single small entries noisy: compare whole vectors.
        let diff: f64 = num
            .iter()
            .zip(analytic)
            .map(|(n, a)| (n - *a as f64).powi(2))
            .sum::<f64>()
            .sqrt();
        let norm: f64 = analytic
            .iter()
            .map(|a| (*a as f64).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(norm > 1e-4, "{name}: gradient vanished");
        assert!(
            diff / norm < 1e-2,
            "{name}: relative gradient error {}",
            diff / norm
        );
    }
}

#[test]
fn log_prob_is_a_normalised_gaussian() {
    let mut rng = SplitMix64::new(1);
    let model = ActorCritic::new(2, 1, &[4], 0.5, &mut rng);
    // ∫ exp(log π) da over a fine grid ≈ 1.
    let mean = [0.3];
    let total: f32 = (-4000..4000)
        .map(|i| {
            let a = [0.3 + i as f32 * 1e-3];
            libm::expf(model.log_prob(&mean, &a)[0]) * 1e-3
        })
        .sum();
    assert!((total - 1.0).abs() < 1e-3, "{total}");
}

#[test]
fn unused_outputs_are_left_out_of_the_distribution_and_get_no_gradient() {
    let mut rng = SplitMix64::new(9);
    let mut model = ActorCritic::new(4, 3, &[6], 0.7, &mut rng);
    model.actor.params.iter_mut().for_each(|p| *p *= 3.0);
    let d = data(&model, 16, &mut rng);
    let full_entropy = model.entropy();
    model.set_unused(vec![false, true, false]);
    let c = LossCoefficients {
        clip: 0.2,
        value: 1.0,
        entropy: 0.01,
        clipped_value_loss: true,
    };
    // The old log-probabilities of the data over the used outputs only.
    let mut old = model.clone();
    old.log_std.clone_from(&d.old_log_std);
    let old_log_prob = old.log_prob(&d.old_mean, &d.actions);
    let batch = PpoBatch {
        old_log_prob: &old_log_prob,
        ..d.batch()
    };
    let (stats, g) = model.ppo_loss(&batch, &c);
    assert_eq!(g.log_std[1], 0.0);
    // The last layer's weights and bias of output 1 get nothing; those of 0 and 2 do.
    let (w, b, fan_in, _) = model.actor.layer(model.actor.num_layers() - 1);
    let row = |o: usize| &g.actor[w + o * fan_in..w + (o + 1) * fan_in];
    assert!(row(1).iter().all(|x| *x == 0.0) && g.actor[b + 1] == 0.0);
    assert!(row(0).iter().any(|x| *x != 0.0) && row(2).iter().any(|x| *x != 0.0));
    assert!(g.log_std[0] != 0.0 && g.log_std[2] != 0.0);
    let one_dim = model.log_std[1] + 0.5 * (LOG_2PI + 1.0);
    assert!((model.entropy() - (full_entropy - one_dim)).abs() < 1e-5);
    // Neither the unused output's actions nor its spread change the loss.
    let mut actions = d.actions.clone();
    actions
        .iter_mut()
        .skip(1)
        .step_by(3)
        .for_each(|a| *a += 5.0);
    let mut wider = model.clone();
    wider.log_std[1] += 1.0;
    for (m, a) in [(&model, &actions), (&wider, &d.actions)] {
        let moved = PpoBatch {
            actions: a,
            ..batch
        };
        assert_eq!(
            m.log_prob(&d.old_mean, a),
            model.log_prob(&d.old_mean, &d.actions)
        );
        assert_eq!(m.ppo_loss(&moved, &c).0.surrogate, stats.surrogate);
        assert_eq!(m.ppo_loss(&moved, &c).0.kl, stats.kl);
    }
}
