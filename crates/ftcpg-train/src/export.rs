//! From training state to deployable weights: the actor with its observation normaliser.

use ftcpg_nn::{DenseLayer, EncoderWeights, LayerNormWeights, MlpWeights};

use ftcpg_learn::nn::encoder::Part;
use ftcpg_learn::nn::{Encoder, Mlp, Normalizer, normalizer};
use ftcpg_learn::ppo::Ppo;
use ftcpg_schema::FaultOutputs;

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

/// The deterministic policy (the Gaussian's mean) of a PPO run. The outputs that `outputs`
/// removes get zero weights and bias, so the network itself puts out exactly 0 there and
/// any controller that runs it acts as the run trained.
pub fn policy_weights(ppo: &Ppo, outputs: FaultOutputs) -> MlpWeights {
    let mut weights = mlp_weights(&ppo.model.actor, &ppo.normalizer);
    if !outputs.is_all()
        && let Some(last) = weights.layers.last_mut()
    {
        let inputs = last.inputs;
        for o in (0..last.outputs).filter(|o| !outputs.uses(*o)) {
            last.weight[o * inputs..(o + 1) * inputs].fill(0.0);
            last.bias[o] = 0.0;
        }
    }
    weights
}

/// The discriminator's encoder and the normaliser of its tokens as plain weights.
pub fn encoder_weights(encoder: &Encoder, norm: &Normalizer) -> EncoderWeights {
    let (input_mean, input_scale) = norm.affine();
    let dense = |w: Part, b: Part| {
        let bias = encoder.part(b).to_vec();
        DenseLayer {
            inputs: encoder.part(w).len() / bias.len(),
            outputs: bias.len(),
            weight: encoder.part(w).to_vec(),
            bias,
        }
    };
    let norm = |g: Part, b: Part| LayerNormWeights {
        gain: encoder.part(g).to_vec(),
        bias: encoder.part(b).to_vec(),
    };
    EncoderWeights {
        steps: encoder.shape.steps,
        heads: encoder.shape.heads,
        input_mean,
        input_scale,
        input_clip: normalizer::CLIP,
        embed: dense(Part::EmbedW, Part::EmbedB),
        position: encoder.part(Part::Position).to_vec(),
        query: dense(Part::QueryW, Part::QueryB),
        key: dense(Part::KeyW, Part::KeyB),
        value: dense(Part::ValueW, Part::ValueB),
        attention_out: dense(Part::OutW, Part::OutB),
        norm1: norm(Part::Norm1Gain, Part::Norm1Bias),
        feed_forward1: dense(Part::FeedForward1W, Part::FeedForward1B),
        feed_forward2: dense(Part::FeedForward2W, Part::FeedForward2B),
        norm2: norm(Part::Norm2Gain, Part::Norm2Bias),
        head: dense(Part::HeadW, Part::HeadB),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftcpg_learn::ppo::PpoConfig;
    use ftcpg_rand::SplitMix64;

    #[test]
    fn the_interpreter_runs_the_exported_policy_like_the_trainer() {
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
        let net = ftcpg_nn::Network::from_nnef(
            &ftcpg_nn::write_nnef(&policy_weights(&ppo, FaultOutputs::All)).unwrap(),
        )
        .unwrap();
        let mut worst: f32 = 0.0;
        for _ in 0..50 {
            let mut x: Vec<f32> = (0..73).map(|_| rng.range(-20.0, 20.0)).collect();
            let interpreted = net.run(&x).unwrap();
            ppo.normalizer.apply(&mut x);
            let trainer = ppo.model.mean(&x, 1);
            for (a, b) in trainer.iter().zip(&interpreted) {
                worst = worst.max((a - b).abs());
            }
        }
        assert!(worst < 1e-5, "trainer and interpreter differ by {worst}");
    }

    #[test]
    fn an_exported_ablation_puts_out_zero_where_its_part_was_removed() {
        let mut ppo = Ppo::new(PpoConfig::default(), 106, 24, 4);
        ppo.model.actor.params.iter_mut().for_each(|p| *p += 0.3);
        let weights = policy_weights(&ppo, FaultOutputs::NoResidual);
        let net = ftcpg_nn::Network::from_nnef(&ftcpg_nn::write_nnef(&weights).unwrap()).unwrap();
        let out = net.run(&[0.5; 106]).unwrap();
        assert!(out[..12].iter().all(|a| *a != 0.0), "{out:?}");
        assert!(out[12..].iter().all(|a| *a == 0.0), "{out:?}");
        let full = policy_weights(&ppo, FaultOutputs::All);
        let net = ftcpg_nn::Network::from_nnef(&ftcpg_nn::write_nnef(&full).unwrap()).unwrap();
        assert_eq!(net.run(&[0.5; 106]).unwrap()[..12], out[..12]);
    }

    #[test]
    fn the_interpreter_runs_the_exported_discriminator_like_the_trainer() {
        use ftcpg_learn::nn::{Encoder, EncoderShape};
        let shape = EncoderShape {
            steps: 10,
            features: 73,
            width: 32,
            heads: 4,
            feed_forward: 48,
            classes: 9,
        };
        let mut rng = SplitMix64::new(21);
        let mut encoder = Encoder::new(shape, &mut rng);
        encoder
            .params
            .iter_mut()
            .for_each(|p| *p += rng.range(-0.2, 0.2));
        let mut norm = Normalizer::new(73);
        let rows: Vec<f32> = (0..73 * 300)
            .map(|i| rng.range(-2.0, 2.0) * (1 + i % 5) as f32)
            .collect();
        norm.update(&rows);
        let weights = encoder_weights(&encoder, &norm);
        let bytes = ftcpg_nn::write_encoder_nnef(&weights).unwrap();
        let net = ftcpg_nn::Network::from_nnef(&bytes).unwrap();
        assert_eq!((net.input_dim(), net.output_dim()), (730, 9));
        let mut worst: f32 = 0.0;
        for _ in 0..20 {
            let window: Vec<f32> = (0..730).map(|_| rng.range(-8.0, 8.0)).collect();
            let interpreted = net.run(&window).unwrap();
            let reference = weights.forward(&window);
            let mut x = window.clone();
            norm.apply(&mut x);
            let trainer = encoder.forward(&x, 1, None);
            for ((a, b), c) in trainer.iter().zip(&interpreted).zip(&reference) {
                worst = worst.max((a - b).abs()).max((a - c).abs());
            }
        }
        assert!(
            worst < 1e-4,
            "trainer, reference and interpreter differ by {worst}"
        );
    }
}
