//! A single-layer Transformer encoder over a window of observations (the discriminator), with
//! flat parameters; the architecture is [`ftcpg_nn::EncoderWeights`]'s, backward in
//! `encoder_backward.rs`.

use std::ops::Range;

use ftcpg_nn::LAYER_NORM_EPSILON;
use ftcpg_rand::SplitMix64;
use serde::{Deserialize, Serialize};

use super::layers::{LayerNormCache, layer_norm, linear};

/// Sizes of the encoder.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct EncoderShape {
    /// Tokens (observations) per window.
    pub steps: usize,
    /// Features per token.
    pub features: usize,
    /// Model width.
    pub width: usize,
    pub heads: usize,
    pub feed_forward: usize,
    /// Output logits.
    pub classes: usize,
}

/// The parameter blocks, in their order in [`Encoder::params`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    EmbedW,
    EmbedB,
    Position,
    QueryW,
    QueryB,
    KeyW,
    KeyB,
    ValueW,
    ValueB,
    OutW,
    OutB,
    Norm1Gain,
    Norm1Bias,
    FeedForward1W,
    FeedForward1B,
    FeedForward2W,
    FeedForward2B,
    Norm2Gain,
    Norm2Bias,
    HeadW,
    HeadB,
}

pub const PARTS: usize = 21;

impl EncoderShape {
    /// Lengths of the parameter blocks in [`Part`] order.
    pub fn part_sizes(&self) -> [usize; PARTS] {
        let (f, d, ff, c) = (self.features, self.width, self.feed_forward, self.classes);
        [
            d * f,
            d,
            self.steps * d,
            d * d,
            d,
            d * d,
            d,
            d * d,
            d,
            d * d,
            d,
            d,
            d,
            ff * d,
            ff,
            d * ff,
            d,
            d,
            d,
            c * d,
            c,
        ]
    }

    pub fn head_width(&self) -> usize {
        self.width / self.heads
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Encoder {
    pub shape: EncoderShape,
    pub params: Vec<f32>,
}

/// Activations kept by [`Encoder::forward`] for the backward pass.
#[derive(Clone, Debug, Default)]
pub struct EncoderCache {
    pub batch: usize,
    pub x: Vec<f32>,
    pub h0: Vec<f32>,
    pub query: Vec<f32>,
    pub key: Vec<f32>,
    pub value: Vec<f32>,
    /// Softmax weights [batch × heads × steps × steps].
    pub attention: Vec<f32>,
    pub merged: Vec<f32>,
    pub norm1: LayerNormCache,
    pub h1: Vec<f32>,
    pub ff_active: Vec<f32>,
    pub norm2: LayerNormCache,
    pub pooled: Vec<f32>,
}

/// Splits a flat parameter-shaped vector into its blocks.
pub fn parts_mut(flat: &mut [f32], sizes: [usize; PARTS]) -> Vec<&mut [f32]> {
    let mut rest = flat;
    let mut out = Vec::with_capacity(PARTS);
    for s in sizes {
        let (head, tail) = rest.split_at_mut(s);
        out.push(head);
        rest = tail;
    }
    out
}

impl Encoder {
    /// PyTorch-like initialisation: linear layers uniform in ±1/√fan_in, positions ±0.02,
    /// LayerNorm gain 1 and bias 0, a head 10× smaller so the first predictions are uniform.
    pub fn new(shape: EncoderShape, rng: &mut SplitMix64) -> Self {
        assert!(
            shape.heads > 0 && shape.width.is_multiple_of(shape.heads),
            "the width must divide into the heads"
        );
        let sizes = shape.part_sizes();
        let mut params = vec![0.0; sizes.iter().sum()];
        let (f, d, ff) = (shape.features, shape.width, shape.feed_forward);
        for (i, block) in parts_mut(&mut params, sizes).into_iter().enumerate() {
            let fan_in = match i {
                0 | 1 => f,
                15 | 16 => ff,
                _ => d,
            };
            let bound = match i {
                2 => 0.02,
                11 | 17 => {
                    block.fill(1.0);
                    continue;
                }
                12 | 18 => continue,
                19 | 20 => 0.1 / (fan_in as f32).sqrt(),
                _ => 1.0 / (fan_in as f32).sqrt(),
            };
            block.iter_mut().for_each(|v| *v = rng.range(-bound, bound));
        }
        Self { shape, params }
    }

    pub fn range(&self, part: Part) -> Range<usize> {
        let sizes = self.shape.part_sizes();
        let start: usize = sizes[..part as usize].iter().sum();
        start..start + sizes[part as usize]
    }

    pub fn part(&self, part: Part) -> &[f32] {
        &self.params[self.range(part)]
    }

    /// Logits [batch × classes] of `batch` normalised windows [batch × steps × features].
    pub fn forward(&self, x: &[f32], batch: usize, cache: Option<&mut EncoderCache>) -> Vec<f32> {
        let s = self.shape;
        let (t, d) = (s.steps, s.width);
        let rows = batch * t;
        assert_eq!(
            x.len(),
            rows * s.features,
            "windows do not match the encoder"
        );
        let p = |part| self.part(part);
        let mut h0 = linear(x, rows, p(Part::EmbedW), p(Part::EmbedB));
        for (row, h) in h0.chunks_exact_mut(d).enumerate() {
            let pos = &p(Part::Position)[(row % t) * d..(row % t + 1) * d];
            h.iter_mut().zip(pos).for_each(|(h, p)| *h += p);
        }
        let query = linear(&h0, rows, p(Part::QueryW), p(Part::QueryB));
        let key = linear(&h0, rows, p(Part::KeyW), p(Part::KeyB));
        let value = linear(&h0, rows, p(Part::ValueW), p(Part::ValueB));
        let (attention, merged) = self.attend(&query, &key, &value, batch);
        let attended = linear(&merged, rows, p(Part::OutW), p(Part::OutB));
        let r1: Vec<f32> = h0.iter().zip(&attended).map(|(a, b)| a + b).collect();
        let (h1, norm1) = layer_norm(
            &r1,
            p(Part::Norm1Gain),
            p(Part::Norm1Bias),
            LAYER_NORM_EPSILON,
        );
        let mut ff_active = linear(&h1, rows, p(Part::FeedForward1W), p(Part::FeedForward1B));
        ff_active.iter_mut().for_each(|v| *v = v.max(0.0));
        let ff_out = linear(
            &ff_active,
            rows,
            p(Part::FeedForward2W),
            p(Part::FeedForward2B),
        );
        let r2: Vec<f32> = h1.iter().zip(&ff_out).map(|(a, b)| a + b).collect();
        let (h2, norm2) = layer_norm(
            &r2,
            p(Part::Norm2Gain),
            p(Part::Norm2Bias),
            LAYER_NORM_EPSILON,
        );
        let mut pooled = vec![0.0; batch * d];
        for (row, h) in h2.chunks_exact(d).enumerate() {
            let out = &mut pooled[(row / t) * d..(row / t + 1) * d];
            out.iter_mut().zip(h).for_each(|(o, h)| *o += h / t as f32);
        }
        let logits = linear(&pooled, batch, p(Part::HeadW), p(Part::HeadB));
        if let Some(c) = cache {
            *c = EncoderCache {
                batch,
                x: x.to_vec(),
                h0,
                query,
                key,
                value,
                attention,
                merged,
                norm1,
                h1,
                ff_active,
                norm2,
                pooled,
            };
        }
        logits
    }

    /// Scaled dot-product attention per sample and head: (weights, merged heads [rows × width]).
    fn attend(&self, q: &[f32], k: &[f32], v: &[f32], batch: usize) -> (Vec<f32>, Vec<f32>) {
        let s = self.shape;
        let (t, d, heads, dh) = (s.steps, s.width, s.heads, s.head_width());
        let scale = 1.0 / libm::sqrtf(dh as f32);
        let mut weights = vec![0.0; batch * heads * t * t];
        let mut merged = vec![0.0; batch * t * d];
        for b in 0..batch {
            for h in 0..heads {
                let w = &mut weights[(b * heads + h) * t * t..(b * heads + h + 1) * t * t];
                for i in 0..t {
                    let qi = &q[(b * t + i) * d + h * dh..(b * t + i) * d + (h + 1) * dh];
                    let row = &mut w[i * t..(i + 1) * t];
                    for (j, r) in row.iter_mut().enumerate() {
                        let kj = &k[(b * t + j) * d + h * dh..(b * t + j) * d + (h + 1) * dh];
                        *r = qi.iter().zip(kj).map(|(a, b)| a * b).sum::<f32>() * scale;
                    }
                    let max = row.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                    let mut sum = 0.0;
                    for r in row.iter_mut() {
                        *r = libm::expf(*r - max);
                        sum += *r;
                    }
                    row.iter_mut().for_each(|r| *r /= sum);
                    let out = &mut merged[(b * t + i) * d + h * dh..(b * t + i) * d + (h + 1) * dh];
                    for (j, a) in row.iter().enumerate() {
                        let vj = &v[(b * t + j) * d + h * dh..(b * t + j) * d + (h + 1) * dh];
                        out.iter_mut().zip(vj).for_each(|(o, v)| *o += a * v);
                    }
                }
            }
        }
        (weights, merged)
    }
}
