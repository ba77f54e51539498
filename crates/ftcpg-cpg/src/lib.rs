//! The fault-tolerant CPG of FT-CPG (eqs. 1–10): oscillators, gait couplings, foot targets.
//!
//! [`CpgParams`] holds every parameter of the equations with the paper's values as defaults,
//! [`Oscillators`] integrates eqs. (1)–(3) driven by the clipped intrinsic amplitudes and
//! frequencies of eqs. (4)–(6) ([`Drive`]), and [`foot_targets`] / [`joint_targets`] map the
//! oscillator state to feet (eqs. 7–9) and joint targets (eq. 10).

mod drive;
mod feet;
mod gait;
mod open_loop;
mod oscillator;
mod params;

pub use drive::{Drive, Modulation};
pub use feet::{FootTargets, foot_targets, joint_targets};
pub use gait::Gait;
pub use open_loop::OpenLoopGait;
pub use oscillator::{CPG_STATE_DIM, Oscillators};
pub use params::{CpgParams, ParamError};
