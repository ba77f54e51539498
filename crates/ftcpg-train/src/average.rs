//! Snapshot averaging: one policy from several checkpoints of a run, less tied to the noise of the iteration it stopped at.
//!
//! Each snapshot's networks read observations through that snapshot's normaliser. Averaging
//! their raw weights would mix layers that expect different input scales, so every first
//! layer is first re-expressed for the last snapshot's normaliser (exact up to the ±5σ clip),
//! then the weights, biases and log-stds are averaged uniformly. Everything else — config,
//! normaliser, optimiser state, iteration counters — is the last snapshot's.

use ftcpg_learn::nn::{Mlp, Normalizer};
use ftcpg_learn::ppo::Ppo;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AverageError {
    #[error("nothing to average: give at least one checkpoint")]
    Empty,
    #[error(
        "snapshot {index} has networks of another shape (actor {actor:?}, critic {critic:?}; the last snapshot's: {expected_actor:?}, {expected_critic:?}): only snapshots of one run can be averaged"
    )]
    Shape {
        index: usize,
        actor: Vec<usize>,
        critic: Vec<usize>,
        expected_actor: Vec<usize>,
        expected_critic: Vec<usize>,
    },
}

/// The uniform average of `snapshots`' policies and value functions, in the last one's frame.
pub fn average_snapshots(snapshots: &[Ppo]) -> Result<Ppo, AverageError> {
    let last = snapshots.last().ok_or(AverageError::Empty)?;
    for (index, s) in snapshots.iter().enumerate() {
        if s.model.actor.sizes != last.model.actor.sizes
            || s.model.critic.sizes != last.model.critic.sizes
            || s.normalizer.dim() != last.normalizer.dim()
        {
            return Err(AverageError::Shape {
                index,
                actor: s.model.actor.sizes.clone(),
                critic: s.model.critic.sizes.clone(),
                expected_actor: last.model.actor.sizes.clone(),
                expected_critic: last.model.critic.sizes.clone(),
            });
        }
    }
    let n = snapshots.len() as f32;
    let mean_of = |parts: Vec<Vec<f32>>| -> Vec<f32> {
        let mut sum = vec![0.0f32; parts[0].len()];
        for p in &parts {
            sum.iter_mut().zip(p).for_each(|(s, v)| *s += v);
        }
        sum.into_iter().map(|s| s / n).collect()
    };
    let mut out = last.clone();
    out.model.actor.params = mean_of(
        snapshots
            .iter()
            .map(|s| reexpress(&s.model.actor, &s.normalizer, &last.normalizer))
            .collect(),
    );
    out.model.critic.params = mean_of(
        snapshots
            .iter()
            .map(|s| reexpress(&s.model.critic, &s.normalizer, &last.normalizer))
            .collect(),
    );
    out.model.log_std = mean_of(snapshots.iter().map(|s| s.model.log_std.clone()).collect());
    Ok(out)
}

/// `mlp`'s parameters for inputs normalised by `to` instead of `from`: the same function of
/// the raw observation wherever neither normaliser clips.
fn reexpress(mlp: &Mlp, from: &Normalizer, to: &Normalizer) -> Vec<f32> {
    let (from_mean, from_scale) = from.affine();
    let (to_mean, to_scale) = to.affine();
    let (w, b, inputs, outputs) = mlp.layer(0);
    let mut params = mlp.params.clone();
    // x_from = (x − m_from)·r_from with x = x_to / r_to + m_to, so
    // x_from = x_to · (r_from / r_to) + (m_to − m_from)·r_from.
    for o in 0..outputs {
        let row = &mut params[w + o * inputs..w + (o + 1) * inputs];
        let mut shift = 0.0f64;
        for (j, weight) in row.iter_mut().enumerate() {
            shift += *weight as f64 * ((to_mean[j] - from_mean[j]) * from_scale[j]) as f64;
            *weight *= from_scale[j] / to_scale[j];
        }
        params[b + o] += shift as f32;
    }
    params
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftcpg_learn::ppo::PpoConfig;
    use ftcpg_rand::SplitMix64;

    fn snapshot(seed: u64, offset: f32, spread: f32) -> Ppo {
        let mut ppo = Ppo::new(
            PpoConfig {
                hidden: vec![16, 8],
                ..PpoConfig::default()
            },
            6,
            3,
            seed,
        );
        let mut rng = SplitMix64::new(seed);
        let rows: Vec<f32> = (0..6 * 400)
            .map(|_| offset + spread * rng.range(-1.0, 1.0))
            .collect();
        ppo.normalizer.update(&rows);
        ppo.model
            .actor
            .params
            .iter_mut()
            .for_each(|p| *p += rng.range(-0.3, 0.3));
        ppo
    }

    fn act(ppo: &Ppo, raw: &[f32]) -> Vec<f32> {
        let mut x = raw.to_vec();
        ppo.normalizer.apply(&mut x);
        ppo.model.mean(&x, 1)
    }

    #[test]
    fn a_snapshot_averaged_with_itself_acts_as_before() {
        let a = snapshot(3, 0.5, 2.0);
        let avg = average_snapshots(&[a.clone(), a.clone(), a.clone()]).unwrap();
        let raw = [0.3, -1.0, 1.2, 0.0, 2.0, -0.7];
        for (x, y) in act(&a, &raw).iter().zip(act(&avg, &raw)) {
            assert!((x - y).abs() < 1e-5, "{x} vs {y}");
        }
    }

    #[test]
    fn a_snapshot_moved_to_another_normaliser_computes_the_same_function() {
        let a = snapshot(5, 0.5, 2.0);
        let b = snapshot(6, -1.0, 4.0);
        let mut moved = a.clone();
        moved.model.actor.params = reexpress(&a.model.actor, &a.normalizer, &b.normalizer);
        moved.normalizer = b.normalizer.clone();
        // Inside both normalisers' clip range (|x − m| < 5σ for each).
        let raw = [0.1, -0.9, 1.1, 0.4, 1.5, -0.6];
        for (x, y) in act(&a, &raw).iter().zip(act(&moved, &raw)) {
            assert!((x - y).abs() < 1e-4, "{x} vs {y}");
        }
        // The averaged policy of a and that same function in b's frame is a itself.
        let avg = average_snapshots(&[a.clone(), moved]).unwrap();
        for (x, y) in act(&a, &raw).iter().zip(act(&avg, &raw)) {
            assert!((x - y).abs() < 1e-4, "{x} vs {y}");
        }
    }

    #[test]
    fn the_average_lies_between_its_snapshots_and_keeps_the_last_ones_counters() {
        let a = snapshot(7, 0.0, 1.0);
        let mut b = a.clone();
        b.model.actor.params.iter_mut().for_each(|p| *p += 1.0);
        b.model.log_std.iter_mut().for_each(|p| *p -= 1.0);
        b.iteration = 42;
        let avg = average_snapshots(&[a.clone(), b.clone()]).unwrap();
        for ((x, y), z) in a
            .model
            .actor
            .params
            .iter()
            .zip(&b.model.actor.params)
            .zip(&avg.model.actor.params)
        {
            assert!((z - (x + y) / 2.0).abs() < 1e-5);
        }
        assert!((avg.model.log_std[0] - (a.model.log_std[0] - 0.5)).abs() < 1e-6);
        assert_eq!(avg.iteration, 42);
        assert_eq!(avg.normalizer, b.normalizer);
    }

    #[test]
    fn snapshots_of_other_runs_are_refused_by_shape() {
        let a = snapshot(1, 0.0, 1.0);
        let other = Ppo::new(
            PpoConfig {
                hidden: vec![32],
                ..PpoConfig::default()
            },
            6,
            3,
            2,
        );
        assert_eq!(average_snapshots(&[]).unwrap_err(), AverageError::Empty);
        let err = average_snapshots(&[other, a]).unwrap_err();
        assert!(matches!(err, AverageError::Shape { index: 0, .. }), "{err}");
    }
}
