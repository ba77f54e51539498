//! Proximal policy optimisation, after rsl_rl.

mod algorithm;
mod config;
mod env;

pub use algorithm::{IterationStats, Ppo};
pub use config::{PpoConfig, PpoConfigError, Schedule};
pub use env::VecEnvironment;

#[cfg(test)]
mod point_mass_tests;
