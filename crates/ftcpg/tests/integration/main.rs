//! The `ftcpg` command line end to end: walk, train, export, eval and serve, run as a user runs them.
//!
//! One test binary per crate: each links the simulation, and linking is much of a cold build.

mod serve;
mod train_eval_cli;
mod walk;
