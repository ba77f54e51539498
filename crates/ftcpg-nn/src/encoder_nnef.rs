//! Writes an [`EncoderWeights`] as an NNEF archive: one [1, steps × features] input row, one
//! [1, classes] output row, so [`crate::Network`] runs it like the policies.

use std::fmt::Write;

use crate::encoder::{EncoderWeights, LAYER_NORM_EPSILON};
use crate::nnef::{archive, tensor_bytes};
use crate::runtime::NnError;
use crate::weights::DenseLayer;

/// Variables of the graph: (label, shape, values).
fn variables(w: &EncoderWeights) -> Vec<(String, Vec<usize>, &[f32])> {
    let (f, d) = (w.features(), w.width());
    let mut v: Vec<(String, Vec<usize>, &[f32])> = vec![
        ("obs_mean".into(), vec![1, f], &w.input_mean),
        ("obs_scale".into(), vec![1, f], &w.input_scale),
        ("position".into(), vec![w.steps, d], &w.position),
        ("norm1_gain".into(), vec![1, d], &w.norm1.gain),
        ("norm1_bias".into(), vec![1, d], &w.norm1.bias),
        ("norm2_gain".into(), vec![1, d], &w.norm2.gain),
        ("norm2_bias".into(), vec![1, d], &w.norm2.bias),
    ];
    let dense: [(&str, &DenseLayer); 8] = [
        ("embed", &w.embed),
        ("query", &w.query),
        ("key", &w.key),
        ("value", &w.value),
        ("attention_out", &w.attention_out),
        ("feed_forward1", &w.feed_forward1),
        ("feed_forward2", &w.feed_forward2),
        ("head", &w.head),
    ];
    for (name, l) in dense {
        v.push((format!("{name}_w"), vec![l.outputs, l.inputs], &l.weight));
        v.push((format!("{name}_b"), vec![1, l.outputs], &l.bias));
    }
    v
}

/// LayerNorm over the last axis of `input` with the variables `{n}_gain` and `{n}_bias`.
fn layer_norm(lines: &mut Vec<String>, input: &str, n: &str, out: &str) {
    lines.extend([
        format!("{n}_mean = mean_reduce({input}, axes = [1])"),
        format!("{n}_centered = sub({input}, {n}_mean)"),
        format!("{n}_squares = square({n}_centered)"),
        format!("{n}_var = mean_reduce({n}_squares, axes = [1])"),
        format!("{n}_shifted = add({n}_var, {LAYER_NORM_EPSILON:?})"),
        format!("{n}_inv = rsqrt({n}_shifted)"),
        format!("{n}_unit = mul({n}_centered, {n}_inv)"),
        format!("{n}_scaled = mul({n}_unit, {n}_gain)"),
        format!("{out} = add({n}_scaled, {n}_bias)"),
    ]);
}

fn graph_text(w: &EncoderWeights) -> String {
    let (t, f, d, h) = (w.steps, w.features(), w.width(), w.heads);
    let dh = d / h;
    let mut lines = vec![format!("input = external<scalar>(shape = [1, {}])", t * f)];
    for (label, shape, _) in variables(w) {
        lines.push(format!(
            "{label} = variable<scalar>(shape = {shape:?}, label = '{label}')"
        ));
    }
    lines.extend([
        format!("tokens = reshape(input, shape = [{t}, {f}])"),
        "centered = sub(tokens, obs_mean)".into(),
        "scaled = mul(centered, obs_scale)".into(),
        format!("x = clamp(scaled, {:?}, {:?})", -w.input_clip, w.input_clip),
        "embedded = linear(x, embed_w, embed_b)".into(),
        "h0 = add(embedded, position)".into(),
    ]);
    for name in ["query", "key", "value"] {
        lines.extend([
            format!("{name} = linear(h0, {name}_w, {name}_b)"),
            format!("{name}_split = reshape({name}, shape = [{t}, {h}, {dh}])"),
            format!("{name}_heads = transpose({name}_split, axes = [1, 0, 2])"),
        ]);
    }
    lines.extend([
        "products = matmul(query_heads, key_heads, transposeA = false, transposeB = true)".into(),
        format!("scores = mul(products, {:?})", 1.0 / (dh as f32).sqrt()),
        "attention = softmax(scores, axes = [2])".into(),
        "context = matmul(attention, value_heads, transposeA = false, transposeB = false)".into(),
        "context_tokens = transpose(context, axes = [1, 0, 2])".into(),
        format!("merged = reshape(context_tokens, shape = [{t}, {d}])"),
        "attended = linear(merged, attention_out_w, attention_out_b)".into(),
        "r1 = add(h0, attended)".into(),
    ]);
    layer_norm(&mut lines, "r1", "norm1", "h1");
    lines.extend([
        "ff = linear(h1, feed_forward1_w, feed_forward1_b)".into(),
        "ff_active = relu(ff)".into(),
        "ff_out = linear(ff_active, feed_forward2_w, feed_forward2_b)".into(),
        "r2 = add(h1, ff_out)".into(),
    ]);
    layer_norm(&mut lines, "r2", "norm2", "h2");
    lines.extend([
        "pooled = mean_reduce(h2, axes = [0])".into(),
        "output = linear(pooled, head_w, head_b)".into(),
    ]);
    let mut g = String::from("version 1.0;\n\ngraph network( input ) -> ( output )\n{\n");
    for l in lines {
        let _ = writeln!(g, "    {l};");
    }
    g.push_str("}\n");
    g
}

/// The NNEF archive of the encoder, ready for [`crate::Network::from_nnef`].
pub fn write_encoder_nnef(w: &EncoderWeights) -> Result<Vec<u8>, NnError> {
    w.validate().map_err(NnError::Export)?;
    let mut files = vec![("graph.nnef".to_owned(), graph_text(w).into_bytes())];
    for (label, shape, values) in variables(w) {
        files.push((format!("{label}.dat"), tensor_bytes(values, &shape)?));
    }
    archive(files)
}
