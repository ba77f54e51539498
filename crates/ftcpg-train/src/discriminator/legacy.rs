//! Files written before discriminators covered any leg (format version 1): checkpoints whose
//! report held 3 per-joint accuracies, and recordings without the leg of each step. Read so
//! the runs in `runs/` still export and resume, and a cached recording is not made again.

use ftcpg_robot::Leg;
use serde::Deserialize;

use super::data::LegStateData;
use super::report::DiscriminatorReport;
use super::run::DiscriminatorCheckpoint;
use crate::nn::{Adam, Encoder, Normalizer};

/// The format version these files carry.
pub const LEGACY_FORMAT_VERSION: u32 = 1;

#[derive(Deserialize)]
struct Report {
    windows: usize,
    loss: f32,
    joint_accuracy: [f32; 3],
    settled_joint_accuracy: [f32; 3],
    settled_leg_accuracy: f32,
    confusion: Vec<Vec<u32>>,
    sudden_faults: usize,
    sudden_detected: usize,
    detection_steps_mean: Option<f32>,
    detection_steps_median: Option<u32>,
    detection_steps_p95: Option<u32>,
}

#[derive(Deserialize)]
struct Checkpoint {
    format_version: u32,
    config_toml: String,
    encoder: Encoder,
    adam: Adam,
    normalizer: Normalizer,
    epoch: u32,
    batch: usize,
    updates: u64,
    wall_seconds: f64,
    report: Option<Report>,
}

/// A version-1 checkpoint as today's, if `bytes` hold one.
pub fn checkpoint(bytes: &[u8]) -> Option<DiscriminatorCheckpoint> {
    let c: Checkpoint = bincode::deserialize(bytes).ok()?;
    (c.format_version == LEGACY_FORMAT_VERSION).then(|| DiscriminatorCheckpoint {
        // Converted: saved again, it is a file of today's format.
        format_version: super::run::FORMAT_VERSION,
        config_toml: c.config_toml,
        encoder: c.encoder,
        adam: c.adam,
        normalizer: c.normalizer,
        epoch: c.epoch,
        batch: c.batch,
        updates: c.updates,
        wall_seconds: c.wall_seconds,
        report: c.report.map(|r| DiscriminatorReport {
            windows: r.windows,
            loss: r.loss,
            joint_accuracy: r.joint_accuracy.to_vec(),
            settled_joint_accuracy: r.settled_joint_accuracy.to_vec(),
            settled_leg_accuracy: r.settled_leg_accuracy,
            // One leg's discriminator never names a fault elsewhere.
            settled_other_legs_faulty: 0.0,
            confusion: r.confusion,
            sudden_faults: r.sudden_faults,
            sudden_detected: r.sudden_detected,
            detection_steps_mean: r.detection_steps_mean,
            detection_steps_median: r.detection_steps_median,
            detection_steps_p95: r.detection_steps_p95,
        }),
    })
}

#[derive(Deserialize)]
#[cfg_attr(test, derive(serde::Serialize))]
struct Recording {
    observations: Vec<f32>,
    states: Vec<u8>,
    episode_start: Vec<u32>,
    since_change: Vec<u32>,
    sudden: Vec<bool>,
}

/// A recording of `leg` made before steps named their leg, if `bytes` hold one.
pub fn recording(bytes: &[u8], leg: Leg) -> Option<LegStateData> {
    let r: Recording = bincode::deserialize(bytes).ok()?;
    Some(LegStateData {
        legs: vec![leg.index() as u8; r.states.len()],
        observations: r.observations,
        states: r.states,
        episode_start: r.episode_start,
        since_change: r.since_change,
        sudden: r.sudden,
        any_leg: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recording_without_legs_reads_as_the_configured_leg() {
        let old = Recording {
            observations: vec![0.5; 2 * 73],
            states: vec![0, 14],
            episode_start: vec![0, 0],
            since_change: vec![0, 1],
            sudden: vec![false, true],
        };
        let bytes = bincode::serialize(&old).unwrap();
        assert!(bincode::deserialize::<LegStateData>(&bytes).is_err());
        let data = recording(&bytes, Leg::HindRight).unwrap();
        assert_eq!((data.len(), data.joints()), (2, 3));
        assert_eq!(data.health(1).leg(Leg::HindRight), data.state(1));
        assert_eq!(data.legs, vec![3, 3]);
        assert!(checkpoint(&bytes).is_none());
    }
}
