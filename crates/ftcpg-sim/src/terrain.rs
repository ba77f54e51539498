//! Flat ground, or seeded smooth undulations within ±4 cm as in the paper's training terrain.

use rapier3d::parry::utils::Array2;
use rapier3d::prelude::*;

use crate::config::TerrainKind;
use ftcpg_rand::SplitMix64;

/// Side of the square terrain patch, m. A 20 s episode at 0.5 m/s covers 10 m.
const EXTENT: f32 = 30.0;
/// Heightfield cell size, m: far below the shortest undulation wavelength.
const CELL: f32 = 0.1;
const NUM_WAVES: usize = 8;

/// One sinusoidal undulation a · sin(k · (x, y) + phase).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Wave {
    amplitude: f32,
    k: [f32; 2],
    phase: f32,
}

/// The ground: its height function and its collider.
#[derive(Clone, Debug, PartialEq)]
pub struct Terrain {
    kind: TerrainKind,
    waves: Vec<Wave>,
}

impl Terrain {
    pub fn new(kind: TerrainKind, seed: u64) -> Self {
        let waves = match kind {
            TerrainKind::Flat => Vec::new(),
            TerrainKind::Rough { amplitude } => {
                let mut rng = SplitMix64::new(seed ^ 0x7e44_a1b5_5eed);
                let mut waves: Vec<Wave> = (0..NUM_WAVES)
                    .map(|_| {
                        let wavelength = rng.range(0.6, 3.0);
                        let dir = rng.range(0.0, core::f32::consts::TAU);
                        let k = core::f32::consts::TAU / wavelength;
                        Wave {
                            amplitude: rng.range(0.3, 1.0),
                            k: [k * libm::cosf(dir), k * libm::sinf(dir)],
                            phase: rng.range(0.0, core::f32::consts::TAU),
                        }
                    })
                    .collect();
                // Scale so the amplitudes sum to the bound: |height| ≤ amplitude everywhere.
                let total: f32 = waves.iter().map(|w| w.amplitude).sum();
                for w in &mut waves {
                    w.amplitude *= amplitude / total;
                }
                waves
            }
        };
        Self { kind, waves }
    }

    pub fn kind(&self) -> TerrainKind {
        self.kind
    }

    /// Height of the smooth surface at (x, y); the collider interpolates it on a 10 cm grid.
    pub fn height(&self, x: f32, y: f32) -> f32 {
        self.waves
            .iter()
            .map(|w| w.amplitude * libm::sinf(w.k[0] * x + w.k[1] * y + w.phase))
            .sum()
    }

    /// The ground collider in the z-up world.
    pub(crate) fn collider(&self) -> ColliderBuilder {
        match self.kind {
            // A half-space: cheaper contacts than a large box (measured ≈ 8 % of a step).
            TerrainKind::Flat => ColliderBuilder::new(SharedShape::halfspace(Vector::Z)),
            TerrainKind::Rough { .. } => {
                let n = (EXTENT / CELL) as usize + 1;
                let coord = |i: usize| -0.5 * EXTENT + i as f32 * CELL;
                // parry lays heightfields on the local x-z plane, y up, rows along z. Turning
                // it +90° about x sends local y to world z and local z to world −y.
                let heights = self.grid_heights(n, coord);
                let extent = (n - 1) as f32 * CELL;
                ColliderBuilder::heightfield(
                    Array2::new(n, n, heights),
                    Vector::new(extent, 1.0, extent),
                )
                .rotation(Vector::new(core::f32::consts::FRAC_PI_2, 0.0, 0.0))
            }
        }
    }

    /// `height` on the n × n grid, column-major as parry wants it: (x, y) = (coord(col),
    /// −coord(row)) at `row + col · n`. Each wave's sin(k·(x, y) + phase) splits into
    /// sin a · cos b + cos a · sin b with a along x and b along y, so a grid costs 4n sines
    /// per wave, not n²: every episode builds one (301², ≈ 17 ms of CPU the direct way).
    fn grid_heights(&self, n: usize, coord: impl Fn(usize) -> f32) -> Vec<f32> {
        let mut heights = vec![0.0; n * n];
        for w in &self.waves {
            let along_x: Vec<(f32, f32)> = (0..n)
                .map(|col| {
                    let a = w.k[0] * coord(col);
                    (w.amplitude * libm::sinf(a), w.amplitude * libm::cosf(a))
                })
                .collect();
            let along_y: Vec<(f32, f32)> = (0..n)
                .map(|row| {
                    let b = w.k[1] * -coord(row) + w.phase;
                    (libm::sinf(b), libm::cosf(b))
                })
                .collect();
            for (col, &(sin_a, cos_a)) in along_x.iter().enumerate() {
                let column = &mut heights[col * n..(col + 1) * n];
                for (h, &(sin_b, cos_b)) in column.iter_mut().zip(&along_y) {
                    *h += sin_a * cos_b + cos_a * sin_b;
                }
            }
        }
        heights
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_collider_grid_matches_the_height_function() {
        let t = Terrain::new(TerrainKind::PAPER_ROUGH, 5);
        let n = 41;
        let coord = |i: usize| -2.0 + i as f32 * CELL;
        let grid = t.grid_heights(n, coord);
        for col in 0..n {
            for row in 0..n {
                let direct = t.height(coord(col), -coord(row));
                let d = (grid[row + col * n] - direct).abs();
                assert!(
                    d < 1e-6,
                    "({col}, {row}): {} vs {direct}",
                    grid[row + col * n]
                );
            }
        }
    }

    #[test]
    fn rough_terrain_stays_within_its_bound_and_depends_on_the_seed() {
        let a = Terrain::new(TerrainKind::PAPER_ROUGH, 1);
        let b = Terrain::new(TerrainKind::PAPER_ROUGH, 2);
        let mut max: f32 = 0.0;
        let mut differs = false;
        for i in 0..200 {
            let (x, y) = (i as f32 * 0.073 - 7.0, i as f32 * -0.051 + 3.0);
            max = max.max(a.height(x, y).abs());
            differs |= a.height(x, y) != b.height(x, y);
        }
        assert!(max <= 0.04 && max > 0.01, "max {max}");
        assert!(differs);
        assert_eq!(Terrain::new(TerrainKind::Flat, 3).height(1.0, 2.0), 0.0);
    }
}
