//! One forward pass of each shipped model kind: our interpreter against tract in the same run.
//!
//! `cargo bench -p ftcpg-nn --bench forward` prints µs per forward and the ratio ours / tract
//! (below 1 is faster); a further argument keeps only the models whose name contains it. tract is the speed reference, not what the project runs: its kernels
//! differ per CPU, ours give the same bits natively and in wasm.

use std::hint::black_box;
use std::time::Instant;

use ftcpg_nn::Network;
use tract_nnef::prelude::*;

const MODELS: [&str; 3] = ["healthy", "fault_HR", "discriminator_HR"];

/// Median µs per call of `f` over `rounds` rounds of `calls` calls.
fn median_micros(rounds: usize, calls: usize, mut f: impl FnMut()) -> f64 {
    let mut per_call: Vec<f64> = (0..rounds)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..calls {
                f();
            }
            start.elapsed().as_secs_f64() * 1e6 / calls as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[rounds / 2]
}

fn main() {
    println!(
        "{:<18} {:>10} {:>10} {:>12}",
        "model", "ours µs", "tract µs", "ours/tract"
    );
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    for name in MODELS
        .iter()
        .filter(|m| filter.iter().all(|f| m.contains(f.as_str())))
    {
        let path = format!(
            "{}/../../models/{name}/policy.nnef.tar",
            env!("CARGO_MANIFEST_DIR")
        );
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let ours = Network::from_nnef(&bytes).expect("shipped models load");
        let n = ours.input_dim();
        let x: Vec<f32> = (0..n).map(|i| ((i * 37 % 11) as f32 - 5.0) * 0.2).collect();
        let plan = tract_nnef::nnef()
            .model_for_read(&mut &bytes[..])
            .and_then(|m| m.into_optimized())
            .and_then(|m| m.into_runnable())
            .expect("tract loads the shipped models");
        let input = Tensor::from_shape(&[1, n], &x).expect("[1, n] input");
        let calls = if n > 100 { 200 } else { 2000 };
        let theirs = median_micros(15, calls, || {
            black_box(plan.run(tvec!(input.clone().into_tvalue())).expect("runs"));
        });
        let mine = median_micros(15, calls, || {
            black_box(ours.run(black_box(&x)).expect("runs"));
        });
        println!(
            "{name:<18} {mine:>10.1} {theirs:>10.1} {:>12.2}",
            mine / theirs
        );
    }
}
