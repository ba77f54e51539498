//! Faults that strike mid-episode (beyond the paper, whose phase 2 draws the leg state at the
//! start): a share of phase-2 episodes walk healthy, then get the leg state they drew.

use ftcpg_rand::SplitMix64;
use ftcpg_robot::{Leg, LegState};
use serde::{Deserialize, Serialize};

use crate::config_error::EnvConfigError;

/// The longest `detection_delay_steps` allowed: 5 s of policy steps, far past any detector.
const MAX_DETECTION_DELAY_STEPS: u32 = 250;

/// `[env.sudden_faults]`: which episodes start healthy, and when their fault arrives. Until it
/// does, a^f is masked (zero), as the FT-CPG controller masks it while ẑ says healthy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SuddenFaults {
    /// Share of phase-2 episodes (with a faulty state drawn) whose fault arrives mid-episode.
    pub share: f32,
    /// [earliest, latest] onset, seconds into the episode, drawn uniformly; a policy step's
    /// resolution (20 ms) covers every phase of a 2 Hz gait.
    pub onset_seconds: [f32; 2],
    /// Share of struck episodes whose command, for the resampling segment the onset falls in,
    /// walks sideways towards the faulty leg's side (+v_y for a left leg): the direction in
    /// which FL's sudden-fault evaluations fall. 0 draws nothing, so earlier runs replay.
    pub toward_faulty_side: f32,
    /// Share of struck episodes whose onset's segment walks sideways away from the faulty
    /// leg's side (−v_y for a left leg); with `toward_faulty_side`, at most 1 in all.
    pub away_from_faulty_side: f32,
    /// [fewest, most] policy steps after the onset during which π^f still reads the leg as
    /// healthy and stays masked, drawn uniformly per struck episode: the discriminator's
    /// latency under FT-CPG (a median of 4–6 steps on its validation recordings), which an
    /// onset seen from the next step on never trains. [0, 0] draws nothing, so earlier runs
    /// replay.
    pub detection_delay_steps: [u32; 2],
}

impl Default for SuddenFaults {
    fn default() -> Self {
        Self {
            share: 0.5,
            onset_seconds: [1.0, 15.0],
            toward_faulty_side: 0.0,
            away_from_faulty_side: 0.0,
            detection_delay_steps: [0, 0],
        }
    }
}

/// A drawn fault that has not struck yet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PendingFault {
    /// The policy step (counted from the episode's start) at which it strikes.
    pub at_step: u32,
    pub leg: Leg,
    pub state: LegState,
    /// The onset's command segment walks sideways: towards `leg`'s side (+1 · its side),
    /// away from it (−1), or as the commands drew it (0).
    pub sideways: f32,
    /// Policy steps after the onset before π^f sees the fault (`detection_delay_steps`).
    pub delay_steps: u32,
}

impl SuddenFaults {
    pub fn validate(&self, episode_seconds: f32) -> Result<(), EnvConfigError> {
        let range = |name, value: String, reason| EnvConfigError::Range {
            name,
            value,
            reason,
        };
        for (name, share) in [
            ("sudden_faults.share", self.share),
            ("sudden_faults.toward_faulty_side", self.toward_faulty_side),
            (
                "sudden_faults.away_from_faulty_side",
                self.away_from_faulty_side,
            ),
            (
                "sudden_faults.toward_faulty_side + away_from_faulty_side",
                self.toward_faulty_side + self.away_from_faulty_side,
            ),
        ] {
            if !(0.0..=1.0).contains(&share) {
                return Err(range(
                    name,
                    share.to_string(),
                    "must be a share within [0, 1]",
                ));
            }
        }
        let [fewest, most] = self.detection_delay_steps;
        if fewest > most || most > MAX_DETECTION_DELAY_STEPS {
            return Err(range(
                "sudden_faults.detection_delay_steps",
                format!("[{fewest}, {most}]"),
                "needs fewest <= most <= 250 policy steps (5 s)",
            ));
        }
        let [lo, hi] = self.onset_seconds;
        if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi && hi < episode_seconds) {
            return Err(range(
                "sudden_faults.onset_seconds",
                format!("[{lo}, {hi}]"),
                "needs 0 <= earliest <= latest < episode_seconds",
            ));
        }
        Ok(())
    }

    /// Whether an episode that drew `state` on `leg` gets it later, and at which policy step.
    /// A healthy draw has nothing to strike and draws nothing.
    pub fn draw(
        &self,
        rng: &mut SplitMix64,
        leg: Leg,
        state: LegState,
        policy_dt: f32,
    ) -> Option<PendingFault> {
        if state.num_faulty() == 0 || rng.next_f32() >= self.share {
            return None;
        }
        let [lo, hi] = self.onset_seconds;
        let seconds = if hi > lo { rng.range(lo, hi) } else { lo };
        let at_step = libm::roundf(seconds / policy_dt) as u32;
        let (toward, away) = (self.toward_faulty_side, self.away_from_faulty_side);
        let mut sideways = 0.0;
        if toward > 0.0 || away > 0.0 {
            let u = rng.next_f32();
            if u < toward {
                sideways = 1.0;
            } else if u < toward + away {
                sideways = -1.0;
            }
        }
        let [fewest, most] = self.detection_delay_steps;
        let delay_steps = if most > 0 {
            fewest + rng.below(u64::from(most - fewest) + 1) as u32
        } else {
            0
        };
        Some(PendingFault {
            at_step,
            leg,
            state,
            sideways,
            delay_steps,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_follow_the_share_and_stay_in_the_window() {
        let sudden = SuddenFaults {
            share: 0.25,
            onset_seconds: [2.0, 4.0],
            ..SuddenFaults::default()
        };
        let mut rng = SplitMix64::new(7);
        let state = LegState::from_index(26).unwrap();
        let drawn: Vec<_> = (0..4000)
            .filter_map(|_| sudden.draw(&mut rng, Leg::HindRight, state, 0.02))
            .collect();
        let share = drawn.len() as f32 / 4000.0;
        assert!((0.22..0.28).contains(&share), "{share}");
        assert!(drawn.iter().all(|p| (100..=200).contains(&p.at_step)));
        assert!(
            drawn
                .iter()
                .all(|p| p.leg == Leg::HindRight && p.state == state)
        );
        assert_eq!(
            sudden.draw(&mut rng, Leg::HindRight, LegState::HEALTHY, 0.02),
            None
        );
        assert!(drawn.iter().all(|p| p.delay_steps == 0));
        let delayed = SuddenFaults {
            share: 1.0,
            detection_delay_steps: [2, 6],
            ..sudden
        };
        let delays: Vec<u32> = (0..400)
            .filter_map(|_| delayed.draw(&mut rng, Leg::HindRight, state, 0.02))
            .map(|p| p.delay_steps)
            .collect();
        assert!(delays.iter().all(|d| (2..=6).contains(d)), "{delays:?}");
        assert!((2..=6).all(|d| delays.contains(&d)), "every delay is drawn");
    }

    #[test]
    fn bad_settings_are_named() {
        let bad_share = SuddenFaults {
            share: 1.5,
            ..SuddenFaults::default()
        };
        let e = bad_share.validate(20.0).unwrap_err().to_string();
        assert!(e.contains("sudden_faults.share"), "{e}");
        let late = SuddenFaults {
            onset_seconds: [1.0, 25.0],
            ..SuddenFaults::default()
        };
        let e = late.validate(20.0).unwrap_err().to_string();
        assert!(e.contains("sudden_faults.onset_seconds"), "{e}");
        let steer = SuddenFaults {
            toward_faulty_side: -0.1,
            ..SuddenFaults::default()
        };
        let e = steer.validate(20.0).unwrap_err().to_string();
        assert!(e.contains("sudden_faults.toward_faulty_side"), "{e}");
        let both = SuddenFaults {
            toward_faulty_side: 0.7,
            away_from_faulty_side: 0.4,
            ..SuddenFaults::default()
        };
        let e = both.validate(20.0).unwrap_err().to_string();
        assert!(e.contains("away_from_faulty_side"), "{e}");
        let reversed = SuddenFaults {
            detection_delay_steps: [5, 2],
            ..SuddenFaults::default()
        };
        let e = reversed.validate(20.0).unwrap_err().to_string();
        assert!(e.contains("sudden_faults.detection_delay_steps"), "{e}");
        assert!(SuddenFaults::default().validate(20.0).is_ok());
    }
}
