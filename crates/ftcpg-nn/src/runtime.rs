//! Loads an NNEF archive and runs it with our own interpreter ([`crate::tensor`]): the same
//! bits natively and in wasm, where tract's kernels differ per CPU (FMA, SIMD widths).

use std::collections::HashMap;
use std::io::Read;
use std::sync::Arc;

use crate::program::Program;
use crate::tensor::Tensor;
use crate::{dat, nnef_text};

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

/// A loaded network with one input row and one output row.
#[derive(Clone)]
pub struct Network {
    program: Arc<Program>,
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

/// The files of a tar archive, gzipped or not, by name without a leading `./`.
fn archive_files(bytes: &[u8]) -> Result<HashMap<String, Vec<u8>>, String> {
    let plain;
    let tar_bytes = if bytes.starts_with(&[0x1f, 0x8b]) {
        let mut out = Vec::new();
        flate2::read::GzDecoder::new(bytes)
            .read_to_end(&mut out)
            .map_err(|e| format!("bad gzip: {e}"))?;
        plain = out;
        &plain[..]
    } else {
        bytes
    };
    let mut files = HashMap::new();
    let mut archive = tar::Archive::new(tar_bytes);
    for entry in archive
        .entries()
        .map_err(|e| format!("not a tar archive: {e}"))?
    {
        let mut entry = entry.map_err(|e| format!("bad tar entry: {e}"))?;
        let name = entry
            .path()
            .map_err(|e| format!("bad tar entry: {e}"))?
            .to_string_lossy()
            .trim_start_matches("./")
            .to_owned();
        let mut data = Vec::new();
        entry
            .read_to_end(&mut data)
            .map_err(|e| format!("cannot read {name}: {e}"))?;
        files.insert(name, data);
    }
    Ok(files)
}

fn load(bytes: &[u8]) -> Result<Program, String> {
    let files = archive_files(bytes)?;
    let text = files
        .get("graph.nnef")
        .ok_or("the archive has no graph.nnef")?;
    let text = std::str::from_utf8(text).map_err(|_| "graph.nnef is not UTF-8")?;
    let graph = nnef_text::parse(text)?;
    let variable = |label: &str| {
        let file = files
            .get(&format!("{label}.dat"))
            .ok_or(format!("the archive has no {label}.dat"))?;
        let (shape, data) = dat::read_f32(file).map_err(|e| format!("{label}.dat: {e}"))?;
        Tensor::new(shape, data)
    };
    Program::compile(&graph, &variable)
}

impl Network {
    /// Loads an NNEF archive (tar or tar.gz bytes); the graph must map one [1, n] input to one
    /// [1, m] output.
    pub fn from_nnef(bytes: &[u8]) -> Result<Self, NnError> {
        let program = load(bytes).map_err(NnError::Load)?;
        let input_dim = match program.input_shape() {
            [1, n] => *n,
            s => {
                return Err(NnError::Load(format!(
                    "the input must be of shape [1, n], found {s:?}"
                )));
            }
        };
        let output_dim = match program.output_shape.as_slice() {
            [1, m] => *m,
            s => {
                return Err(NnError::Load(format!(
                    "the output must be of shape [1, m], found {s:?}"
                )));
            }
        };
        Ok(Self {
            program: Arc::new(program),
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
        let tensor = Tensor::new(vec![1, self.input_dim], input.to_vec()).map_err(NnError::Run)?;
        Ok(self.program.run(&tensor).map_err(NnError::Run)?.data)
    }
}
