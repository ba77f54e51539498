//! Writes an [`MlpWeights`] as ONNX (opset 17) for other runtimes, with a dynamic batch size.

use prost::Message;
use tract_onnx::pb::{
    AttributeProto, GraphProto, ModelProto, NodeProto, OperatorSetIdProto, TensorProto,
    TensorShapeProto, TypeProto, ValueInfoProto, attribute_proto::AttributeType,
    tensor_proto::DataType, tensor_shape_proto, type_proto,
};

use crate::runtime::NnError;
use crate::weights::MlpWeights;

pub(crate) fn initializer(name: &str, dims: &[usize], data: &[f32]) -> TensorProto {
    TensorProto {
        name: name.into(),
        dims: dims.iter().map(|d| *d as i64).collect(),
        data_type: DataType::Float as i32,
        float_data: data.to_vec(),
        ..Default::default()
    }
}

pub(crate) fn node(
    op: &str,
    inputs: &[&str],
    output: &str,
    attribute: Vec<AttributeProto>,
) -> NodeProto {
    NodeProto {
        op_type: op.into(),
        name: output.into(),
        input: inputs.iter().map(|s| s.to_string()).collect(),
        output: vec![output.into()],
        attribute,
        ..Default::default()
    }
}

fn batch_value(name: &str, width: usize) -> ValueInfoProto {
    let dim = |value| tensor_shape_proto::Dimension {
        value: Some(value),
        ..Default::default()
    };
    ValueInfoProto {
        name: name.into(),
        r#type: Some(TypeProto {
            value: Some(type_proto::Value::TensorType(type_proto::Tensor {
                elem_type: DataType::Float as i32,
                shape: Some(TensorShapeProto {
                    dim: vec![
                        dim(tensor_shape_proto::dimension::Value::DimParam(
                            "batch".into(),
                        )),
                        dim(tensor_shape_proto::dimension::Value::DimValue(width as i64)),
                    ],
                }),
            })),
            ..Default::default()
        }),
        ..Default::default()
    }
}

/// The ONNX model bytes: input `obs` [batch, n], output `output` [batch, m].
pub fn write_onnx(w: &MlpWeights) -> Result<Vec<u8>, NnError> {
    w.validate().map_err(NnError::Export)?;
    let n = w.input_dim();
    let mut init = vec![
        initializer("obs_mean", &[n], &w.input_mean),
        initializer("obs_scale", &[n], &w.input_scale),
        initializer("clip_min", &[], &[-w.input_clip]),
        initializer("clip_max", &[], &[w.input_clip]),
    ];
    let mut nodes = vec![
        node("Sub", &["obs", "obs_mean"], "centered", vec![]),
        node("Mul", &["centered", "obs_scale"], "scaled", vec![]),
        node("Clip", &["scaled", "clip_min", "clip_max"], "h", vec![]),
    ];
    let trans_b = AttributeProto {
        name: "transB".into(),
        r#type: AttributeType::Int as i32,
        i: 1,
        ..Default::default()
    };
    let last = w.layers.len() - 1;
    let mut input = "h".to_owned();
    for (i, l) in w.layers.iter().enumerate() {
        let (wn, bn) = (format!("w{i}"), format!("b{i}"));
        init.push(initializer(&wn, &[l.outputs, l.inputs], &l.weight));
        init.push(initializer(&bn, &[l.outputs], &l.bias));
        let z = if i == last {
            "output".to_owned()
        } else {
            format!("z{i}")
        };
        nodes.push(node("Gemm", &[&input, &wn, &bn], &z, vec![trans_b.clone()]));
        if i < last {
            let a = format!("a{i}");
            nodes.push(node("Elu", &[&z], &a, vec![]));
            input = a;
        }
    }
    Ok(model_bytes("policy", nodes, init, n, w.output_dim()))
}

pub(crate) fn model_bytes(
    name: &str,
    nodes: Vec<NodeProto>,
    initializer: Vec<TensorProto>,
    inputs: usize,
    outputs: usize,
) -> Vec<u8> {
    let model = ModelProto {
        ir_version: 8,
        producer_name: "ftcpg".into(),
        producer_version: env!("CARGO_PKG_VERSION").into(),
        opset_import: vec![OperatorSetIdProto {
            domain: String::new(),
            version: 17,
        }],
        graph: Some(GraphProto {
            name: name.into(),
            node: nodes,
            initializer,
            input: vec![batch_value("obs", inputs)],
            output: vec![batch_value("output", outputs)],
            ..Default::default()
        }),
        ..Default::default()
    };
    model.encode_to_vec()
}
