//! ẑ from the discriminator: the window of the last 10 s^h it reads, and the most probable
//! health of each joint. Shared by [`crate::FtCpg`] and the trainer, which shows π^f the same
//! estimates the controller would.

use std::collections::VecDeque;

use ftcpg_env::layout::HEALTHY_OBS_DIM;
use ftcpg_nn::Network;
use ftcpg_robot::{JointHealth, LegState};

use crate::{ControlError, check_shape};

/// Steps of s^h history the discriminator reads.
pub const DISCRIMINATOR_HISTORY: usize = 10;

/// Per joint (hip, thigh, calf): probabilities of healthy, locked, power loss.
pub type JointProbabilities = [[f32; 3]; 3];

/// Every joint surely healthy: ẑ before the discriminator has seen anything.
pub const HEALTHY_PROBABILITIES: JointProbabilities = [[1.0, 0.0, 0.0]; 3];

/// Checks that `net` maps the flattened window (730) to 9 logits (3 joints × 3).
pub fn check_discriminator(net: &Network) -> Result<(), ControlError> {
    check_shape(
        net,
        "discriminator",
        DISCRIMINATOR_HISTORY * HEALTHY_OBS_DIM,
        9,
    )
}

/// The last [`DISCRIMINATOR_HISTORY`] s^h of one robot, oldest first.
#[derive(Clone, Debug, Default)]
pub struct ObservationWindow {
    history: VecDeque<[f32; HEALTHY_OBS_DIM]>,
}

impl ObservationWindow {
    /// Adds this step's s^h, dropping the oldest once the window is full.
    pub fn push(&mut self, s_h: [f32; HEALTHY_OBS_DIM]) {
        if self.history.len() == DISCRIMINATOR_HISTORY {
            self.history.pop_front();
        }
        self.history.push_back(s_h);
    }

    /// A new episode: nothing seen yet.
    pub fn clear(&mut self) {
        self.history.clear();
    }

    /// The discriminator's ẑ and probabilities for this window; healthy while it is empty.
    pub fn estimate(&self, net: &Network) -> Result<(LegState, JointProbabilities), ControlError> {
        let Some(oldest) = self.history.front() else {
            return Ok((LegState::HEALTHY, HEALTHY_PROBABILITIES));
        };
        // Until 10 steps exist, the oldest one stands in for the missing ones.
        let mut input = Vec::with_capacity(DISCRIMINATOR_HISTORY * HEALTHY_OBS_DIM);
        for _ in self.history.len()..DISCRIMINATOR_HISTORY {
            input.extend_from_slice(oldest);
        }
        for s in &self.history {
            input.extend_from_slice(s);
        }
        let logits = net.run(&input)?;
        let mut probabilities = [[0.0; 3]; 3];
        for (j, p) in probabilities.iter_mut().enumerate() {
            let l = &logits[3 * j..3 * j + 3];
            let max = l.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let e = [0, 1, 2].map(|k| libm::expf(l[k] - max));
            let sum: f32 = e.iter().sum();
            *p = e.map(|x| x / sum);
        }
        Ok((most_probable(&probabilities), probabilities))
    }
}

/// The most probable health of each joint.
pub fn most_probable(probabilities: &JointProbabilities) -> LegState {
    let mut state = LegState::HEALTHY;
    for (health, p) in state.0.iter_mut().zip(probabilities) {
        let best = (0..3).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap_or(0);
        *health = JointHealth::from_label(best).unwrap_or(JointHealth::Healthy);
    }
    state
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_joint_takes_its_most_probable_health() {
        let p = [[0.9, 0.05, 0.05], [0.2, 0.1, 0.7], [0.3, 0.6, 0.1]];
        assert_eq!(
            most_probable(&p),
            LegState([
                JointHealth::Healthy,
                JointHealth::PowerLoss,
                JointHealth::Locked
            ])
        );
    }
}
