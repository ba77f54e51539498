//! Writes an [`MlpWeights`] as an NNEF archive (graph.nnef + tensor files in a tar).

use crate::dat;
use crate::runtime::NnError;
use crate::weights::MlpWeights;

pub(crate) fn tensor_bytes(data: &[f32], shape: &[usize]) -> Result<Vec<u8>, NnError> {
    dat::write_f32(data, shape).map_err(NnError::Export)
}

/// The NNEF graph text: normalisation, then `linear` / `elu` layers, batch size 1.
fn graph_text(w: &MlpWeights) -> String {
    let mut g = String::from("version 1.0;\n\ngraph network( input ) -> ( output )\n{\n");
    let n = w.input_dim();
    g += &format!("    input = external<scalar>(shape = [1, {n}]);\n");
    g += &format!("    obs_mean = variable<scalar>(shape = [1, {n}], label = 'obs_mean');\n");
    g += &format!("    obs_scale = variable<scalar>(shape = [1, {n}], label = 'obs_scale');\n");
    g += "    centered = sub(input, obs_mean);\n    scaled = mul(centered, obs_scale);\n";
    g += &format!(
        "    h = clamp(scaled, {:?}, {:?});\n",
        -w.input_clip, w.input_clip
    );
    let last = w.layers.len() - 1;
    let mut input = "h".to_owned();
    for (i, l) in w.layers.iter().enumerate() {
        g += &format!(
            "    w{i} = variable<scalar>(shape = [{}, {}], label = 'w{i}');\n",
            l.outputs, l.inputs
        );
        g += &format!(
            "    b{i} = variable<scalar>(shape = [1, {}], label = 'b{i}');\n",
            l.outputs
        );
        if i == last {
            g += &format!("    output = linear({input}, w{i}, b{i});\n");
        } else {
            g += &format!("    z{i} = linear({input}, w{i}, b{i});\n    a{i} = elu(z{i});\n");
            input = format!("a{i}");
        }
    }
    g += "}\n";
    g
}

/// The NNEF archive (an uncompressed tar) of the network, ready for [`crate::Network::from_nnef`].
pub fn write_nnef(w: &MlpWeights) -> Result<Vec<u8>, NnError> {
    w.validate().map_err(NnError::Export)?;
    let n = w.input_dim();
    let mut files: Vec<(String, Vec<u8>)> = vec![
        ("graph.nnef".into(), graph_text(w).into_bytes()),
        ("obs_mean.dat".into(), tensor_bytes(&w.input_mean, &[1, n])?),
        (
            "obs_scale.dat".into(),
            tensor_bytes(&w.input_scale, &[1, n])?,
        ),
    ];
    for (i, l) in w.layers.iter().enumerate() {
        files.push((
            format!("w{i}.dat"),
            tensor_bytes(&l.weight, &[l.outputs, l.inputs])?,
        ));
        files.push((format!("b{i}.dat"), tensor_bytes(&l.bias, &[1, l.outputs])?));
    }
    archive(files)
}

/// An uncompressed tar of `graph.nnef` and the tensor files, as tract reads it.
pub(crate) fn archive(files: Vec<(String, Vec<u8>)>) -> Result<Vec<u8>, NnError> {
    let mut tar = tar::Builder::new(Vec::new());
    for (name, bytes) in files {
        let mut header = tar::Header::new_gnu();
        header.set_size(bytes.len() as u64);
        header.set_mode(0o644);
        header.set_cksum();
        tar.append_data(&mut header, &name, bytes.as_slice())
            .map_err(|e| NnError::Export(e.to_string()))?;
    }
    tar.into_inner().map_err(|e| NnError::Export(e.to_string()))
}
