//! The CPG-RL reward (Bellegarda et al.), which FT-CPG uses unchanged: tracking of v_x, v_y,
//! ω_z with f(x) = exp(−x²/σ), penalties on v_z, roll/pitch rates and power; all × dt. Beyond
//! it, an optional one-off penalty for falling (0 by default, as in the paper).

use ftcpg_sim::Sensors;
use serde::{Deserialize, Serialize};

use crate::command::VelocityCommand;

/// Scale of every reward term (per second: each is multiplied by the policy step).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardScales {
    /// σ of f(x) = exp(−x²/σ).
    pub tracking_sigma: f32,
    /// σ of ω_z's tracking kernel, where it differs from `tracking_sigma` (beyond the paper):
    /// a fine-tune can sharpen the planar velocity's kernel without forcing the yaw rate.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tracking_sigma_yaw_rate: Option<f32>,
    pub tracking_vx: f32,
    pub tracking_vy: f32,
    pub tracking_yaw_rate: f32,
    /// × v_z².
    pub vertical_velocity: f32,
    /// × (ω_x² + ω_y²).
    pub roll_pitch_rate: f32,
    /// × Σ |τ · q̇|.
    pub power: f32,
    /// Added once, not × dt, at the step that ends in a fall. The paper has none: a fall only
    /// ends the episode, which costs the tracking reward of γ's horizon (≈ 2 s), a signal the
    /// rare falls of a nearly-trained policy barely register in.
    pub termination: f32,
}

impl Default for RewardScales {
    fn default() -> Self {
        Self {
            tracking_sigma: 0.25,
            tracking_sigma_yaw_rate: None,
            tracking_vx: 0.75,
            tracking_vy: 0.75,
            tracking_yaw_rate: 0.5,
            vertical_velocity: -2.0,
            roll_pitch_rate: -0.05,
            power: -0.001,
            termination: 0.0,
        }
    }
}

/// One policy step's reward, term by term (already × dt).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RewardTerms {
    pub tracking_vx: f32,
    pub tracking_vy: f32,
    pub tracking_yaw_rate: f32,
    pub vertical_velocity: f32,
    pub roll_pitch_rate: f32,
    pub power: f32,
    pub termination: f32,
}

impl RewardTerms {
    pub fn total(&self) -> f32 {
        self.tracking_vx
            + self.tracking_vy
            + self.tracking_yaw_rate
            + self.vertical_velocity
            + self.roll_pitch_rate
            + self.power
            + self.termination
    }

    /// `power` is the mean of Σ|τ·q̇| over the physics steps of this policy step; `terminated`
    /// says this step ends the episode in a fall.
    pub fn compute(
        scales: &RewardScales,
        cmd: VelocityCommand,
        s: &Sensors,
        power: f32,
        dt: f32,
        terminated: bool,
    ) -> Self {
        let kernel = |sigma: f32| move |err: f32| libm::expf(-err * err / sigma);
        let f = kernel(scales.tracking_sigma);
        let f_yaw = kernel(
            scales
                .tracking_sigma_yaw_rate
                .unwrap_or(scales.tracking_sigma),
        );
        let v = s.base_linear_velocity;
        let w = s.base_angular_velocity;
        Self {
            tracking_vx: dt * scales.tracking_vx * f(cmd.vx - v[0]),
            tracking_vy: dt * scales.tracking_vy * f(cmd.vy - v[1]),
            tracking_yaw_rate: dt * scales.tracking_yaw_rate * f_yaw(cmd.wz - w[2]),
            vertical_velocity: dt * scales.vertical_velocity * v[2] * v[2],
            roll_pitch_rate: dt * scales.roll_pitch_rate * (w[0] * w[0] + w[1] * w[1]),
            power: dt * scales.power * power,
            termination: if terminated { scales.termination } else { 0.0 },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_yaw_rate_kernel_takes_its_own_sigma_only_when_given() {
        let cmd = VelocityCommand {
            vx: 0.5,
            vy: 0.0,
            wz: 0.6,
        };
        let s = Sensors::default();
        let shared = RewardScales {
            tracking_sigma: 0.1,
            ..RewardScales::default()
        };
        let own = RewardScales {
            tracking_sigma_yaw_rate: Some(0.25),
            ..shared
        };
        let at = |scales: &RewardScales| RewardTerms::compute(scales, cmd, &s, 0.0, 0.02, false);
        let (a, b) = (at(&shared), at(&own));
        assert_eq!(a.tracking_vx, b.tracking_vx);
        let yaw = |sigma: f32| 0.02 * 0.5 * libm::expf(-0.36 / sigma);
        assert_eq!(a.tracking_yaw_rate, yaw(0.1));
        assert_eq!(b.tracking_yaw_rate, yaw(0.25));
        // Unset, the key stays out of a written config, so older configs and cards read the same.
        let text = serde_json::to_string(&RewardScales::default()).unwrap();
        assert!(!text.contains("tracking_sigma_yaw_rate"), "{text}");
    }
}
