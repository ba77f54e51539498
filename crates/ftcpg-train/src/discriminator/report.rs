//! The discriminator's loss and its figures: accuracy per joint, the 27 × 27 confusion of leg
//! states, and how many steps after a sudden fault it first names the right state. Labels are
//! rows of 3 joints (one leg's discriminator) or 12 (any leg's), 0 healthy, 1 locked, 2 power loss.

use ftcpg_robot::{JointHealth, Leg, LegState, RobotHealth};

use super::data::LegStateData;

/// Joints per leg and classes per joint (healthy / locked / power loss).
pub const JOINTS: usize = 3;
pub const CLASSES: usize = 3;

/// Steps of the current state a window must hold to count as "after 10 steps of history".
pub const SETTLED_STEPS: u32 = 10;

/// How far after a sudden fault a detection is looked for.
pub const DETECTION_HORIZON: u32 = 100;

/// The most probable label of each joint, from logits laid out joint by joint.
pub fn predicted_labels(logits: &[f32]) -> impl Iterator<Item = u8> + '_ {
    logits.chunks_exact(CLASSES).map(|l| {
        (0..CLASSES)
            .max_by(|&a, &b| l[a].total_cmp(&l[b]))
            .unwrap_or(0) as u8
    })
}

/// The most probable health of every joint: from 9 logits on `leg` (the rest healthy), or
/// from 36 for the whole robot.
pub fn predicted_health(logits: &[f32], leg: Leg) -> RobotHealth {
    let labels: Vec<u8> = predicted_labels(logits).collect();
    let health = |l: &u8| JointHealth::from_label(*l as usize).unwrap_or_default();
    let mut robot = RobotHealth::HEALTHY;
    if labels.len() == robot.0.len() {
        robot.0 = std::array::from_fn(|i| health(&labels[i]));
    } else {
        let mut state = LegState::HEALTHY;
        for (h, l) in state.0.iter_mut().zip(&labels) {
            *h = health(l);
        }
        robot.set_leg(leg, state);
    }
    robot
}

/// Mean cross-entropy over samples and joints, its gradient with respect to the logits, and
/// the predicted labels; `labels` holds one label per joint of each sample, as `logits` holds
/// 3 per joint.
pub fn cross_entropy(logits: &[f32], labels: &[u8]) -> (f32, Vec<f32>, Vec<u8>) {
    assert_eq!(logits.len(), labels.len() * CLASSES, "3 logits per label");
    let scale = 1.0 / labels.len().max(1) as f32;
    let mut loss = 0.0;
    let mut grad = vec![0.0; logits.len()];
    for (j, &label) in labels.iter().enumerate() {
        let at = j * CLASSES;
        let l = &logits[at..at + CLASSES];
        let max = l.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        let e: Vec<f32> = l.iter().map(|v| libm::expf(v - max)).collect();
        let sum: f32 = e.iter().sum();
        let label = label as usize;
        loss -= libm::logf(e[label] / sum) * scale;
        for c in 0..CLASSES {
            let target = if c == label { 1.0 } else { 0.0 };
            grad[at + c] = (e[c] / sum - target) * scale;
        }
    }
    (loss, grad, predicted_labels(logits).collect())
}

pub use ftcpg_schema::DiscriminatorReport;

/// The figures of `predictions` (labels laid out as [`LegStateData::push_labels`] lays
/// out the truth, [`LegStateData::joints`] per window) on `data`.
pub fn report(data: &LegStateData, predictions: &[u8], loss: f32) -> DiscriminatorReport {
    let n = data.len();
    let joints = data.joints();
    let (mut joint, mut settled_joint, mut settled, mut settled_leg) =
        (vec![0u32; joints], vec![0u32; joints], 0u32, 0u32);
    let mut other_legs_faulty = 0u32;
    let mut confusion = vec![vec![0u32; LegState::COUNT]; LegState::COUNT];
    let mut truth = Vec::with_capacity(joints);
    let right_at = |i: usize, truth: &mut Vec<u8>| {
        truth.clear();
        data.push_labels(i, truth);
        let predicted = &predictions[i * joints..(i + 1) * joints];
        (
            truth
                .iter()
                .zip(predicted)
                .map(|(t, p)| t == p)
                .collect::<Vec<_>>(),
            predicted,
        )
    };
    for i in 0..n {
        let (right, predicted) = right_at(i, &mut truth);
        let is_settled = data.since_change[i] >= SETTLED_STEPS;
        for (j, r) in right.iter().enumerate() {
            joint[j] += u32::from(*r);
            if is_settled {
                settled_joint[j] += u32::from(*r);
            }
        }
        if is_settled {
            settled += 1;
            settled_leg += u32::from(right.iter().all(|r| *r));
            // The leg the fault is on: its rows of the labels.
            let at = if data.any_leg {
                3 * data.legs[i] as usize
            } else {
                0
            };
            let elsewhere = predicted
                .iter()
                .enumerate()
                .any(|(j, p)| *p != 0 && !(at..at + 3).contains(&j));
            other_legs_faulty += u32::from(elsewhere);
            let state = |labels: &[u8]| {
                labels[at..at + 3]
                    .iter()
                    .fold(0, |acc, l| 3 * acc + *l as usize)
            };
            confusion[state(&truth)][state(predicted)] += 1;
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
            .find(|&k| right_at(k, &mut truth).0.iter().all(|r| *r));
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
    DiscriminatorReport {
        windows: n,
        loss,
        joint_accuracy: joint.iter().map(|&k| share(k, n as u32)).collect(),
        settled_joint_accuracy: settled_joint.iter().map(|&k| share(k, settled)).collect(),
        settled_leg_accuracy: share(settled_leg, settled),
        settled_other_legs_faulty: share(other_legs_faulty, settled),
        confusion,
        sudden_faults,
        sudden_detected: delays.len(),
        detection_steps_mean: (!delays.is_empty())
            .then(|| delays.iter().sum::<u32>() as f32 / delays.len() as f32),
        detection_steps_median: quantile(0.5),
        detection_steps_p95: quantile(0.95),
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
        let states: Vec<u8> = states
            .iter()
            .flat_map(|s| s.labels().map(|l| l as u8))
            .collect();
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
        let labels = state.labels().map(|l| l as u8);
        let (loss, _, predicted) = cross_entropy(&logits, &labels);
        assert!(loss < 1e-6);
        assert_eq!(predicted, labels);
        assert_eq!(
            predicted_health(&logits, Leg::HindLeft).leg(Leg::HindLeft),
            state
        );
        assert!(
            predicted_health(&logits, Leg::HindLeft)
                .leg(Leg::FrontLeft)
                .is_healthy()
        );
    }

    #[test]
    fn thirty_six_logits_name_every_joint() {
        let mut truth = RobotHealth::HEALTHY;
        truth.set_leg(Leg::FrontRight, LegState::from_index(21).unwrap());
        let mut logits = vec![0.0; 36];
        for (j, h) in truth.0.iter().enumerate() {
            logits[j * 3 + h.label()] = 5.0;
        }
        assert_eq!(predicted_health(&logits, Leg::FrontLeft), truth);
    }
}
