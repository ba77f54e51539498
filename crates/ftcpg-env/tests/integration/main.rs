//! The environment's contracts: the MDP and the sagittal mirror.
//!
//! One test binary per crate: each links the simulation, and linking is much of a cold build.

mod mdp;
mod mirror;
