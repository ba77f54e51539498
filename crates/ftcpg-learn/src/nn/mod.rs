//! Hand-written layers with analytic gradients, on `gemm`.

pub mod actor_critic;
pub mod adam;
pub mod encoder;
mod encoder_backward;
pub mod layers;
pub mod matmul;
pub mod mlp;
pub mod normalizer;

pub use actor_critic::{ActorCritic, Gradients, LossCoefficients, LossStats, PpoBatch};
pub use adam::{Adam, clip_grad_norm};
pub use encoder::{Encoder, EncoderCache, EncoderShape};
pub use mlp::{Mlp, MlpCache};
pub use normalizer::Normalizer;
