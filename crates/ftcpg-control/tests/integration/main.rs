//! The controllers against the simulation: shapes, the open-loop CPG, FT-CPG and its pinned scenario.
//!
//! One test binary per crate: each links the simulation, and linking is much of a cold build.

mod controllers;
mod determinism;
mod ft_cpg;
