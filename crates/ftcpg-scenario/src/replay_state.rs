//! What a replay holds and reports: the scenario being replayed with its inputs still to come,
//! where it is, and what a headless replay ends with.

use std::collections::VecDeque;

use serde::Serialize;

use crate::format::{Event, Scenario};

/// A replay in progress.
#[derive(Clone, Debug)]
pub(crate) struct Replay {
    /// What is replayed, for a timeline and for seeking (replaying again to another step).
    pub(crate) scenario: Scenario,
    pub(crate) pending: VecDeque<Event>,
    pub(crate) status: ReplayStatus,
}

/// Where a replay is: `window.ftcpg.state().replay` and what `ftcpg replay` reports.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ReplayStatus {
    /// The scenario's last step was run (`digest` is the state after it).
    pub done: bool,
    /// The user took over before the end; inputs still to come were dropped.
    pub interrupted: bool,
    /// Physics steps the scenario lasts.
    pub steps: u64,
    #[serde(serialize_with = "hex")]
    pub digest: Option<u64>,
}

fn hex<S: serde::Serializer>(digest: &Option<u64>, s: S) -> Result<S::Ok, S::Error> {
    match digest {
        Some(d) => s.collect_str(&format_args!("{d:#018x}")),
        None => s.serialize_none(),
    }
}

/// What a headless replay ends with.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Outcome {
    pub steps: u64,
    pub sim_seconds: f64,
    /// The trunk touched the ground or tipped over at some step.
    pub fell: bool,
    /// Horizontal distance from the trunk's start to its end, m.
    pub distance_m: f64,
    /// The simulation's state digest after the last step, as "0x…".
    pub digest: String,
}
