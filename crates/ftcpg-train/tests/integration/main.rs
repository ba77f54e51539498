//! Training end to end in seconds: PPO, both phases, the discriminator, checkpoints and resume.
//!
//! One test binary per crate: each links the simulation, and linking is much of a cold build.

mod discriminator;
mod estimated_leg_state;
mod fault_phase;
mod run_resume;
