//! Running observation normalisation, saved with the model and folded into it at export.

use serde::{Deserialize, Serialize};

/// Normalised values are clipped to ±this, so a rare spike cannot dominate a layer (a feature
/// that barely varies, such as a contact that is always on, maps its spikes to ±this).
pub const CLIP: f32 = 5.0;

/// Per-feature running mean and variance (Chan et al.'s parallel update).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalizer {
    pub mean: Vec<f64>,
    pub var: Vec<f64>,
    pub count: f64,
}

impl Normalizer {
    pub fn new(dim: usize) -> Self {
        Self {
            mean: vec![0.0; dim],
            var: vec![1.0; dim],
            count: 1e-4,
        }
    }

    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// Folds a batch of rows into the statistics.
    pub fn update(&mut self, rows: &[f32]) {
        let dim = self.dim();
        let n = (rows.len() / dim) as f64;
        if n == 0.0 {
            return;
        }
        for j in 0..dim {
            let col = rows.iter().skip(j).step_by(dim).map(|v| *v as f64);
            let mean = col.clone().sum::<f64>() / n;
            let var = col.map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
            let total = self.count + n;
            let delta = mean - self.mean[j];
            self.mean[j] += delta * n / total;
            self.var[j] =
                (self.var[j] * self.count + var * n + delta * delta * self.count * n / total)
                    / total;
        }
        self.count += n;
    }

    /// (mean, 1/std) per feature, as f32 for the networks.
    pub fn affine(&self) -> (Vec<f32>, Vec<f32>) {
        let inv_std = self
            .var
            .iter()
            .map(|v| (1.0 / (v + 1e-8).sqrt()) as f32)
            .collect();
        (self.mean.iter().map(|m| *m as f32).collect(), inv_std)
    }

    /// Normalises rows in place: clip((x − mean) / √(var + 10⁻⁸), ±CLIP).
    pub fn apply(&self, rows: &mut [f32]) {
        let (mean, inv_std) = self.affine();
        for row in rows.chunks_exact_mut(self.dim()) {
            for j in 0..row.len() {
                let v = (row[j] - mean[j]) * inv_std[j];
                row[j] = if v.is_finite() {
                    v.clamp(-CLIP, CLIP)
                } else {
                    0.0
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_give_the_statistics_of_all_rows() {
        let mut n = Normalizer::new(2);
        let rows: Vec<f32> = (0..200)
            .map(|i| if i % 2 == 0 { i as f32 } else { 5.0 })
            .collect();
        n.update(&rows[..60]);
        n.update(&rows[60..]);
        assert!((n.mean[0] - 99.0).abs() < 1e-3, "{}", n.mean[0]);
        assert!((n.mean[1] - 5.0).abs() < 1e-3);
        let var0 = (0..100)
            .map(|k| (2.0 * k as f64 - 99.0).powi(2))
            .sum::<f64>()
            / 100.0;
        assert!((n.var[0] - var0).abs() / var0 < 1e-3);
        assert!(n.var[1] < 1e-3);
        // A constant feature maps to 0 and a spike in it stays bounded.
        let mut row = vec![99.0, 5.0 + 1.0];
        n.apply(&mut row);
        assert!(row[0].abs() < 1e-3);
        assert_eq!(row[1], CLIP);
    }
}
