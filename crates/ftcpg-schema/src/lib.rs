//! The formats that the trainer, the command line, the server and the playground exchange: model kinds and their network sizes, model cards and their evaluations, the trainer's metrics lines, job records and progress events, and the files of model and run folders.
//!
//! Every type here is plain data with serde. A format is defined once, here, and each program
//! writes and reads it through these types rather than by JSON keys.

pub mod card;
pub mod eval;
pub mod files;
pub mod job;
pub mod kind;
pub mod metrics;

pub use card::{AveragedSnapshot, Evaluation, ModelCard, Training, TrainingLength, Upload};
pub use eval::{DiscriminatorReport, EvalReport, Fall, GroupResult, Recovery, StateResult};
pub use job::{
    ErrorBody, Health, JobRecord, JobStatus, ModelFigures, ModelRecord, ModelSource, NewJob, Preset,
};
pub use kind::{FaultOutputs, ModelKind};
pub use metrics::{IterationStats, LossStats, MetricsLine, MetricsPoint, StatusChange};
