//! The exported NNEF graph, run by our interpreter, computes what the weights say, and bad
//! bytes are errors.

use crate::common;

use common::values;
use ftcpg_nn::{DenseLayer, MlpWeights, Network, write_nnef};

pub fn random_weights(sizes: &[usize], seed: u32) -> MlpWeights {
    let layers = sizes
        .windows(2)
        .enumerate()
        .map(|(i, w)| DenseLayer {
            inputs: w[0],
            outputs: w[1],
            weight: values(w[0] * w[1], seed + i as u32, 1.0 / (w[0] as f32).sqrt()),
            bias: values(w[1], seed + 100 + i as u32, 0.1),
        })
        .collect();
    MlpWeights {
        input_mean: values(sizes[0], seed + 7, 0.5),
        input_scale: values(sizes[0], seed + 8, 1.0)
            .iter()
            .map(|v| 0.5 + v.abs())
            .collect(),
        input_clip: 5.0,
        layers,
    }
}

#[test]
fn the_interpreter_runs_the_exported_network_like_the_reference() {
    for sizes in [vec![73, 64, 32, 12], vec![106, 48, 24], vec![5, 3]] {
        let weights = random_weights(&sizes, 3);
        let net = Network::from_nnef(&write_nnef(&weights).unwrap()).unwrap();
        assert_eq!(
            (net.input_dim(), net.output_dim()),
            (sizes[0], *sizes.last().unwrap())
        );
        for k in 0..20 {
            // Inputs large enough that some hit the ±5 normalisation clip.
            let x = values(sizes[0], 1000 + k, 8.0);
            let (ours, run) = (weights.forward(&x), net.run(&x).unwrap());
            for (a, b) in ours.iter().zip(&run) {
                assert!((a - b).abs() < 1e-5, "{a} vs {b}");
            }
        }
    }
}

#[test]
fn corrupt_or_mismatched_models_are_errors() {
    let bytes = write_nnef(&random_weights(&[8, 4, 2], 1)).unwrap();
    // The last 1024 bytes are the tar end-of-archive blocks; cut into the entries instead.
    for cut in [0, 10, 600, bytes.len() / 2, bytes.len() - 1100] {
        assert!(
            Network::from_nnef(&bytes[..cut]).is_err(),
            "truncated at {cut} loaded"
        );
    }
    assert!(Network::from_nnef(b"not a model at all").is_err());
    let net = Network::from_nnef(&bytes).unwrap();
    assert!(
        net.run(&[0.0; 3])
            .unwrap_err()
            .to_string()
            .contains("takes 8 inputs")
    );
    let mut bad = random_weights(&[8, 4, 2], 1);
    bad.layers[1].inputs = 5;
    assert!(write_nnef(&bad).is_err());
}

#[cfg(feature = "onnx")]
#[test]
fn onnx_export_runs_in_tract_onnx_like_the_reference() {
    let weights = random_weights(&[73, 32, 12], 9);
    let bytes = ftcpg_nn::write_onnx(&weights).unwrap();
    let x: Vec<f32> = (0..3).flat_map(|k| values(73, 50 + k, 8.0)).collect();
    let got = common::run_onnx(&bytes, 3, 73, &x);
    for k in 0..3 {
        let expected = weights.forward(&x[k * 73..(k + 1) * 73]);
        for (a, b) in expected.iter().zip(&got[k * 12..(k + 1) * 12]) {
            assert!((a - b).abs() < 1e-5, "{a} vs {b}");
        }
    }
}

#[test]
fn gzipped_archives_load_like_plain_ones() {
    use std::io::Write;
    let weights = random_weights(&[6, 4, 2], 5);
    let plain = write_nnef(&weights).unwrap();
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(&plain).unwrap();
    let gz = gz.finish().unwrap();
    let x = values(6, 77, 2.0);
    let (a, b) = (
        Network::from_nnef(&plain).unwrap(),
        Network::from_nnef(&gz).unwrap(),
    );
    assert_eq!(a.run(&x).unwrap(), b.run(&x).unwrap());
    assert!(Network::from_nnef(&gz[..gz.len() / 2]).is_err());
}
