//! What an evaluation reports: `ftcpg eval --json` prints it, a model card keeps it under
//! `evaluations`, the server's figures and the docs' tables read it. And a discriminator's
//! validation figures, which its card and its metrics lines carry.

use ftcpg_robot::Leg;
use serde::{Deserialize, Serialize};

/// The paper's protocol over a set of leg states (Tables I and II).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    pub controller: String,
    pub leg: Leg,
    pub robots_per_state: usize,
    pub seed: u64,
    /// The version of the protocol's per-robot draws (`ftcpg_eval::PROTOCOL_VERSION`);
    /// absent in reports of version 1, written before the field.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub protocol: Option<u32>,
    /// The declared set the seed is in: "validation", "test" or "other" (absent before it
    /// was reported).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed_set: Option<String>,
    /// Whether each robot had its own friction, trunk mass and motor strength.
    #[serde(default)]
    pub randomized: bool,
    pub terrain: String,
    /// When sudden faults struck (absent: from the first step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub onset: Option<String>,
    pub states: Vec<StateResult>,
    pub groups: Vec<GroupResult>,
    /// Over every evaluated state.
    pub total: GroupResult,
}

/// One leg state's figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateResult {
    /// The leg state as (z_hip, z_thigh, z_calf), e.g. "(0, 0, 2)".
    pub state: String,
    pub robots: usize,
    #[serde(flatten)]
    pub figures: GroupResult,
    /// Only with sudden faults.
    #[serde(default)]
    pub recovery: Option<Recovery>,
    /// Every robot that fell: when, and what it was told to do then (empty in cards written
    /// before falls were recorded).
    #[serde(default)]
    pub falls: Vec<Fall>,
}

/// States grouped by how many joints failed (the rows of Tables I and II).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupResult {
    /// `None` for the total over every evaluated state.
    pub faulty_joints: Option<usize>,
    pub states: usize,
    pub survival_pct: f64,
    /// The 95 % Wilson score interval of the survival share, in percent (absent in cards
    /// written before it was reported).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub survival_ci95_pct: Option<[f64; 2]>,
    /// RMSE of v_x, v_y (m/s) and ω_z (rad/s), pooled over robots while they stand.
    pub rmse: [f64; 3],
    pub rmse_avg: f64,
}

/// How robots recovered from a sudden fault.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Recovery {
    /// Robots whose 0.5 s mean planar velocity error fell below 0.15 m/s after the fault.
    pub recovered: usize,
    pub robots: usize,
    /// Seconds from the fault to recovery, over the robots that recovered.
    pub mean_seconds: Option<f64>,
    pub median_seconds: Option<f64>,
    /// The 95th percentile (nearest rank).
    #[serde(default)]
    pub p95_seconds: Option<f64>,
    pub max_seconds: Option<f64>,
}

/// One robot's fall.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fall {
    pub robot: usize,
    /// Seconds from the start.
    pub at_s: f32,
    /// v_x, v_y (m/s), ω_z (rad/s) commanded at the fall.
    pub command: [f32; 3],
}

/// A leg-state discriminator's figures on a data set. Also kept in the trainer's checkpoint
/// (bincode, positional): fields are only ever appended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiscriminatorReport {
    pub windows: usize,
    pub loss: f32,
    /// Share of windows whose joint is classified right, per joint (hip, thigh, calf; for any
    /// leg FL, FR, HL, HR × hip, thigh, calf), over every window.
    pub joint_accuracy: Vec<f32>,
    /// The same over windows whose state has lasted long enough to be named (settled).
    pub settled_joint_accuracy: Vec<f32>,
    /// Share of settled windows whose every joint is right.
    pub settled_leg_accuracy: f32,
    /// For any leg: share of settled windows that name a fault on a leg other than the one
    /// that holds it (0 for one leg's discriminator, which names one leg only).
    #[serde(default)]
    pub settled_other_legs_faulty: f32,
    /// confusion[true][predicted] over settled windows, indexed by the leg state's index (for
    /// any leg, as predicted on the leg that holds the fault).
    pub confusion: Vec<Vec<u32>>,
    /// Sudden faults seen, and how many were named right within the detection horizon.
    pub sudden_faults: usize,
    pub sudden_detected: usize,
    /// Steps from a sudden fault to the first right leg state: mean, median, 95th percentile.
    pub detection_steps_mean: Option<f32>,
    pub detection_steps_median: Option<u32>,
    pub detection_steps_p95: Option<u32>,
}

impl DiscriminatorReport {
    /// The mean of the per-joint accuracies on settled windows, 0–1.
    pub fn mean_settled_joint_accuracy(&self) -> Option<f64> {
        let a = &self.settled_joint_accuracy;
        (!a.is_empty()).then(|| a.iter().map(|&x| f64::from(x)).sum::<f64>() / a.len() as f64)
    }
}
