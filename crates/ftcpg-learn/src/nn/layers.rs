//! Row-wise building blocks with their gradients: linear maps and LayerNorm over `rows` rows.

use super::matmul::{MatRef, matmul};

/// y [rows × out] = x [rows × in] · Wᵀ + b, with W stored [out × in].
pub fn linear(x: &[f32], rows: usize, weight: &[f32], bias: &[f32]) -> Vec<f32> {
    let (outputs, inputs) = (bias.len(), weight.len() / bias.len());
    let mut y = Vec::with_capacity(rows * outputs);
    for _ in 0..rows {
        y.extend_from_slice(bias);
    }
    matmul(
        &mut y,
        MatRef::new(x, rows, inputs),
        MatRef::new(weight, outputs, inputs).t(),
        true,
    );
    y
}

/// Adds ∂/∂W and ∂/∂b to `d_weight` and `d_bias` and returns ∂/∂x, given ∂/∂y.
pub fn linear_backward(
    x: &[f32],
    rows: usize,
    weight: &[f32],
    d_y: &[f32],
    d_weight: &mut [f32],
    d_bias: &mut [f32],
) -> Vec<f32> {
    let (outputs, inputs) = (d_bias.len(), weight.len() / d_bias.len());
    matmul(
        d_weight,
        MatRef::new(d_y, rows, outputs).t(),
        MatRef::new(x, rows, inputs),
        true,
    );
    for row in d_y.chunks_exact(outputs) {
        for (g, d) in d_bias.iter_mut().zip(row) {
            *g += d;
        }
    }
    let mut d_x = vec![0.0; rows * inputs];
    matmul(
        &mut d_x,
        MatRef::new(d_y, rows, outputs),
        MatRef::new(weight, outputs, inputs),
        false,
    );
    d_x
}

/// What LayerNorm's backward pass needs: the normalised rows and 1/σ per row.
#[derive(Clone, Debug, Default)]
pub struct LayerNormCache {
    pub unit: Vec<f32>,
    pub inv_std: Vec<f32>,
}

/// y = (x − mean) / √(var + ε) · gain + bias, over each row of width gain.len().
pub fn layer_norm(x: &[f32], gain: &[f32], bias: &[f32], eps: f32) -> (Vec<f32>, LayerNormCache) {
    let d = gain.len();
    let mut cache = LayerNormCache {
        unit: Vec::with_capacity(x.len()),
        inv_std: Vec::with_capacity(x.len() / d),
    };
    let mut y = Vec::with_capacity(x.len());
    for row in x.chunks_exact(d) {
        let mean = row.iter().sum::<f32>() / d as f32;
        let var = row.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / d as f32;
        let inv = 1.0 / libm::sqrtf(var + eps);
        cache.inv_std.push(inv);
        for (i, v) in row.iter().enumerate() {
            let u = (v - mean) * inv;
            cache.unit.push(u);
            y.push(u * gain[i] + bias[i]);
        }
    }
    (y, cache)
}

/// Adds ∂/∂gain and ∂/∂bias and returns ∂/∂x, given ∂/∂y.
pub fn layer_norm_backward(
    cache: &LayerNormCache,
    gain: &[f32],
    d_y: &[f32],
    d_gain: &mut [f32],
    d_bias: &mut [f32],
) -> Vec<f32> {
    let d = gain.len();
    let mut d_x = Vec::with_capacity(d_y.len());
    for ((dy, unit), inv) in d_y
        .chunks_exact(d)
        .zip(cache.unit.chunks_exact(d))
        .zip(&cache.inv_std)
    {
        let mut mean_du = 0.0;
        let mut mean_du_u = 0.0;
        for i in 0..d {
            d_gain[i] += dy[i] * unit[i];
            d_bias[i] += dy[i];
            let du = dy[i] * gain[i];
            mean_du += du;
            mean_du_u += du * unit[i];
        }
        mean_du /= d as f32;
        mean_du_u /= d as f32;
        for i in 0..d {
            d_x.push(inv * (dy[i] * gain[i] - mean_du - unit[i] * mean_du_u));
        }
    }
    d_x
}
