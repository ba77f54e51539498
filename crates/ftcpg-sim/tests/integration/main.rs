//! The simulation: determinism, faults, random fault schedules and sensing.
//!
//! One test binary per crate: each links the simulation, and linking is much of a cold build.

mod common;
mod determinism;
mod faults;
mod schedules;
mod sensing;
