//! Model files: validating an upload against its kind and its `policy.json`, and ONNX → NNEF
//! with tract.

use ftcpg_env::interface::PolicyInterface;
use ftcpg_robot::Leg;
use tract_onnx::prelude::*;

use crate::records::ModelKind;

pub use ftcpg_schema::files::{CARD_FILE, INTERFACE_FILE, NNEF_FILE, ONNX_FILE};

/// Checks that the controllers' runtime loads `nnef` and that it maps [1, n] → [1, m] with the kind's sizes.
pub fn validate_nnef(nnef: &[u8], kind: ModelKind) -> Result<(), String> {
    let network =
        ftcpg_nn::Network::from_nnef(nnef).map_err(|e| format!("not a usable NNEF model: {e}"))?;
    let (n, m) = kind.dims();
    let got = (network.input_dim(), network.output_dim());
    if got != (n, m) {
        return Err(format!(
            "a {} model maps {n} inputs to {m} outputs; this one maps {} to {}",
            kind.as_str(),
            got.0,
            got.1
        ));
    }
    // One forward pass: a graph can load and still fail to run.
    network
        .run(&vec![0.0; n])
        .map_err(|e| format!("the model does not run: {e}"))?;
    Ok(())
}

/// Checks a `policy.json` sent with a model against how this build runs a model of `kind`
/// (for `leg`): a network trained with another layout, joint order, gains or robot would
/// load and then walk wrongly.
pub fn check_interface(json: &[u8], kind: ModelKind, leg: Option<&str>) -> Result<(), String> {
    let given: PolicyInterface = serde_json::from_slice(json)
        .map_err(|e| format!("policy.json is not an ftcpg policy interface: {e}"))?;
    let interface_kind = match kind {
        // A baseline is a network of π^h's shape run by the healthy controller.
        ModelKind::Baseline => ModelKind::Healthy,
        other => other,
    };
    let leg = leg
        .map(|l| l.parse::<Leg>())
        .transpose()
        .map_err(|e| e.to_string())?;
    let expected = PolicyInterface::expected(interface_kind, leg);
    let differences = given.differences(&expected);
    if differences.is_empty() {
        return Ok(());
    }
    Err(format!(
        "policy.json does not match how ftcpg runs a {} model: {}",
        kind.as_str(),
        differences.join("; ")
    ))
}

/// Converts an ONNX model to an NNEF archive the browser's runtime loads, fixing its input to
/// [1, n] of the kind.
pub fn onnx_to_nnef(onnx: &[u8], kind: ModelKind) -> Result<Vec<u8>, String> {
    let fail = |e: TractError| format!("not a usable ONNX model: {e:#}");
    let (n, _) = kind.dims();
    let model = tract_onnx::onnx()
        .model_for_read(&mut &onnx[..])
        .map_err(fail)?;
    if model.inputs.len() != 1 || model.outputs.len() != 1 {
        return Err(format!(
            "not a usable ONNX model: expected one input and one output, found {} and {}",
            model.inputs.len(),
            model.outputs.len()
        ));
    }
    let typed = model
        .with_input_fact(0, f32::fact([1, n]).into())
        .and_then(|m| m.into_typed())
        .and_then(|m| m.into_decluttered())
        .map_err(fail)?;
    let mut nnef = Vec::new();
    tract_nnef::nnef()
        .write_to_tar(&typed, &mut nnef)
        .map_err(|e| format!("cannot write the model as NNEF: {e:#}"))?;
    Ok(nnef)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped(name: &str, file: &str) -> Vec<u8> {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/");
        std::fs::read(format!("{root}{name}/{file}")).unwrap()
    }

    #[test]
    fn shipped_models_validate_and_wrong_kinds_are_named() {
        validate_nnef(&shipped("healthy", NNEF_FILE), ModelKind::Healthy).unwrap();
        validate_nnef(
            &shipped("discriminator_FL", NNEF_FILE),
            ModelKind::Discriminator,
        )
        .unwrap();
        let e = validate_nnef(&shipped("healthy", NNEF_FILE), ModelKind::Fault).unwrap_err();
        assert!(
            e.contains("106 inputs to 24") && e.contains("73 to 12"),
            "{e}"
        );
        let nnef = shipped("healthy", NNEF_FILE);
        let e = validate_nnef(&nnef[..nnef.len() / 2], ModelKind::Healthy).unwrap_err();
        assert!(e.starts_with("not a usable NNEF model"), "{e}");
    }

    #[test]
    fn onnx_converts_to_an_nnef_that_computes_the_same() {
        for (name, kind) in [
            ("healthy", ModelKind::Healthy),
            ("fault_FL", ModelKind::Fault),
            ("discriminator_FL", ModelKind::Discriminator),
        ] {
            let converted = onnx_to_nnef(&shipped(name, ONNX_FILE), kind).unwrap();
            validate_nnef(&converted, kind).unwrap();
            let ours = ftcpg_nn::Network::from_nnef(&converted).unwrap();
            let theirs = ftcpg_nn::Network::from_nnef(&shipped(name, NNEF_FILE)).unwrap();
            let input: Vec<f32> = (0..kind.dims().0)
                .map(|i| (i as f32 * 0.37).sin())
                .collect();
            let (a, b) = (ours.run(&input).unwrap(), theirs.run(&input).unwrap());
            let diff = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f32::max);
            assert!(diff < 1e-4, "{name}: {diff}");
        }
        assert!(onnx_to_nnef(b"not onnx", ModelKind::Healthy).is_err());
    }

    #[test]
    fn a_shipped_policy_json_passes_and_one_for_another_model_says_why_not() {
        let fault_hr = shipped("fault_HR", INTERFACE_FILE);
        check_interface(&fault_hr, ModelKind::Fault, Some("HR")).unwrap();
        check_interface(
            &shipped("healthy", INTERFACE_FILE),
            ModelKind::Baseline,
            None,
        )
        .unwrap();
        let e = check_interface(&fault_hr, ModelKind::Fault, Some("FL")).unwrap_err();
        assert!(
            e.contains("leg: policy.json has \"HR\", ftcpg runs \"FL\""),
            "{e}"
        );
        let e = check_interface(&fault_hr, ModelKind::Healthy, None).unwrap_err();
        assert!(e.contains("kind:") && e.contains("input:"), "{e}");
        let mut edited: serde_json::Value = serde_json::from_slice(&fault_hr).unwrap();
        edited["pd"]["kp"] = 40.0.into();
        let e = check_interface(
            &serde_json::to_vec(&edited).unwrap(),
            ModelKind::Fault,
            Some("HR"),
        )
        .unwrap_err();
        assert!(e.contains("pd: policy.json has {\"kp\":40.0"), "{e}");
        let e = check_interface(b"{\"format\": 1", ModelKind::Fault, Some("HR")).unwrap_err();
        assert!(
            e.starts_with("policy.json is not an ftcpg policy interface"),
            "{e}"
        );
    }
}
