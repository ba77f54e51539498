//! A trained single-layer Transformer encoder as plain data: the leg-state discriminator.
//!
//! The input is a flattened window of `steps` observations (oldest first). Each observation is
//! normalised, embedded, given a learned position vector, and passed through one post-norm
//! encoder layer (multi-head self-attention, then a ReLU feed-forward block, each with a
//! residual and LayerNorm, as PyTorch's `TransformerEncoderLayer`); the tokens are averaged and
//! a linear head gives the logits.

use serde::{Deserialize, Serialize};

use crate::weights::DenseLayer;

/// LayerNorm's learned gain and bias; ε is [`LAYER_NORM_EPSILON`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayerNormWeights {
    pub gain: Vec<f32>,
    pub bias: Vec<f32>,
}

pub const LAYER_NORM_EPSILON: f32 = 1e-5;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EncoderWeights {
    /// Tokens in the window.
    pub steps: usize,
    /// Attention heads; the model width must divide by it.
    pub heads: usize,
    /// Per-feature normalisation of one observation: clip((x − mean) · scale, ±clip).
    pub input_mean: Vec<f32>,
    pub input_scale: Vec<f32>,
    pub input_clip: f32,
    pub embed: DenseLayer,
    /// [steps × width], row-major.
    pub position: Vec<f32>,
    pub query: DenseLayer,
    pub key: DenseLayer,
    pub value: DenseLayer,
    pub attention_out: DenseLayer,
    pub norm1: LayerNormWeights,
    pub feed_forward1: DenseLayer,
    pub feed_forward2: DenseLayer,
    pub norm2: LayerNormWeights,
    pub head: DenseLayer,
}

fn dense(l: &DenseLayer, x: &[f32]) -> Vec<f32> {
    x.chunks_exact(l.inputs)
        .flat_map(|row| {
            (0..l.outputs).map(move |o| {
                l.bias[o]
                    + l.weight[o * l.inputs..(o + 1) * l.inputs]
                        .iter()
                        .zip(row)
                        .map(|(w, v)| w * v)
                        .sum::<f32>()
            })
        })
        .collect()
}

fn layer_norm(n: &LayerNormWeights, x: &[f32]) -> Vec<f32> {
    let d = n.gain.len();
    x.chunks_exact(d)
        .flat_map(|row| {
            let mean = row.iter().sum::<f32>() / d as f32;
            let var = row.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / d as f32;
            let inv = 1.0 / (var + LAYER_NORM_EPSILON).sqrt();
            row.iter()
                .enumerate()
                .map(move |(i, v)| (v - mean) * inv * n.gain[i] + n.bias[i])
        })
        .collect()
}

impl EncoderWeights {
    pub fn features(&self) -> usize {
        self.input_mean.len()
    }

    pub fn width(&self) -> usize {
        self.embed.outputs
    }

    pub fn input_dim(&self) -> usize {
        self.steps * self.features()
    }

    pub fn output_dim(&self) -> usize {
        self.head.outputs
    }

    /// Checks that the shapes chain and the values are finite.
    pub fn validate(&self) -> Result<(), String> {
        let (f, d) = (self.features(), self.width());
        let ff = self.feed_forward1.outputs;
        let layers = [
            ("embed", &self.embed, f, d),
            ("query", &self.query, d, d),
            ("key", &self.key, d, d),
            ("value", &self.value, d, d),
            ("attention_out", &self.attention_out, d, d),
            ("feed_forward1", &self.feed_forward1, d, ff),
            ("feed_forward2", &self.feed_forward2, ff, d),
            ("head", &self.head, d, self.head.outputs),
        ];
        for (name, l, inputs, outputs) in layers {
            if l.inputs != inputs
                || l.outputs != outputs
                || l.weight.len() != inputs * outputs
                || l.bias.len() != outputs
            {
                return Err(format!("layer {name} does not match the encoder's shapes"));
            }
        }
        if self.steps == 0 || self.heads == 0 || d == 0 || !d.is_multiple_of(self.heads) {
            return Err(format!(
                "{} steps, {} heads and width {d}: the width must divide into the heads",
                self.steps, self.heads
            ));
        }
        let norms = [&self.norm1, &self.norm2];
        if self.input_scale.len() != f
            || self.position.len() != self.steps * d
            || norms.iter().any(|n| n.gain.len() != d || n.bias.len() != d)
        {
            return Err("normalisation, position or LayerNorm sizes do not match".into());
        }
        let all = self
            .input_mean
            .iter()
            .chain(&self.input_scale)
            .chain(&self.position)
            .chain(norms.iter().flat_map(|n| n.gain.iter().chain(&n.bias)))
            .chain(
                layers
                    .iter()
                    .flat_map(|(_, l, _, _)| l.weight.iter().chain(&l.bias)),
            );
        if !all.into_iter().all(|v| v.is_finite()) || !self.input_clip.is_finite() {
            return Err("weights contain NaN or infinity".into());
        }
        Ok(())
    }

    /// The encoder in plain Rust: the reference the exported graph is tested against.
    pub fn forward(&self, window: &[f32]) -> Vec<f32> {
        let (t, f, d) = (self.steps, self.features(), self.width());
        let dh = d / self.heads;
        let x: Vec<f32> = window
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let k = i % f;
                ((v - self.input_mean[k]) * self.input_scale[k])
                    .clamp(-self.input_clip, self.input_clip)
            })
            .collect();
        let mut h0 = dense(&self.embed, &x);
        h0.iter_mut().zip(&self.position).for_each(|(h, p)| *h += p);
        let (q, k, v) = (
            dense(&self.query, &h0),
            dense(&self.key, &h0),
            dense(&self.value, &h0),
        );
        let mut attended = vec![0.0; t * d];
        let scale = 1.0 / (dh as f32).sqrt();
        for head in 0..self.heads {
            let cols = head * dh..(head + 1) * dh;
            for i in 0..t {
                let scores: Vec<f32> = (0..t)
                    .map(|j| {
                        cols.clone()
                            .map(|c| q[i * d + c] * k[j * d + c])
                            .sum::<f32>()
                            * scale
                    })
                    .collect();
                let max = scores.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                let e: Vec<f32> = scores.iter().map(|s| libm::expf(s - max)).collect();
                let sum: f32 = e.iter().sum();
                for (j, ej) in e.iter().enumerate() {
                    for c in cols.clone() {
                        attended[i * d + c] += ej / sum * v[j * d + c];
                    }
                }
            }
        }
        let u = dense(&self.attention_out, &attended);
        let r1: Vec<f32> = h0.iter().zip(&u).map(|(a, b)| a + b).collect();
        let h1 = layer_norm(&self.norm1, &r1);
        let mut hidden = dense(&self.feed_forward1, &h1);
        hidden.iter_mut().for_each(|v| *v = v.max(0.0));
        let g = dense(&self.feed_forward2, &hidden);
        let r2: Vec<f32> = h1.iter().zip(&g).map(|(a, b)| a + b).collect();
        let h2 = layer_norm(&self.norm2, &r2);
        let pooled: Vec<f32> = (0..d)
            .map(|c| (0..t).map(|i| h2[i * d + c]).sum::<f32>() / t as f32)
            .collect();
        dense(&self.head, &pooled)
    }
}
