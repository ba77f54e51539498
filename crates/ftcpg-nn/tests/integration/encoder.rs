//! The exported discriminator graphs (NNEF for tract, ONNX for other runtimes) compute what the
//! encoder's weights say, and inconsistent weights are refused.

use crate::common;

use common::values;
use ftcpg_nn::{DenseLayer, EncoderWeights, LayerNormWeights, Network, write_encoder_nnef};

fn dense(inputs: usize, outputs: usize, seed: u32) -> DenseLayer {
    DenseLayer {
        inputs,
        outputs,
        weight: values(inputs * outputs, seed, 1.5 / (inputs as f32).sqrt()),
        bias: values(outputs, seed + 1, 0.2),
    }
}

fn norm(d: usize, seed: u32) -> LayerNormWeights {
    LayerNormWeights {
        gain: values(d, seed, 0.5).iter().map(|v| 1.0 + v).collect(),
        bias: values(d, seed + 1, 0.3),
    }
}

/// An encoder the size of the shipped discriminator's input, with random weights.
fn random_encoder(seed: u32) -> EncoderWeights {
    let (t, f, d, ff, c) = (10, 73, 16, 24, 9);
    EncoderWeights {
        steps: t,
        heads: 4,
        input_mean: values(f, seed, 0.5),
        input_scale: values(f, seed + 1, 1.0)
            .iter()
            .map(|v| 0.5 + v.abs())
            .collect(),
        input_clip: 5.0,
        embed: dense(f, d, seed + 10),
        position: values(t * d, seed + 20, 0.3),
        query: dense(d, d, seed + 30),
        key: dense(d, d, seed + 40),
        value: dense(d, d, seed + 50),
        attention_out: dense(d, d, seed + 60),
        norm1: norm(d, seed + 70),
        feed_forward1: dense(d, ff, seed + 80),
        feed_forward2: dense(ff, d, seed + 90),
        norm2: norm(d, seed + 100),
        head: dense(d, c, seed + 110),
    }
}

#[test]
fn the_interpreter_runs_the_exported_encoder_like_the_reference() {
    let weights = random_encoder(3);
    let net = Network::from_nnef(&write_encoder_nnef(&weights).unwrap()).unwrap();
    assert_eq!((net.input_dim(), net.output_dim()), (730, 9));
    for k in 0..5 {
        let x = values(730, 200 + k, 6.0);
        let expected = weights.forward(&x);
        let got = net.run(&x).unwrap();
        for (a, b) in expected.iter().zip(&got) {
            assert!((a - b).abs() < 1e-4, "{a} vs {b}");
        }
    }
}

#[test]
fn inconsistent_encoders_are_refused() {
    let mut bad = random_encoder(4);
    bad.heads = 5;
    assert!(
        write_encoder_nnef(&bad)
            .unwrap_err()
            .to_string()
            .contains("heads")
    );
    let mut bad = random_encoder(4);
    bad.position.pop();
    assert!(write_encoder_nnef(&bad).is_err());
    let mut bad = random_encoder(4);
    bad.value.weight[3] = f32::NAN;
    assert!(
        write_encoder_nnef(&bad)
            .unwrap_err()
            .to_string()
            .contains("NaN")
    );
}

#[cfg(feature = "onnx")]
#[test]
fn onnx_export_of_the_encoder_runs_in_tract_onnx_like_the_reference() {
    let weights = random_encoder(5);
    let bytes = ftcpg_nn::write_encoder_onnx(&weights).unwrap();
    let x: Vec<f32> = (0..2).flat_map(|k| values(730, 300 + k, 6.0)).collect();
    let got = common::run_onnx(&bytes, 2, 730, &x);
    for k in 0..2 {
        let expected = weights.forward(&x[k * 730..(k + 1) * 730]);
        for (a, b) in expected.iter().zip(&got[k * 9..(k + 1) * 9]) {
            assert!((a - b).abs() < 1e-4, "{a} vs {b}");
        }
    }
}
