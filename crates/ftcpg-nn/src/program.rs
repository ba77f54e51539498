//! An NNEF graph compiled to a list of steps over [`Tensor`]s: the subset of NNEF (and of
//! tract's extensions) that MLP policies and the Transformer discriminator use.

use crate::ops::{Binary, Unary};
use crate::tensor::Tensor;

/// Where a step reads a tensor from.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Source {
    Input,
    Constant(usize),
    Step(usize),
}

#[derive(Clone, Debug)]
pub(crate) enum Op {
    Binary(Binary),
    Unary(Unary),
    Select,
    Clamp,
    MatMul {
        transpose_a: bool,
        transpose_b: bool,
    },
    /// NNEF's `linear(x, filter, bias)`; `transposed` when the constant filter [out, in] was
    /// stored as [in, out] at load time, for the faster row-by-row product.
    Linear {
        transposed: bool,
    },
    Reshape(Vec<usize>),
    Transpose(Vec<usize>),
    Reduce {
        axes: Vec<usize>,
        mean: bool,
    },
    Softmax(usize),
    LayerNorm {
        axis: i64,
        eps: f32,
    },
}

#[derive(Clone, Debug)]
pub(crate) struct Step {
    pub op: Op,
    pub inputs: Vec<Source>,
}

/// A runnable graph with one input and one output.
#[derive(Clone, Debug)]
pub(crate) struct Program {
    pub input_shape: Vec<usize>,
    pub constants: Vec<Tensor>,
    pub steps: Vec<Step>,
    pub output: Source,
    /// Found while compiling, from the trial run on a zero input.
    pub output_shape: Vec<usize>,
}

impl Program {
    pub fn input_shape(&self) -> &[usize] {
        &self.input_shape
    }

    pub fn read<'v>(&'v self, s: Source, input: &'v Tensor, values: &'v [Tensor]) -> &'v Tensor {
        match s {
            Source::Input => input,
            Source::Constant(c) => &self.constants[c],
            Source::Step(k) => &values[k],
        }
    }

    pub fn run(&self, input: &Tensor) -> Result<Tensor, String> {
        let mut values: Vec<Tensor> = Vec::with_capacity(self.steps.len());
        for step in &self.steps {
            let x: Vec<&Tensor> = step
                .inputs
                .iter()
                .map(|s| self.read(*s, input, &values))
                .collect();
            let value = apply(&step.op, &x)?;
            values.push(value);
        }
        Ok(self.read(self.output, input, &values).clone())
    }
}

pub(crate) fn apply(op: &Op, x: &[&Tensor]) -> Result<Tensor, String> {
    Ok(match op {
        Op::Binary(f) => f.apply(x[0], x[1])?,
        Op::Unary(f) => f.apply(x[0]),
        Op::Select => Tensor::select(x[0], x[1], x[2])?,
        Op::Clamp => Tensor::zip(&Tensor::zip(x[0], x[1], f32::max)?, x[2], f32::min)?,
        Op::MatMul {
            transpose_a,
            transpose_b,
        } => Tensor::matmul(x[0], x[1], *transpose_a, *transpose_b)?,
        Op::Linear { transposed } => {
            let product = Tensor::matmul(x[0], x[1], false, !transposed)?;
            Binary::Add.apply(&product, x[2])?
        }
        Op::Reshape(shape) => x[0].reshape(shape.clone())?,
        Op::Transpose(axes) => x[0].transpose(axes)?,
        Op::Reduce { axes, mean } => {
            let mut t = x[0].clone();
            for &axis in axes {
                t = t.reduce(axis, *mean)?;
            }
            t
        }
        Op::Softmax(axis) => x[0].softmax(*axis)?,
        Op::LayerNorm { axis, eps } => {
            let rank = x[0].shape.len() as i64;
            let axis = if *axis < 0 { axis + rank } else { *axis };
            x[0].layer_norm(
                usize::try_from(axis).map_err(|_| "bad layer norm axis")?,
                *eps,
            )?
        }
    })
}
