//! Training runs for FT-CPG: the two phases, the leg-state curriculum, the discriminator, configs, checkpoints and export.

pub mod amend;
pub mod average;
pub mod checkpoint;
pub mod config;
pub mod config_error;
pub mod config_file;
pub mod curriculum;
pub mod discriminator;
pub mod estimated;
pub mod export;
mod metrics_file;
pub mod phase;
pub mod phase_error;
pub mod run_error;
pub mod runner;
pub mod smoke;
