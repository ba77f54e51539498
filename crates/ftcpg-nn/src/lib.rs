//! Policies and the leg-state discriminator as NNEF: writing them (and ONNX) from trained weights, running them with tract.
//!
//! The browser and the native controllers load the same NNEF archive with `tract-nnef`; the
//! observation normalisation the trainer learned is part of the graph, so a model file is
//! everything a controller needs.

mod encoder;
mod encoder_nnef;
#[cfg(feature = "onnx")]
mod encoder_onnx;
mod nnef;
#[cfg(feature = "onnx")]
mod onnx;
mod runtime;
mod weights;

pub use encoder::{EncoderWeights, LAYER_NORM_EPSILON, LayerNormWeights};
pub use encoder_nnef::write_encoder_nnef;
#[cfg(feature = "onnx")]
pub use encoder_onnx::write_encoder_onnx;
pub use nnef::write_nnef;
#[cfg(feature = "onnx")]
pub use onnx::write_onnx;
pub use runtime::{Network, NnError};
pub use weights::{DenseLayer, MlpWeights};
