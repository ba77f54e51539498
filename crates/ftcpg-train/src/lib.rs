//! Training for FT-CPG: hand-written layers with analytic gradients, Adam, PPO, checkpoints.

pub mod nn;
pub mod ppo;
