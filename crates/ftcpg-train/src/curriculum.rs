//! A leg-state curriculum for phase 2: draw more often the leg states the policy falls in.
//!
//! The paper draws every joint healthy / locked / power loss 1:1:1. Falls are rare in most of
//! the 27 states and concentrated in a few (hip and thigh hanging), so those few give PPO little
//! signal. The curriculum keeps a share of episodes 1:1:1 and draws the rest in proportion to
//! each state's recent fall rate. A policy for any leg keeps the counts per (leg, state): a
//! state that is hard on a hind leg need not be on a front one.

use ftcpg_env::{EpisodeStats, FaultSampling};
use ftcpg_robot::LegState;
use serde::{Deserialize, Serialize};

/// A fall-rate estimate starts as this many episodes with [`PRIOR_FALL_RATE`].
const PRIOR_EPISODES: f32 = 1.0;
const PRIOR_FALL_RATE: f32 = 0.2;

/// `[curriculum]` of a phase-2 config.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CurriculumConfig {
    /// First iteration that draws by the curriculum; before it, 1:1:1 while the estimate warms up.
    pub start_iteration: u64,
    /// Share of episodes still drawn 1:1:1 (0–1).
    pub uniform_share: f32,
    /// Episodes (over all states) after which an observation counts half.
    pub half_life_episodes: f32,
}

impl Default for CurriculumConfig {
    fn default() -> Self {
        Self {
            start_iteration: 0,
            uniform_share: 0.5,
            half_life_episodes: 500.0,
        }
    }
}

impl CurriculumConfig {
    /// Why the settings cannot work, if they cannot.
    pub fn problem(&self) -> Option<(&'static str, String, &'static str)> {
        if !(0.0..=1.0).contains(&self.uniform_share) {
            return Some((
                "uniform_share",
                self.uniform_share.to_string(),
                "must be within 0–1",
            ));
        }
        if !(self.half_life_episodes.is_finite() && self.half_life_episodes >= 1.0) {
            return Some((
                "half_life_episodes",
                self.half_life_episodes.to_string(),
                "must be at least 1",
            ));
        }
        None
    }
}

/// Decayed episode and fall counts per fault case (leg state, or (leg, state) for any leg):
/// the curriculum's whole state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegStateCurriculum {
    pub config: CurriculumConfig,
    /// The PPO iteration the counts were saved at (absent in files written before it was).
    #[serde(default)]
    pub iteration: Option<u64>,
    /// Indexed by [`FaultSampling::case`]: 27 values, or 108 for any leg.
    pub episodes: Vec<f32>,
    pub falls: Vec<f32>,
}

impl LegStateCurriculum {
    /// Counts for one leg's 27 states.
    pub fn new(config: CurriculumConfig) -> Self {
        Self::with_cases(config, LegState::COUNT)
    }

    /// Counts for the cases of `faults` ([`FaultSampling::cases`]).
    pub fn for_faults(config: CurriculumConfig, faults: FaultSampling) -> Self {
        Self::with_cases(config, faults.cases().max(LegState::COUNT))
    }

    fn with_cases(config: CurriculumConfig, cases: usize) -> Self {
        Self {
            config,
            iteration: None,
            episodes: vec![0.0; cases],
            falls: vec![0.0; cases],
        }
    }

    /// The counts as saved beside a checkpoint at `iteration`.
    pub fn to_json(&self, iteration: u64) -> String {
        let saved = Self {
            iteration: Some(iteration),
            ..self.clone()
        };
        serde_json::to_string_pretty(&saved).expect("counts serialise")
    }

    /// Counts saved by [`Self::to_json`] for a checkpoint at `iteration`, to go on under
    /// `config`; why not, if they cannot be used.
    pub fn from_json(
        text: &str,
        config: CurriculumConfig,
        faults: FaultSampling,
        iteration: u64,
    ) -> Result<Self, String> {
        let mut saved: Self = serde_json::from_str(text).map_err(|e| e.to_string())?;
        let cases = faults.cases().max(LegState::COUNT);
        let counts = |v: &[f32]| v.len() == cases && v.iter().all(|x| x.is_finite() && *x >= 0.0);
        let plausible = saved
            .falls
            .iter()
            .zip(&saved.episodes)
            .all(|(f, e)| *f <= *e + 1e-3);
        if !(counts(&saved.episodes) && counts(&saved.falls) && plausible) {
            return Err(format!(
                "expected {cases} counts of episodes and of falls, falls ≤ episodes"
            ));
        }
        if let Some(at) = saved.iteration
            && at != iteration
        {
            return Err(format!(
                "holds the counts of iteration {at}, the checkpoint is at {iteration} (the run \
                 stopped between the two writes); delete the file to start the counts afresh"
            ));
        }
        saved.config = config;
        // Only files carry the iteration; in memory the counts go on with the run.
        saved.iteration = None;
        Ok(saved)
    }

    /// Adds finished episodes, each after the older counts decayed by one episode.
    pub fn record(&mut self, finished: &[EpisodeStats]) {
        let keep = libm::powf(0.5, 1.0 / self.config.half_life_episodes);
        for episode in finished {
            for (e, f) in self.episodes.iter_mut().zip(&mut self.falls) {
                *e *= keep;
                *f *= keep;
            }
            let s = self.case(episode);
            self.episodes[s] += 1.0;
            if episode.fell {
                self.falls[s] += 1.0;
            }
        }
    }

    /// The case an episode counts for: its leg state, offset by 27 per leg with 108 counts.
    fn case(&self, episode: &EpisodeStats) -> usize {
        let state = episode.leg_state.index();
        match episode.fault_leg {
            Some(leg) if self.episodes.len() > LegState::COUNT => {
                LegState::COUNT * leg.index() + state
            }
            _ => state,
        }
    }

    /// Estimated fall rate of each case.
    pub fn fall_rates(&self) -> Vec<f32> {
        self.falls
            .iter()
            .zip(&self.episodes)
            .map(|(f, e)| (f + PRIOR_EPISODES * PRIOR_FALL_RATE) / (e + PRIOR_EPISODES))
            .collect()
    }

    /// The probability of drawing each case: the uniform share, and the rest by fall rate.
    pub fn weights(&self) -> Vec<f32> {
        let rates = self.fall_rates();
        let total: f32 = rates.iter().sum();
        let u = self.config.uniform_share;
        let n = rates.len() as f32;
        rates
            .iter()
            .map(|r| u / n + (1.0 - u) * r / total)
            .collect()
    }

    /// Whether iteration `iteration` draws by the curriculum.
    pub fn is_active(&self, iteration: u64) -> bool {
        iteration >= self.config.start_iteration
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn episode(state: usize, fell: bool) -> EpisodeStats {
        EpisodeStats {
            reward: 0.0,
            steps: 10,
            fell,
            tracking_rmse: [0.0; 3],
            leg_state: LegState::from_index(state).unwrap(),
            fault_leg: None,
        }
    }

    #[test]
    fn states_that_fall_are_drawn_more_often() {
        let mut c = LegStateCurriculum::new(CurriculumConfig::default());
        let uniform = c.weights();
        assert!(uniform.iter().all(|w| (w - 1.0 / 27.0).abs() < 1e-6));
        let mut batch = Vec::new();
        for s in 0..LegState::COUNT {
            for k in 0..20 {
                batch.push(episode(s, s == 26 && k % 2 == 0));
            }
        }
        c.record(&batch);
        let w = c.weights();
        assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-5);
        assert!(w[26] > 5.0 * w[0], "{w:?}");
        // The uniform share is a floor: no state is ever starved.
        assert!(w.iter().all(|x| *x >= 0.5 / 27.0 - 1e-6));
    }

    #[test]
    fn old_episodes_fade() {
        let config = CurriculumConfig {
            half_life_episodes: 10.0,
            ..CurriculumConfig::default()
        };
        let mut c = LegStateCurriculum::new(config);
        c.record(&[episode(5, true)]);
        c.record(&vec![episode(0, false); 10]);
        assert!((c.falls[5] - 0.5).abs() < 1e-4, "{}", c.falls[5]);
    }

    const HR: FaultSampling = FaultSampling::Leg(ftcpg_robot::Leg::HindRight);

    #[test]
    fn any_leg_counts_each_leg_apart() {
        let mut c =
            LegStateCurriculum::for_faults(CurriculumConfig::default(), FaultSampling::AnyLeg);
        assert_eq!(c.weights().len(), 108);
        let on = |leg, fell| EpisodeStats {
            fault_leg: Some(leg),
            ..episode(26, fell)
        };
        let mut batch = Vec::new();
        for k in 0..40 {
            batch.push(on(ftcpg_robot::Leg::HindRight, k % 2 == 0));
            batch.push(on(ftcpg_robot::Leg::FrontLeft, false));
        }
        c.record(&batch);
        let w = c.weights();
        // (HR, (2,2,2)) falls, (FL, (2,2,2)) does not: against a case never seen (w[1]), the
        // first is drawn more and the second less.
        assert!(w[3 * 27 + 26] > 1.5 * w[1], "{w:?}");
        assert!(w[26] < 0.6 * w[1], "{w:?}");
        let text = c.to_json(3);
        let loaded = LegStateCurriculum::from_json(&text, c.config, FaultSampling::AnyLeg, 3);
        assert_eq!(loaded.unwrap().falls, c.falls);
        let err = LegStateCurriculum::from_json(&text, c.config, HR, 3).unwrap_err();
        assert!(err.contains("expected 27"), "{err}");
    }

    #[test]
    fn saved_counts_load_only_beside_their_checkpoint() {
        let config = CurriculumConfig::default();
        let mut c = LegStateCurriculum::new(config);
        c.record(&[episode(4, true), episode(4, false)]);
        let text = c.to_json(12);
        let loaded = LegStateCurriculum::from_json(&text, config, HR, 12).unwrap();
        assert_eq!(
            (loaded.episodes, loaded.falls),
            (c.episodes.clone(), c.falls.clone())
        );
        let err = LegStateCurriculum::from_json(&text, config, HR, 13).unwrap_err();
        assert!(err.contains("iteration 12"), "{err}");
        let mut negative = c.clone();
        negative.falls[4] = -1.0;
        assert!(LegStateCurriculum::from_json(&negative.to_json(12), config, HR, 12).is_err());
        assert!(LegStateCurriculum::from_json("{\"episodes\": [1]}", config, HR, 12).is_err());
    }

    #[test]
    fn bad_settings_are_named() {
        let bad = CurriculumConfig {
            uniform_share: 1.5,
            ..CurriculumConfig::default()
        };
        assert_eq!(bad.problem().unwrap().0, "uniform_share");
        let bad = CurriculumConfig {
            half_life_episodes: 0.0,
            ..CurriculumConfig::default()
        };
        assert_eq!(bad.problem().unwrap().0, "half_life_episodes");
    }
}
