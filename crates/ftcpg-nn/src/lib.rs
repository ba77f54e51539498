//! Policies as NNEF: writing them (and ONNX) from trained weights, running them with tract.
//!
//! The browser and the native controllers load the same NNEF archive with `tract-nnef`; the
//! observation normalisation the trainer learned is part of the graph, so a model file is
//! everything a controller needs.

mod nnef;
#[cfg(feature = "onnx")]
mod onnx;
mod runtime;
mod weights;

pub use nnef::write_nnef;
#[cfg(feature = "onnx")]
pub use onnx::write_onnx;
pub use runtime::{Network, NnError};
pub use weights::{DenseLayer, MlpWeights};
