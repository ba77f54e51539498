//! A multilayer perceptron (linear → ELU → … → linear) with flat parameters and an analytic
//! backward pass.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::matmul::{MatRef, matmul};
use ftcpg_rand::SplitMix64;

/// Layer sizes and all weights and biases in one vector: for each layer, W [out × in]
/// (row-major, the NNEF/ONNX `linear` layout) then b [out].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    pub sizes: Vec<usize>,
    pub params: Vec<f32>,
}

/// Activations kept by [`Mlp::forward`] for [`Mlp::backward`].
#[derive(Clone, Debug, Default)]
pub struct MlpCache {
    batch: usize,
    /// Input of each layer (the network input, then each hidden activation).
    inputs: Vec<Vec<f32>>,
}

/// Values per task when a layer's elementwise work is split across the cores.
const CHUNK: usize = 4096;
/// Layers smaller than this stay on one thread: the 256-robot forward of a rollout step
/// (65 536 values) measured no faster split, a 1 536-row learning minibatch did.
const SPLIT_AT: usize = 1 << 17;

/// `f(chunk, offset of its first value)` over `values` in chunks of `chunk`, on every core when
/// `split`, else once over all of them on this thread.
fn for_each_chunk(
    values: &mut [f32],
    chunk: usize,
    split: bool,
    f: impl Fn(&mut [f32], usize) + Sync,
) {
    if split {
        values
            .par_chunks_mut(chunk)
            .enumerate()
            .for_each(|(i, c)| f(c, i * chunk));
    } else {
        f(values, 0);
    }
}

/// ELU over a layer's outputs, split across the cores for a learning minibatch: elementwise
/// work gives the same bits however it is split.
fn elu_in_place(y: &mut [f32]) {
    for_each_chunk(y, CHUNK, y.len() >= SPLIT_AT, |c, _| {
        ftcpg_nn::elu_in_place(c)
    });
}

/// ∂/∂z of the ELU given its output y = ELU(z): 1 where y > 0, else y + 1. A select, not a
/// branch (random signs mispredict), and d · 1 is d, so the bits are those of the branch.
fn elu_backward_in_place(d: &mut [f32], y: &[f32]) {
    for_each_chunk(d, CHUNK, d.len() >= SPLIT_AT, |c, first| {
        for (d, y) in c.iter_mut().zip(&y[first..]) {
            *d *= if *y <= 0.0 { y + 1.0 } else { 1.0 };
        }
    });
}

/// sums[j] += Σ_rows m[row][j]. Large batches split by columns, each column still summed
/// row by row in order, so the bits do not depend on the split.
fn add_column_sums(m: &[f32], sums: &mut [f32]) {
    const COLUMNS: usize = 32;
    let width = sums.len();
    let split = m.len() >= SPLIT_AT && width >= 2 * COLUMNS;
    for_each_chunk(sums, COLUMNS, split, |sums, first| {
        for row in m.chunks_exact(width) {
            for (s, v) in sums.iter_mut().zip(&row[first..]) {
                *s += v;
            }
        }
    });
}

impl Mlp {
    /// PyTorch's default initialisation: weights and biases uniform in ±1/√fan_in.
    /// `output_scale` shrinks the last layer (a near-zero initial action mean).
    pub fn new(sizes: &[usize], output_scale: f32, rng: &mut SplitMix64) -> Self {
        assert!(
            sizes.len() >= 2 && sizes.iter().all(|s| *s > 0),
            "an MLP needs an input and an output size"
        );
        let mut params = Vec::new();
        for (l, w) in sizes.windows(2).enumerate() {
            let bound = 1.0 / (w[0] as f32).sqrt();
            let scale = if l + 2 == sizes.len() {
                output_scale
            } else {
                1.0
            };
            params.extend((0..w[0] * w[1] + w[1]).map(|_| scale * rng.range(-bound, bound)));
        }
        Self {
            sizes: sizes.to_vec(),
            params,
        }
    }

    pub fn input_dim(&self) -> usize {
        self.sizes[0]
    }

    pub fn output_dim(&self) -> usize {
        *self.sizes.last().expect("at least two sizes")
    }

    pub fn num_layers(&self) -> usize {
        self.sizes.len() - 1
    }

    /// (offset of W, offset of b, fan in, fan out) of layer `l`.
    pub fn layer(&self, l: usize) -> (usize, usize, usize, usize) {
        let mut offset = 0;
        for w in self.sizes.windows(2).take(l) {
            offset += w[0] * w[1] + w[1];
        }
        let (fan_in, fan_out) = (self.sizes[l], self.sizes[l + 1]);
        (offset, offset + fan_in * fan_out, fan_in, fan_out)
    }

    /// Forward pass of `batch` rows; with `cache`, keeps what backward needs.
    pub fn forward(&self, x: &[f32], batch: usize, mut cache: Option<&mut MlpCache>) -> Vec<f32> {
        assert_eq!(
            x.len(),
            batch * self.input_dim(),
            "input rows do not match the network"
        );
        if let Some(c) = cache.as_deref_mut() {
            c.batch = batch;
            c.inputs.clear();
        }
        let mut h = x.to_vec();
        for l in 0..self.num_layers() {
            let (w, b, fan_in, fan_out) = self.layer(l);
            let mut y = vec![0.0; batch * fan_out];
            for row in y.chunks_exact_mut(fan_out) {
                row.copy_from_slice(&self.params[b..b + fan_out]);
            }
            matmul(
                &mut y,
                MatRef::new(&h, batch, fan_in),
                MatRef::new(&self.params[w..b], fan_out, fan_in).t(),
                true,
            );
            if l + 1 < self.num_layers() {
                elu_in_place(&mut y);
            }
            if let Some(c) = cache.as_deref_mut() {
                c.inputs.push(std::mem::replace(&mut h, y));
            } else {
                h = y;
            }
        }
        h
    }

    /// Adds ∂loss/∂params to `grad` given ∂loss/∂output `d_out`.
    pub fn backward(&self, cache: &MlpCache, d_out: &[f32], grad: &mut [f32]) {
        self.backward_from(cache, d_out, grad, false);
    }

    /// [`Mlp::backward`], and returns ∂loss/∂input as well.
    pub fn backward_to_input(&self, cache: &MlpCache, d_out: &[f32], grad: &mut [f32]) -> Vec<f32> {
        self.backward_from(cache, d_out, grad, true)
    }

    /// The first layer's ∂/∂input is a product as large as its ∂/∂W: a policy's update has no
    /// use for it, so it is made only when `to_input` (else the result is empty).
    fn backward_from(
        &self,
        cache: &MlpCache,
        d_out: &[f32],
        grad: &mut [f32],
        to_input: bool,
    ) -> Vec<f32> {
        let batch = cache.batch;
        assert_eq!(grad.len(), self.params.len());
        assert_eq!(d_out.len(), batch * self.output_dim());
        let mut delta = d_out.to_vec();
        for l in (0..self.num_layers()).rev() {
            let (w, b, fan_in, fan_out) = self.layer(l);
            let input = &cache.inputs[l];
            // dW += δᵀ · input ; db += Σ_rows δ
            matmul(
                &mut grad[w..b],
                MatRef::new(&delta, batch, fan_out).t(),
                MatRef::new(input, batch, fan_in),
                true,
            );
            add_column_sums(&delta, &mut grad[b..b + fan_out]);
            if l == 0 && !to_input {
                return Vec::new();
            }
            let mut d_in = vec![0.0; batch * fan_in];
            matmul(
                &mut d_in,
                MatRef::new(&delta, batch, fan_out),
                MatRef::new(&self.params[w..b], fan_out, fan_in),
                false,
            );
            if l > 0 {
                elu_backward_in_place(&mut d_in, input);
            }
            delta = d_in;
        }
        delta
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftcpg_nn::elu;

    /// loss = Σ c_ij · out_ij for fixed random c, so ∂loss/∂out = c.
    fn loss(mlp: &Mlp, x: &[f32], batch: usize, c: &[f32]) -> f64 {
        mlp.forward(x, batch, None)
            .iter()
            .zip(c)
            .map(|(o, c)| (*o as f64) * (*c as f64))
            .sum()
    }

    fn same_bits(a: &[f32], b: &[f32]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(a, b)| a.to_bits() == b.to_bits())
    }

    #[test]
    fn elu_split_across_cores_gives_the_serial_bits() {
        let mut rng = SplitMix64::new(3);
        let x: Vec<f32> = (0..SPLIT_AT + 17).map(|_| rng.range(-4.0, 4.0)).collect();
        let mut split = x.clone();
        elu_in_place(&mut split);
        let serial: Vec<f32> = x.iter().map(|v| elu(*v)).collect();
        assert!(same_bits(&split, &serial));
    }

    #[test]
    fn backward_pieces_split_across_cores_give_the_serial_bits() {
        let mut rng = SplitMix64::new(5);
        let (rows, width) = (1400, 100);
        let m: Vec<f32> = (0..rows * width).map(|_| rng.range(-3.0, 3.0)).collect();
        let mut split = vec![0.5; width];
        add_column_sums(&m, &mut split);
        let mut serial = vec![0.5f32; width];
        for row in m.chunks_exact(width) {
            for (s, v) in serial.iter_mut().zip(row) {
                *s += v;
            }
        }
        assert!(same_bits(&split, &serial));

        let y: Vec<f32> = m.iter().map(|v| elu(*v)).collect();
        let mut d = vec![1.5; m.len()];
        elu_backward_in_place(&mut d, &y);
        let serial: Vec<f32> = y
            .iter()
            .map(|y| if *y <= 0.0 { 1.5 * (y + 1.0) } else { 1.5 })
            .collect();
        assert!(same_bits(&d, &serial));
    }

    #[test]
    fn backward_matches_central_differences() {
        let mut rng = SplitMix64::new(11);
        let mut mlp = Mlp::new(&[5, 8, 6, 3], 1.0, &mut rng);
        let batch = 4;
        let x: Vec<f32> = (0..batch * 5).map(|_| rng.range(-2.0, 2.0)).collect();
        let c: Vec<f32> = (0..batch * 3).map(|_| rng.range(-1.0, 1.0)).collect();
        let mut cache = MlpCache::default();
        mlp.forward(&x, batch, Some(&mut cache));
        let mut grad = vec![0.0; mlp.params.len()];
        let d_in = mlp.backward_to_input(&cache, &c, &mut grad);
        let h = 1e-2f32;
        let mut worst: f64 = 0.0;
        for i in 0..mlp.params.len() {
            let keep = mlp.params[i];
            mlp.params[i] = keep + h;
            let up = loss(&mlp, &x, batch, &c);
            mlp.params[i] = keep - h;
            let down = loss(&mlp, &x, batch, &c);
            mlp.params[i] = keep;
            let numeric = (up - down) / (2.0 * h as f64);
            worst = worst.max(
                (numeric - grad[i] as f64).abs() / (1e-3 + numeric.abs().max(grad[i].abs() as f64)),
            );
        }
        assert!(worst < 2e-2, "parameter gradient relative error {worst}");
        let mut xs = x.clone();
        for i in 0..xs.len() {
            let keep = xs[i];
            xs[i] = keep + h;
            let up = loss(&mlp, &xs, batch, &c);
            xs[i] = keep - h;
            let down = loss(&mlp, &xs, batch, &c);
            xs[i] = keep;
            let numeric = (up - down) / (2.0 * h as f64);
            assert!(
                (numeric - d_in[i] as f64).abs() < 2e-2 * (1e-3 + numeric.abs()),
                "input {i}: {numeric} vs {}",
                d_in[i]
            );
        }
    }
}
