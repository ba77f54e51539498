//! Gradient learning for FT-CPG: layers with analytic gradients, Adam, and PPO over a batch of environments.
//!
//! Nothing here knows the phases, configs files or checkpoints of a training run (`ftcpg-train`):
//! [`nn`] is the maths of the networks the paper trains (MLP actor-critic, the discriminator's
//! Transformer encoder) and [`ppo`] steps any [`ppo::VecEnvironment`].

pub mod nn;
pub mod ppo;
