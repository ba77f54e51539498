//! Writes an [`EncoderWeights`] as ONNX (opset 17) with a dynamic batch: input `obs`
//! [batch, steps × features], output `output` [batch, classes].

use tract_onnx::pb::{
    AttributeProto, NodeProto, TensorProto, attribute_proto::AttributeType, tensor_proto::DataType,
};

use crate::encoder::{EncoderWeights, LAYER_NORM_EPSILON};
use crate::onnx::{initializer, model_bytes, node};
use crate::runtime::NnError;
use crate::weights::DenseLayer;

fn ints(name: &str, values: &[i64]) -> AttributeProto {
    AttributeProto {
        name: name.into(),
        r#type: AttributeType::Ints as i32,
        ints: values.to_vec(),
        ..Default::default()
    }
}

fn int(name: &str, value: i64) -> AttributeProto {
    AttributeProto {
        name: name.into(),
        r#type: AttributeType::Int as i32,
        i: value,
        ..Default::default()
    }
}

fn shape(name: &str, dims: &[i64]) -> TensorProto {
    TensorProto {
        name: name.into(),
        dims: vec![dims.len() as i64],
        data_type: DataType::Int64 as i32,
        int64_data: dims.to_vec(),
        ..Default::default()
    }
}

/// Nodes and initialisers, named as they are added.
#[derive(Default)]
struct Graph {
    nodes: Vec<NodeProto>,
    init: Vec<TensorProto>,
}

impl Graph {
    fn op(&mut self, op: &str, inputs: &[&str], output: &str, attributes: Vec<AttributeProto>) {
        self.nodes.push(node(op, inputs, output, attributes));
    }

    /// y = x · Wᵀ + b over the last axis (W is stored transposed for MatMul).
    fn dense(&mut self, name: &str, l: &DenseLayer, input: &str, output: &str) {
        let mut wt = vec![0.0; l.weight.len()];
        for o in 0..l.outputs {
            for i in 0..l.inputs {
                wt[i * l.outputs + o] = l.weight[o * l.inputs + i];
            }
        }
        let (w, b, product) = (
            format!("{name}_wt"),
            format!("{name}_b"),
            format!("{name}_product"),
        );
        self.init.push(initializer(&w, &[l.inputs, l.outputs], &wt));
        self.init.push(initializer(&b, &[l.outputs], &l.bias));
        self.op("MatMul", &[input, &w], &product, vec![]);
        self.op("Add", &[&product, &b], output, vec![]);
    }

    fn layer_norm(&mut self, n: &str, gain: &[f32], bias: &[f32], input: &str, output: &str) {
        let d = gain.len();
        let v = |s: &str| format!("{n}_{s}");
        self.init.push(initializer(&v("gain"), &[d], gain));
        self.init.push(initializer(&v("bias"), &[d], bias));
        let mean = || vec![ints("axes", &[-1]), int("keepdims", 1)];
        self.op("ReduceMean", &[input], &v("mean"), mean());
        self.op("Sub", &[input, &v("mean")], &v("centered"), vec![]);
        self.op(
            "Mul",
            &[&v("centered"), &v("centered")],
            &v("squares"),
            vec![],
        );
        self.op("ReduceMean", &[&v("squares")], &v("var"), mean());
        self.op("Add", &[&v("var"), "epsilon"], &v("shifted"), vec![]);
        self.op("Sqrt", &[&v("shifted")], &v("std"), vec![]);
        self.op("Div", &[&v("centered"), &v("std")], &v("unit"), vec![]);
        self.op("Mul", &[&v("unit"), &v("gain")], &v("scaled"), vec![]);
        self.op("Add", &[&v("scaled"), &v("bias")], output, vec![]);
    }
}

/// The ONNX model bytes of the encoder.
pub fn write_encoder_onnx(w: &EncoderWeights) -> Result<Vec<u8>, NnError> {
    w.validate().map_err(NnError::Export)?;
    let (t, f, d, h) = (
        w.steps as i64,
        w.features(),
        w.width() as i64,
        w.heads as i64,
    );
    let dh = d / h;
    let mut g = Graph::default();
    g.init.extend([
        initializer("obs_mean", &[f], &w.input_mean),
        initializer("obs_scale", &[f], &w.input_scale),
        initializer("clip_min", &[], &[-w.input_clip]),
        initializer("clip_max", &[], &[w.input_clip]),
        initializer("position", &[w.steps, w.width()], &w.position),
        initializer("epsilon", &[], &[LAYER_NORM_EPSILON]),
        initializer("score_scale", &[], &[1.0 / (dh as f32).sqrt()]),
        shape("tokens_shape", &[-1, t, f as i64]),
        shape("heads_shape", &[0, t, h, dh]),
        shape("merged_shape", &[0, t, d]),
    ]);
    g.op("Reshape", &["obs", "tokens_shape"], "tokens", vec![]);
    g.op("Sub", &["tokens", "obs_mean"], "centered", vec![]);
    g.op("Mul", &["centered", "obs_scale"], "scaled", vec![]);
    g.op("Clip", &["scaled", "clip_min", "clip_max"], "x", vec![]);
    g.dense("embed", &w.embed, "x", "embedded");
    g.op("Add", &["embedded", "position"], "h0", vec![]);
    for (name, l) in [("query", &w.query), ("key", &w.key), ("value", &w.value)] {
        g.dense(name, l, "h0", name);
        g.op(
            "Reshape",
            &[name, "heads_shape"],
            &format!("{name}_split"),
            vec![],
        );
        let perm = if name == "key" {
            [0, 2, 3, 1]
        } else {
            [0, 2, 1, 3]
        };
        g.op(
            "Transpose",
            &[&format!("{name}_split")],
            &format!("{name}_heads"),
            vec![ints("perm", &perm)],
        );
    }
    g.op("MatMul", &["query_heads", "key_heads"], "products", vec![]);
    g.op("Mul", &["products", "score_scale"], "scores", vec![]);
    g.op("Softmax", &["scores"], "attention", vec![int("axis", -1)]);
    g.op("MatMul", &["attention", "value_heads"], "context", vec![]);
    g.op(
        "Transpose",
        &["context"],
        "context_tokens",
        vec![ints("perm", &[0, 2, 1, 3])],
    );
    g.op(
        "Reshape",
        &["context_tokens", "merged_shape"],
        "merged",
        vec![],
    );
    g.dense("attention_out", &w.attention_out, "merged", "attended");
    g.op("Add", &["h0", "attended"], "r1", vec![]);
    g.layer_norm("norm1", &w.norm1.gain, &w.norm1.bias, "r1", "h1");
    g.dense("feed_forward1", &w.feed_forward1, "h1", "ff");
    g.op("Relu", &["ff"], "ff_active", vec![]);
    g.dense("feed_forward2", &w.feed_forward2, "ff_active", "ff_out");
    g.op("Add", &["h1", "ff_out"], "r2", vec![]);
    g.layer_norm("norm2", &w.norm2.gain, &w.norm2.bias, "r2", "h2");
    g.op(
        "ReduceMean",
        &["h2"],
        "pooled",
        vec![ints("axes", &[1]), int("keepdims", 0)],
    );
    g.dense("head", &w.head, "pooled", "output");
    Ok(model_bytes(
        "discriminator",
        g.nodes,
        g.init,
        w.input_dim(),
        w.output_dim(),
    ))
}
