//! Training for FT-CPG: hand-written layers with analytic gradients, Adam, PPO, checkpoints.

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
pub mod nn;
pub mod phase;
pub mod phase_error;
pub mod ppo;
pub mod runner;
