//! Velocity commands: the paper's training ranges and sampling.

use ftcpg_sim::SplitMix64;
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
}

impl Default for CommandRanges {
    fn default() -> Self {
        Self {
            vx: 0.5,
            vy: 0.4,
            wz: 0.8,
            zero_probability: 0.05,
            resample_seconds: 10.0,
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
            VelocityCommand::default()
        } else {
            cmd
        }
    }
}
