//! A playground run as data — its set-up and the timeline of inputs at physics-step
//! resolution, in a versioned file and a link — and the [`Session`] that records it live and
//! replays it bit for bit, in the browser and natively.

mod format;
mod guard;
pub mod link;
mod model_ref;
mod models;
pub mod reference;
mod replay;
mod replay_state;
mod session;
mod settings;
mod sudden;
pub mod trajectory;

pub use format::{
    Event, Input, MAX_EVENTS, MAX_PUSH_FORCE, MAX_PUSH_STEPS, MAX_STEPS, ModelRefs, ModelRole,
    SCENARIO_VERSION, Scenario, ScopedRef, check_physics,
};
pub use model_ref::{FaultScope, ModelRef};
pub use models::{ModelNames, ModelSource, Models};
pub use replay_state::{Outcome, ReplayStatus};
pub use session::{DECIMATION, PUSH_FORCE, PUSH_STEPS, PushDirection, Session, StepReport};
pub use settings::{ControllerChoice, LabSettings};
pub use sudden::{SuddenFault, SuddenPhase};

/// Why a scenario cannot be read or replayed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ScenarioError {
    #[error("this scenario is of format version {0}; this build reads version {SCENARIO_VERSION}")]
    Version(u64),
    #[error("not a valid scenario: {0}")]
    Malformed(String),
    #[error("the link's scenario is {0}")]
    Link(String),
    #[error("the link has no scenario (expected #scenario=…)")]
    NoScenario,
    #[error("the scenario needs model {model}, which cannot be had: {why}")]
    Model { model: String, why: String },
    #[error("the scenario's controller cannot start: {0}")]
    Controller(String),
    #[error("cannot write the trajectory: {0}")]
    Write(String),
}
