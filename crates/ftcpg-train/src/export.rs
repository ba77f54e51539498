//! From training state to deployable weights: the actor with its observation normaliser.

use ftcpg_nn::{DenseLayer, MlpWeights};

use crate::nn::{Mlp, Normalizer, normalizer};
use crate::ppo::Ppo;

/// An MLP and the normaliser in front of it as plain weights.
pub fn mlp_weights(mlp: &Mlp, norm: &Normalizer) -> MlpWeights {
    let (input_mean, input_scale) = norm.affine();
    let layers = (0..mlp.num_layers())
        .map(|l| {
            let (w, b, inputs, outputs) = mlp.layer(l);
            DenseLayer {
                inputs,
                outputs,
                weight: mlp.params[w..b].to_vec(),
                bias: mlp.params[b..b + outputs].to_vec(),
            }
        })
        .collect();
    MlpWeights {
        input_mean,
        input_scale,
        input_clip: normalizer::CLIP,
        layers,
    }
}

/// The deterministic policy (the Gaussian's mean) of a PPO run.
pub fn policy_weights(ppo: &Ppo) -> MlpWeights {
    mlp_weights(&ppo.model.actor, &ppo.normalizer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ppo::PpoConfig;
    use ftcpg_sim::SplitMix64;

    #[test]
    fn tract_runs_the_exported_policy_like_the_trainer() {
        let mut ppo = Ppo::new(
            PpoConfig {
                hidden: vec![64, 32],
                ..PpoConfig::default()
            },
            73,
            12,
            4,
        );
        let mut rng = SplitMix64::new(8);
        // Give the normaliser real statistics and the actor non-trivial output weights.
        let rows: Vec<f32> = (0..73 * 500)
            .map(|i| rng.range(-3.0, 3.0) * (1 + i % 7) as f32)
            .collect();
        ppo.normalizer.update(&rows);
        ppo.model.actor.params.iter_mut().for_each(|p| *p *= 5.0);
        let net =
            ftcpg_nn::Network::from_nnef(&ftcpg_nn::write_nnef(&policy_weights(&ppo)).unwrap())
                .unwrap();
        let mut worst: f32 = 0.0;
        for _ in 0..50 {
            let mut x: Vec<f32> = (0..73).map(|_| rng.range(-20.0, 20.0)).collect();
            let tract = net.run(&x).unwrap();
            ppo.normalizer.apply(&mut x);
            let trainer = ppo.model.mean(&x, 1);
            for (a, b) in trainer.iter().zip(&tract) {
                worst = worst.max((a - b).abs());
            }
        }
        assert!(worst < 1e-5, "trainer and tract differ by {worst}");
    }
}
