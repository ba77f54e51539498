//! The discriminator's loss and its figures: accuracy per joint, the 27 × 27 confusion of leg
//! states, and how many steps after a sudden fault it first names the right state.

use ftcpg_robot::LegState;
use serde::{Deserialize, Serialize};

use super::data::LegStateData;

/// Joints per leg and classes per joint (healthy / locked / power loss).
pub const JOINTS: usize = 3;
pub const CLASSES: usize = 3;

/// Steps of the current state a window must hold to count as "after 10 steps of history".
pub const SETTLED_STEPS: u32 = 10;

/// How far after a sudden fault a detection is looked for.
pub const DETECTION_HORIZON: u32 = 100;

/// The most probable state of each joint, from one window's 9 logits.
pub fn predicted_state(logits: &[f32]) -> LegState {
    let mut state = LegState::HEALTHY;
    for (j, l) in logits.chunks_exact(CLASSES).take(JOINTS).enumerate() {
        let best = (0..CLASSES)
            .max_by(|&a, &b| l[a].total_cmp(&l[b]))
            .unwrap_or(0);
        state.0[j] = ftcpg_robot::JointHealth::from_label(best).unwrap_or_default();
    }
    state
}

/// Mean cross-entropy over samples and joints, its gradient with respect to the logits, and
/// the per-joint predictions.
pub fn cross_entropy(logits: &[f32], states: &[LegState]) -> (f32, Vec<f32>, Vec<LegState>) {
    let n = states.len();
    let scale = 1.0 / (n * JOINTS) as f32;
    let mut loss = 0.0;
    let mut grad = vec![0.0; logits.len()];
    let mut predictions = Vec::with_capacity(n);
    for (s, state) in states.iter().enumerate() {
        let labels = state.labels();
        for j in 0..JOINTS {
            let at = (s * JOINTS + j) * CLASSES;
            let l = &logits[at..at + CLASSES];
            let max = l.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let e: Vec<f32> = l.iter().map(|v| libm::expf(v - max)).collect();
            let sum: f32 = e.iter().sum();
            loss -= libm::logf(e[labels[j]] / sum) * scale;
            for c in 0..CLASSES {
                let target = if c == labels[j] { 1.0 } else { 0.0 };
                grad[at + c] = (e[c] / sum - target) * scale;
            }
        }
        let row = s * JOINTS * CLASSES;
        predictions.push(predicted_state(&logits[row..row + JOINTS * CLASSES]));
    }
    (loss, grad, predictions)
}

/// The discriminator's figures on a data set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiscriminatorReport {
    pub windows: usize,
    pub loss: f32,
    /// Share of windows whose joint is classified right, per joint (hip, thigh, calf), over
    /// every window.
    pub joint_accuracy: [f32; JOINTS],
    /// The same over windows whose state has lasted at least [`SETTLED_STEPS`].
    pub settled_joint_accuracy: [f32; JOINTS],
    /// Share of settled windows whose whole leg state is right.
    pub settled_leg_accuracy: f32,
    /// confusion[true][predicted] over settled windows, indexed by [`LegState::index`].
    pub confusion: Vec<Vec<u32>>,
    /// Sudden faults seen, and how many were named right within [`DETECTION_HORIZON`] steps.
    pub sudden_faults: usize,
    pub sudden_detected: usize,
    /// Steps from a sudden fault to the first right leg state: mean, median, 95th percentile.
    pub detection_steps_mean: Option<f32>,
    pub detection_steps_median: Option<u32>,
    pub detection_steps_p95: Option<u32>,
}

impl DiscriminatorReport {
    pub fn new(data: &LegStateData, predictions: &[LegState], loss: f32) -> Self {
        let n = data.len();
        let (mut joint, mut settled_joint, mut settled, mut settled_leg) =
            ([0u32; JOINTS], [0u32; JOINTS], 0u32, 0u32);
        let mut confusion = vec![vec![0u32; LegState::COUNT]; LegState::COUNT];
        for (i, predicted) in predictions.iter().enumerate() {
            let truth = data.state(i);
            let is_settled = data.since_change[i] >= SETTLED_STEPS;
            for j in 0..JOINTS {
                let right = u32::from(truth.0[j] == predicted.0[j]);
                joint[j] += right;
                if is_settled {
                    settled_joint[j] += right;
                }
            }
            if is_settled {
                settled += 1;
                settled_leg += u32::from(truth == *predicted);
                confusion[truth.index()][predicted.index()] += 1;
            }
        }
        let share = |k: u32, of: u32| if of == 0 { 0.0 } else { k as f32 / of as f32 };
        let mut delays = Vec::new();
        let mut sudden_faults = 0;
        for i in 0..n {
            if !(data.sudden[i] && data.since_change[i] == 0 && !data.state(i).is_healthy()) {
                continue;
            }
            sudden_faults += 1;
            let found = (i..n.min(i + DETECTION_HORIZON as usize + 1))
                .take_while(|&k| data.episode_start[k] == data.episode_start[i])
                .find(|&k| predictions[k] == data.state(i));
            if let Some(k) = found {
                delays.push(data.since_change[k]);
            }
        }
        delays.sort_unstable();
        let quantile = |q: f32| {
            delays
                .get(((delays.len() as f32 - 1.0) * q).round() as usize)
                .copied()
        };
        Self {
            windows: n,
            loss,
            joint_accuracy: joint.map(|k| share(k, n as u32)),
            settled_joint_accuracy: settled_joint.map(|k| share(k, settled)),
            settled_leg_accuracy: share(settled_leg, settled),
            confusion,
            sudden_faults,
            sudden_detected: delays.len(),
            detection_steps_mean: (!delays.is_empty())
                .then(|| delays.iter().sum::<u32>() as f32 / delays.len() as f32),
            detection_steps_median: quantile(0.5),
            detection_steps_p95: quantile(0.95),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_entropy_gradient_matches_central_differences() {
        let states = [
            LegState::from_index(5).unwrap(),
            LegState::from_index(19).unwrap(),
        ];
        let logits: Vec<f32> = (0..2 * 9)
            .map(|i| ((i * 7 % 5) as f32 - 2.0) * 0.7)
            .collect();
        let (_, grad, _) = cross_entropy(&logits, &states);
        for i in 0..logits.len() {
            let mut up = logits.clone();
            up[i] += 1e-2;
            let mut down = logits.clone();
            down[i] -= 1e-2;
            let numeric = (cross_entropy(&up, &states).0 - cross_entropy(&down, &states).0) / 2e-2;
            assert!(
                (numeric - grad[i]).abs() < 1e-3,
                "logit {i}: {numeric} vs {}",
                grad[i]
            );
        }
    }

    #[test]
    fn confident_right_logits_score_full_accuracy() {
        let state = LegState::from_index(14).unwrap();
        let mut logits = vec![0.0; 9];
        for (j, l) in state.labels().into_iter().enumerate() {
            logits[j * 3 + l] = 20.0;
        }
        let (loss, _, predicted) = cross_entropy(&logits, &[state]);
        assert!(loss < 1e-6);
        assert_eq!(predicted, vec![state]);
    }
}
