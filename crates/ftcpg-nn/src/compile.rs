//! Compiling a parsed NNEF graph into a [`Program`]: names resolved to sources, attributes
//! read and checked, shapes found by running each step once on a zero input.

use std::collections::HashMap;

use crate::attributes::{flag, indices, literal, number, reshaped};
use crate::nnef_text::{Assignment, GraphText, Value};
use crate::ops::{Binary, Unary};
use crate::program::{Op, Program, Source, Step, apply};
use crate::tensor::Tensor;

struct Builder<'a> {
    names: HashMap<String, Source>,
    shapes: HashMap<String, Vec<usize>>,
    program: Program,
    /// Each step's value on a zero input, for the shapes that later steps need.
    trial: Vec<Tensor>,
    variables: &'a dyn Fn(&str) -> Result<Tensor, String>,
}

impl Builder<'_> {
    fn source(&mut self, v: &Value) -> Result<Source, String> {
        match v {
            Value::Name(n) => self
                .names
                .get(n)
                .copied()
                .ok_or(format!("`{n}` is used before it is defined")),
            v => {
                self.program.constants.push(literal(v)?);
                Ok(Source::Constant(self.program.constants.len() - 1))
            }
        }
    }

    fn shape_of(&self, v: &Value) -> Result<Vec<usize>, String> {
        match v {
            Value::Name(n) => self
                .shapes
                .get(n)
                .cloned()
                .ok_or(format!("`{n}` is undefined")),
            v => Ok(literal(v)?.shape),
        }
    }

    fn operation(&self, a: &Assignment, op: &str) -> Result<Op, String> {
        if let Some(f) = Binary::named(op) {
            return Ok(Op::Binary(f));
        }
        if let Some(f) = Unary::named(op) {
            return Ok(Op::Unary(f));
        }
        let input_shape = || {
            a.args
                .first()
                .map(|v| self.shape_of(v))
                .ok_or(format!("`{op}` needs an input"))?
        };
        let axis = |name: &str| -> Result<usize, String> {
            match indices(a, name)?.as_slice() {
                [axis] => Ok(*axis),
                _ => Err(format!("`{op}` over several axes is not supported")),
            }
        };
        Ok(match op {
            "select" => Op::Select,
            "clamp" => Op::Clamp,
            "matmul" => Op::MatMul {
                transpose_a: flag(a, "transposeA")?,
                transpose_b: flag(a, "transposeB")?,
            },
            "linear" => Op::Linear { transposed: false },
            "reshape" => Op::Reshape(reshaped(&input_shape()?, a)?),
            "transpose" => Op::Transpose(indices(a, "axes")?),
            "squeeze" | "unsqueeze" => {
                let mut shape = input_shape()?;
                let mut axes = indices(a, "axes")?;
                axes.sort_unstable();
                for &ax in &axes {
                    if op == "unsqueeze" && ax <= shape.len() {
                        shape.insert(ax, 1);
                    } else if op == "squeeze" {
                        // Removing in ascending order shifts the later axes down.
                        let at = ax - axes.iter().take_while(|b| **b < ax).count();
                        if shape.get(at) != Some(&1) {
                            return Err(format!("cannot squeeze axis {ax} of {shape:?}"));
                        }
                        shape.remove(at);
                    } else {
                        return Err(format!("cannot unsqueeze axis {ax}"));
                    }
                }
                Op::Reshape(shape)
            }
            "sum_reduce" | "mean_reduce" => Op::Reduce {
                axes: indices(a, "axes")?,
                mean: op == "mean_reduce" || flag(a, "normalize")?,
            },
            "softmax" => Op::Softmax(axis("axes")?),
            "tract_core_layer_norm" => Op::LayerNorm {
                axis: number(a, "axis", -1.0)? as i64,
                eps: number(a, "eps", 1e-5)? as f32,
            },
            _ => return Err(format!("the NNEF operation `{op}` is not supported")),
        })
    }

    /// A product with a constant [out, in] matrix reads it as stored [in, out]: the product
    /// then runs along contiguous rows of outputs, which vectorises without reordering sums.
    fn pretranspose(&mut self, op: Op, inputs: &mut [Source]) -> Result<Op, String> {
        let (Op::Linear { .. }
        | Op::MatMul {
            transpose_b: true, ..
        }) = op
        else {
            return Ok(op);
        };
        let Some(&Source::Constant(c)) = inputs.get(1) else {
            return Ok(op);
        };
        let filter = &self.program.constants[c];
        let rank = filter.shape.len();
        if rank < 2 {
            return Ok(op);
        }
        let mut axes: Vec<usize> = (0..rank).collect();
        axes.swap(rank - 2, rank - 1);
        let transposed = filter.transpose(&axes)?;
        self.program.constants.push(transposed);
        inputs[1] = Source::Constant(self.program.constants.len() - 1);
        Ok(match op {
            Op::MatMul { transpose_a, .. } => Op::MatMul {
                transpose_a,
                transpose_b: false,
            },
            _ => Op::Linear { transposed: true },
        })
    }

    fn assign(&mut self, a: &Assignment, graph_input: &str) -> Result<(), String> {
        let source = match a.op.as_deref() {
            None => match &a.args[0] {
                Value::Name(n) => {
                    let s = self
                        .names
                        .get(n)
                        .copied()
                        .ok_or(format!("`{n}` is undefined"))?;
                    self.shapes.insert(a.target.clone(), self.shapes[n].clone());
                    s
                }
                v => {
                    let t = literal(v)?;
                    self.shapes.insert(a.target.clone(), t.shape.clone());
                    self.program.constants.push(t);
                    Source::Constant(self.program.constants.len() - 1)
                }
            },
            Some("external") => {
                if a.target != graph_input {
                    return Err(format!(
                        "`{}` is an external that is not the graph's input",
                        a.target
                    ));
                }
                self.program.input_shape = indices(a, "shape")?;
                self.shapes
                    .insert(a.target.clone(), self.program.input_shape.clone());
                Source::Input
            }
            Some("variable") => {
                let Some(Value::Text(label)) = a.attribute("label") else {
                    return Err(format!("variable `{}` has no label", a.target));
                };
                let t = (self.variables)(label)?;
                if t.shape != indices(a, "shape")? {
                    return Err(format!(
                        "variable `{label}` has shape {:?}, the graph says {:?}",
                        t.shape,
                        indices(a, "shape")?
                    ));
                }
                self.shapes.insert(a.target.clone(), t.shape.clone());
                self.program.constants.push(t);
                Source::Constant(self.program.constants.len() - 1)
            }
            Some(op) => {
                let op = self.operation(a, op)?;
                let mut inputs = a
                    .args
                    .iter()
                    .map(|v| self.source(v))
                    .collect::<Result<Vec<_>, _>>()?;
                let op = self.pretranspose(op, &mut inputs)?;
                let arity = match op {
                    Op::Binary(_) | Op::MatMul { .. } => 2,
                    Op::Select | Op::Clamp | Op::Linear { .. } => 3,
                    _ => 1,
                };
                if inputs.len() != arity {
                    return Err(format!(
                        "`{}` takes {arity} inputs, got {}",
                        a.target,
                        inputs.len()
                    ));
                }
                let zero = Tensor::new(
                    self.program.input_shape.clone(),
                    vec![0.0; self.program.input_shape.iter().product()],
                )?;
                let x: Vec<&Tensor> = inputs
                    .iter()
                    .map(|s| self.program.read(*s, &zero, &self.trial))
                    .collect();
                let value = apply(&op, &x)?;
                self.shapes.insert(a.target.clone(), value.shape.clone());
                self.trial.push(value);
                self.program.steps.push(Step { op, inputs });
                Source::Step(self.program.steps.len() - 1)
            }
        };
        if self.names.insert(a.target.clone(), source).is_some() {
            return Err(format!("`{}` is assigned twice", a.target));
        }
        Ok(())
    }
}

impl Program {
    /// Compiles `graph`, reading each variable's tensor through `variables(label)`.
    pub fn compile(
        graph: &GraphText,
        variables: &dyn Fn(&str) -> Result<Tensor, String>,
    ) -> Result<Self, String> {
        let ([input], [output]) = (graph.inputs.as_slice(), graph.outputs.as_slice()) else {
            return Err(format!(
                "expected one input and one output, found {} and {}",
                graph.inputs.len(),
                graph.outputs.len()
            ));
        };
        let mut b = Builder {
            names: HashMap::new(),
            shapes: HashMap::new(),
            program: Program {
                input_shape: Vec::new(),
                constants: Vec::new(),
                steps: Vec::new(),
                output: Source::Input,
                output_shape: Vec::new(),
            },
            trial: Vec::new(),
            variables,
        };
        for a in &graph.body {
            b.assign(a, input)
                .map_err(|e| format!("at `{}`: {e}", a.target))?;
        }
        b.program.output = *b
            .names
            .get(output)
            .ok_or(format!("the output `{output}` is never assigned"))?;
        b.program.output_shape = b
            .shapes
            .get(output)
            .cloned()
            .ok_or(format!("the output `{output}` has no known shape"))?;
        Ok(b.program)
    }
}
