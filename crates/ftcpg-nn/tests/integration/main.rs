//! The exported graphs against the weights and against tract, the reference NNEF runtime.
//!
//! One test binary per crate: each links the simulation, and linking is much of a cold build.

mod common;
mod encoder;
mod parity;
mod tract_parity;
