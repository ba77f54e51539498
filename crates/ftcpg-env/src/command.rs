//! Velocity commands: the paper's training ranges and sampling.

use ftcpg_rand::SplitMix64;
use serde::{Deserialize, Serialize};

/// Body-frame velocity command.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VelocityCommand {
    /// Forward velocity, m/s.
    pub vx: f32,
    /// Leftward velocity, m/s.
    pub vy: f32,
    /// Yaw rate, rad/s.
    pub wz: f32,
}

impl VelocityCommand {
    pub fn new(vx: f32, vy: f32, wz: f32) -> Self {
        Self { vx, vy, wz }
    }

    pub fn to_array(self) -> [f32; 3] {
        [self.vx, self.vy, self.wz]
    }
}

/// Half-widths of the uniform command distribution (Section III.C.1: ±0.5, ±0.4, ±0.8).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CommandRanges {
    pub vx: f32,
    pub vy: f32,
    pub wz: f32,
    /// Probability that a sampled command is exactly zero (standing still is a skill too).
    pub zero_probability: f32,
    /// Seconds between resamplings within an episode.
    pub resample_seconds: f32,
    /// Probability that a (non-zero) command moves along one axis only, the other two zero
    /// (pure forward, sideways or turning, as the evaluation protocol commands); 0 in the paper.
    pub single_axis_probability: f32,
    /// A single-axis command's magnitude is at least this fraction of its axis's half-width
    /// (0: uniform over the whole range). The evaluation commands each axis at its edge.
    pub single_axis_min_fraction: f32,
}

impl Default for CommandRanges {
    fn default() -> Self {
        Self {
            vx: 0.5,
            vy: 0.4,
            wz: 0.8,
            zero_probability: 0.05,
            resample_seconds: 10.0,
            single_axis_probability: 0.0,
            single_axis_min_fraction: 0.0,
        }
    }
}

impl CommandRanges {
    pub fn sample(&self, rng: &mut SplitMix64) -> VelocityCommand {
        let cmd = VelocityCommand::new(
            rng.range(-self.vx, self.vx),
            rng.range(-self.vy, self.vy),
            rng.range(-self.wz, self.wz),
        );
        if rng.next_f32() < self.zero_probability {
            return VelocityCommand::default();
        }
        // No draw at all when off, so runs from before this option replay unchanged.
        if self.single_axis_probability > 0.0 && rng.next_f32() < self.single_axis_probability {
            let [vx, vy, wz] = cmd.to_array();
            return match rng.below(3) {
                0 => VelocityCommand::new(self.lift(vx, self.vx), 0.0, 0.0),
                1 => VelocityCommand::new(0.0, self.lift(vy, self.vy), 0.0),
                _ => VelocityCommand::new(0.0, 0.0, self.lift(wz, self.wz)),
            };
        }
        cmd
    }

    /// A sideways command, to the left for `side` +1 and to the right for −1, at least
    /// `single_axis_min_fraction` of v_y's half-width.
    pub fn sideways(&self, rng: &mut SplitMix64, side: f32) -> VelocityCommand {
        let vy = self.lift(rng.range(0.0, self.vy), self.vy);
        VelocityCommand::new(0.0, vy.copysign(side), 0.0)
    }

    /// Maps |v| ∈ [0, half_width] onto [fraction · half_width, half_width], keeping the sign;
    /// the identity (bit for bit) at fraction 0, so earlier runs replay unchanged.
    fn lift(&self, v: f32, half_width: f32) -> f32 {
        let f = self.single_axis_min_fraction;
        if f == 0.0 {
            return v;
        }
        (f * half_width + (1.0 - f) * v.abs()).copysign(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_axis_commands_move_along_one_axis() {
        let ranges = CommandRanges {
            zero_probability: 0.0,
            single_axis_probability: 1.0,
            ..CommandRanges::default()
        };
        let mut rng = SplitMix64::new(5);
        let mut axes = [0; 3];
        for _ in 0..300 {
            let c = ranges.sample(&mut rng).to_array();
            let moving: Vec<usize> = (0..3).filter(|a| c[*a] != 0.0).collect();
            assert_eq!(moving.len(), 1, "{c:?}");
            axes[moving[0]] += 1;
        }
        assert!(axes.iter().all(|n| *n > 70), "{axes:?}");
    }

    #[test]
    fn single_axis_commands_keep_a_minimum_magnitude() {
        let ranges = CommandRanges {
            zero_probability: 0.0,
            single_axis_probability: 1.0,
            single_axis_min_fraction: 0.5,
            ..CommandRanges::default()
        };
        let half_widths = [ranges.vx, ranges.vy, ranges.wz];
        let mut rng = SplitMix64::new(6);
        let mut signs = [0; 2];
        for _ in 0..300 {
            let c = ranges.sample(&mut rng).to_array();
            let axis = (0..3).find(|a| c[*a] != 0.0).unwrap();
            let m = c[axis].abs();
            assert!(
                m >= 0.5 * half_widths[axis] && m <= half_widths[axis],
                "{c:?}"
            );
            signs[usize::from(c[axis] > 0.0)] += 1;
        }
        assert!(signs.iter().all(|n| *n > 100), "{signs:?}");
    }

    #[test]
    fn without_single_axis_commands_the_draws_are_the_papers() {
        let mut a = SplitMix64::new(9);
        let mut b = SplitMix64::new(9);
        let c = CommandRanges::default().sample(&mut a);
        let expected =
            VelocityCommand::new(b.range(-0.5, 0.5), b.range(-0.4, 0.4), b.range(-0.8, 0.8));
        assert_eq!(c, expected);
        assert_eq!(a.next_u64(), {
            b.next_f32();
            b.next_u64()
        });
    }
}
