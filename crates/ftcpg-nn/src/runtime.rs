//! Runs an NNEF network with tract (natively and in wasm).

use std::sync::Arc;

use tract_nnef::prelude::*;

/// Why a model could not be written, loaded or run.
#[derive(Debug, thiserror::Error)]
pub enum NnError {
    #[error("cannot load the model: {0}")]
    Load(String),
    #[error("the model takes {expected} inputs, got {got}")]
    InputSize { expected: usize, got: usize },
    #[error("running the model failed: {0}")]
    Run(String),
    #[error("cannot export the model: {0}")]
    Export(String),
}

type Plan = Arc<TypedSimplePlan>;

/// A loaded, optimised network with one input row and one output row.
#[derive(Clone)]
pub struct Network {
    plan: Plan,
    input_dim: usize,
    output_dim: usize,
}

impl std::fmt::Debug for Network {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Network")
            .field("input_dim", &self.input_dim)
            .field("output_dim", &self.output_dim)
            .finish()
    }
}

fn fixed_dims(fact: &TypedFact) -> Option<Vec<usize>> {
    fact.shape.as_concrete().map(|s| s.to_vec())
}

impl Network {
    /// Loads an NNEF archive (tar or tar.gz bytes); the graph must map one [1, n] input to one
    /// [1, m] output.
    pub fn from_nnef(bytes: &[u8]) -> Result<Self, NnError> {
        let load = |e: TractError| NnError::Load(format!("{e:#}"));
        let model = tract_nnef::nnef()
            .model_for_read(&mut &bytes[..])
            .map_err(load)?;
        if model.inputs.len() != 1 || model.outputs.len() != 1 {
            return Err(NnError::Load(format!(
                "expected one input and one output, found {} and {}",
                model.inputs.len(),
                model.outputs.len()
            )));
        }
        let dims = |fact: TractResult<&TypedFact>, what: &str| -> Result<usize, NnError> {
            let fact = fact.map_err(load)?;
            match fixed_dims(fact).as_deref() {
                Some([1, n]) if fact.datum_type == f32::datum_type() => Ok(*n),
                _ => Err(NnError::Load(format!(
                    "the {what} must be f32 of shape [1, n], found {fact:?}"
                ))),
            }
        };
        let input_dim = dims(model.input_fact(0), "input")?;
        let output_dim = dims(model.output_fact(0), "output")?;
        let plan = model
            .into_optimized()
            .map_err(load)?
            .into_runnable()
            .map_err(load)?;
        Ok(Self {
            plan,
            input_dim,
            output_dim,
        })
    }

    pub fn input_dim(&self) -> usize {
        self.input_dim
    }

    pub fn output_dim(&self) -> usize {
        self.output_dim
    }

    /// One forward pass.
    pub fn run(&self, input: &[f32]) -> Result<Vec<f32>, NnError> {
        if input.len() != self.input_dim {
            return Err(NnError::InputSize {
                expected: self.input_dim,
                got: input.len(),
            });
        }
        let run = |e: TractError| NnError::Run(format!("{e:#}"));
        let tensor = Tensor::from_shape(&[1, self.input_dim], input).map_err(run)?;
        let outputs = self.plan.run(tvec!(tensor.into_tvalue())).map_err(run)?;
        let view = outputs[0].to_plain_array_view::<f32>().map_err(run)?;
        Ok(view.iter().copied().collect())
    }
}
