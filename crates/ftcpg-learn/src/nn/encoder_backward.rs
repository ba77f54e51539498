//! The encoder's analytic backward pass, checked against central differences.

use super::encoder::{Encoder, EncoderCache, Part, parts_mut};
use super::layers::{layer_norm_backward, linear_backward};

/// The weight and bias gradient blocks of one layer (the weight block comes first).
fn pair<'a>(g: &'a mut [&mut [f32]], weight: Part, bias: Part) -> (&'a mut [f32], &'a mut [f32]) {
    let (lo, hi) = g.split_at_mut(bias as usize);
    (&mut *lo[weight as usize], &mut *hi[0])
}

fn add_into(a: &mut [f32], b: &[f32]) {
    a.iter_mut().zip(b).for_each(|(a, b)| *a += b);
}

impl Encoder {
    /// Adds ∂loss/∂params to `grad`, given ∂loss/∂logits of the cached forward pass.
    pub fn backward(&self, c: &EncoderCache, d_logits: &[f32], grad: &mut [f32]) {
        let s = self.shape;
        let (t, d) = (s.steps, s.width);
        let rows = c.batch * t;
        assert_eq!(grad.len(), self.params.len());
        assert_eq!(d_logits.len(), c.batch * s.classes);
        let mut g = parts_mut(grad, s.part_sizes());
        let p = |part| self.part(part);

        let (gw, gb) = pair(&mut g, Part::HeadW, Part::HeadB);
        let d_pooled = linear_backward(&c.pooled, c.batch, p(Part::HeadW), d_logits, gw, gb);
        let d_h2: Vec<f32> = (0..rows * d)
            .map(|i| d_pooled[(i / (t * d)) * d + i % d] / t as f32)
            .collect();
        let (gw, gb) = pair(&mut g, Part::Norm2Gain, Part::Norm2Bias);
        let d_r2 = layer_norm_backward(&c.norm2, p(Part::Norm2Gain), &d_h2, gw, gb);

        let (gw, gb) = pair(&mut g, Part::FeedForward2W, Part::FeedForward2B);
        let mut d_ff = linear_backward(&c.ff_active, rows, p(Part::FeedForward2W), &d_r2, gw, gb);
        for (dv, a) in d_ff.iter_mut().zip(&c.ff_active) {
            if *a <= 0.0 {
                *dv = 0.0;
            }
        }
        let (gw, gb) = pair(&mut g, Part::FeedForward1W, Part::FeedForward1B);
        let mut d_h1 = linear_backward(&c.h1, rows, p(Part::FeedForward1W), &d_ff, gw, gb);
        add_into(&mut d_h1, &d_r2);
        let (gw, gb) = pair(&mut g, Part::Norm1Gain, Part::Norm1Bias);
        let d_r1 = layer_norm_backward(&c.norm1, p(Part::Norm1Gain), &d_h1, gw, gb);

        let (gw, gb) = pair(&mut g, Part::OutW, Part::OutB);
        let d_merged = linear_backward(&c.merged, rows, p(Part::OutW), &d_r1, gw, gb);
        let (d_query, d_key, d_value) = self.attend_backward(c, &d_merged);
        let mut d_h0 = d_r1;
        for (w, b, d_y) in [
            (Part::QueryW, Part::QueryB, &d_query),
            (Part::KeyW, Part::KeyB, &d_key),
            (Part::ValueW, Part::ValueB, &d_value),
        ] {
            let (gw, gb) = pair(&mut g, w, b);
            add_into(&mut d_h0, &linear_backward(&c.h0, rows, p(w), d_y, gw, gb));
        }
        let position = &mut *g[Part::Position as usize];
        for (row, dh) in d_h0.chunks_exact(d).enumerate() {
            add_into(&mut position[(row % t) * d..(row % t + 1) * d], dh);
        }
        let (gw, gb) = pair(&mut g, Part::EmbedW, Part::EmbedB);
        linear_backward(&c.x, rows, p(Part::EmbedW), &d_h0, gw, gb);
    }

    /// ∂/∂(query, key, value) of the attention, given ∂/∂(merged heads).
    fn attend_backward(
        &self,
        c: &EncoderCache,
        d_merged: &[f32],
    ) -> (Vec<f32>, Vec<f32>, Vec<f32>) {
        let s = self.shape;
        let (t, d, heads, dh) = (s.steps, s.width, s.heads, s.head_width());
        let scale = 1.0 / libm::sqrtf(dh as f32);
        let n = c.batch * t * d;
        let (mut dq, mut dk, mut dv) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let at =
            |b: usize, i: usize, h: usize| (b * t + i) * d + h * dh..(b * t + i) * d + (h + 1) * dh;
        let mut d_weight = vec![0.0; t];
        for b in 0..c.batch {
            for h in 0..heads {
                let w = &c.attention[(b * heads + h) * t * t..(b * heads + h + 1) * t * t];
                for i in 0..t {
                    let d_out = &d_merged[at(b, i, h)];
                    let a = &w[i * t..(i + 1) * t];
                    for j in 0..t {
                        let vj = &c.value[at(b, j, h)];
                        d_weight[j] = d_out.iter().zip(vj).map(|(x, y)| x * y).sum();
                        dv[at(b, j, h)]
                            .iter_mut()
                            .zip(d_out)
                            .for_each(|(g, o)| *g += a[j] * o);
                    }
                    let dot: f32 = a.iter().zip(&d_weight).map(|(x, y)| x * y).sum();
                    for j in 0..t {
                        let d_score = a[j] * (d_weight[j] - dot) * scale;
                        let (qi, kj) = (at(b, i, h), at(b, j, h));
                        for (x, y) in qi.zip(kj) {
                            dq[x] += d_score * c.key[y];
                            dk[y] += d_score * c.query[x];
                        }
                    }
                }
            }
        }
        (dq, dk, dv)
    }
}

#[cfg(test)]
mod tests {
    use ftcpg_rand::SplitMix64;

    use super::super::encoder::{Encoder, EncoderCache, EncoderShape};

    #[test]
    fn backward_matches_central_differences() {
        let shape = EncoderShape {
            steps: 3,
            features: 4,
            width: 6,
            heads: 2,
            feed_forward: 5,
            classes: 3,
        };
        let mut rng = SplitMix64::new(5);
        let mut enc = Encoder::new(shape, &mut rng);
        // Larger random values than the initialisation, so every block matters to the loss.
        enc.params
            .iter_mut()
            .for_each(|p| *p += rng.range(-0.5, 0.5));
        let batch = 2;
        let x: Vec<f32> = (0..batch * 3 * 4).map(|_| rng.range(-2.0, 2.0)).collect();
        let c: Vec<f32> = (0..batch * 3).map(|_| rng.range(-1.0, 1.0)).collect();
        let loss = |e: &Encoder| -> f64 {
            e.forward(&x, batch, None)
                .iter()
                .zip(&c)
                .map(|(o, c)| f64::from(*o) * f64::from(*c))
                .sum()
        };
        let mut cache = EncoderCache::default();
        enc.forward(&x, batch, Some(&mut cache));
        let mut grad = vec![0.0; enc.params.len()];
        enc.backward(&cache, &c, &mut grad);
        let h = 1e-2f32;
        let mut worst: f64 = 0.0;
        for i in 0..enc.params.len() {
            let keep = enc.params[i];
            enc.params[i] = keep + h;
            let up = loss(&enc);
            enc.params[i] = keep - h;
            let down = loss(&enc);
            enc.params[i] = keep;
            let numeric = (up - down) / (2.0 * f64::from(h));
            let analytic = f64::from(grad[i]);
            worst =
                worst.max((numeric - analytic).abs() / (1e-3 + numeric.abs().max(analytic.abs())));
        }
        assert!(worst < 2e-2, "parameter gradient relative error {worst}");
    }
}
