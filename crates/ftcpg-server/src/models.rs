//! Model files: validating an upload against its kind, ONNX → NNEF with tract, and the
//! headline figures of a card.

use ftcpg_env::interface::PolicyInterface;
use ftcpg_robot::Leg;
use serde_json::Value;
use tract_onnx::prelude::*;

use crate::records::{ModelFigures, ModelKind};

pub use ftcpg_env::interface::{CARD_FILE, INTERFACE_FILE, NNEF_FILE, ONNX_FILE};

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
        ModelKind::Baseline => "healthy",
        other => other.as_str(),
    };
    let leg = leg
        .map(|l| l.parse::<Leg>())
        .transpose()
        .map_err(|e| e.to_string())?;
    let expected = PolicyInterface::expected(interface_kind, leg)
        .ok_or_else(|| format!("no policy interface is known for {} models", kind.as_str()))?;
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

/// The mean to 9 significant digits. Figures are stored as JSON, and serde_json parses a
/// 17-digit float up to one unit in the last place off (a restart changed 96.85185185185185
/// to …183); numbers of at most 15 digits parse back exactly.
fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
    (count > 0).then(|| {
        let m = sum / count as f64;
        format!("{m:.8e}").parse().unwrap_or(m)
    })
}

/// The evaluations the figures come from: the widest (most leg states; the latest of equals),
/// or for a π^f of any leg the widest of each leg evaluated.
fn widest_evaluations(card: &Value) -> Vec<&Value> {
    let Some(all) = card["evaluations"].as_array() else {
        return Vec::new();
    };
    let width = |e: &Value| e["report"]["states"].as_array().map_or(0, Vec::len);
    let widest_of = |leg: Option<&str>| {
        all.iter()
            .enumerate()
            .filter(|(_, e)| leg.is_none() || e["report"]["leg"].as_str() == leg)
            .max_by_key(|(i, e)| (width(e), *i))
            .map(|(_, e)| e)
    };
    if kind_of(card) == Some(ModelKind::FaultAnyLeg) {
        ["FL", "FR", "HL", "HR"]
            .into_iter()
            .filter_map(|leg| widest_of(Some(leg)))
            .collect()
    } else {
        widest_of(None).into_iter().collect()
    }
}

/// Survival and RMSE over the states of the card's widest evaluation (for a π^f of any leg,
/// over the states of each leg's widest, pooled: the mean of the legs when each has the same
/// states, as the server's `--states all` gives), accuracy from a discriminator's validation;
/// absent figures stay `None`.
pub fn figures_of(card: &Value) -> ModelFigures {
    let mut figures = ModelFigures::default();
    let evaluations = widest_evaluations(card);
    if let Some(last) = evaluations.last() {
        let states = || {
            evaluations
                .iter()
                .filter_map(|e| e["report"]["states"].as_array())
                .flatten()
        };
        let over = |key: &str| mean(states().filter_map(|state| state[key].as_f64()));
        figures.survival_pct = over("survival_pct");
        figures.rmse_avg = over("rmse_avg");
        figures.command = last["command"].as_str().map(str::to_owned);
    }
    if let Some(accuracy) = card["validation"]["settled_joint_accuracy"].as_array() {
        figures.joint_accuracy = mean(accuracy.iter().filter_map(Value::as_f64));
        figures.command = card["training"]["commands"][0].as_str().map(str::to_owned);
    }
    figures
}

/// The kind a card names (`ftcpg export` writes `healthy`, `fault`, `discriminator`, or for any
/// leg `fault_any_leg` and `discriminator_any_leg`).
pub fn kind_of(card: &Value) -> Option<ModelKind> {
    card["kind"].as_str().and_then(ModelKind::parse)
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
        let mut edited: Value = serde_json::from_slice(&fault_hr).unwrap();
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

    #[test]
    fn figures_survive_a_json_round_trip() {
        // The mean of these 27 survival rates is 96.85185185185185, which serde_json read
        // back as 96.85185185185183 after a server restart.
        let rates = [100.0; 22]
            .into_iter()
            .chain([95.0, 70.0, 75.0, 90.0, 85.0]);
        let m = mean(rates).unwrap();
        assert!((m - 96.851_851_851_851_85).abs() < 1e-6);
        let back: f64 = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(back.to_bits(), m.to_bits());
    }

    #[test]
    fn figures_come_from_the_last_evaluation_or_the_validation() {
        let card: Value = serde_json::from_slice(&shipped("fault_FL", CARD_FILE)).unwrap();
        let f = figures_of(&card);
        assert!(
            f.survival_pct.unwrap() > 99.0 && f.rmse_avg.unwrap() < 0.2,
            "{f:?}"
        );
        assert!(f.command.unwrap().contains("--states all"));
        let card: Value = serde_json::from_slice(&shipped("discriminator_FL", CARD_FILE)).unwrap();
        assert!(figures_of(&card).joint_accuracy.unwrap() > 0.95);
        assert_eq!(kind_of(&card), Some(ModelKind::Discriminator));
    }

    #[test]
    fn figures_of_a_policy_for_any_leg_average_its_legs() {
        let evaluation = |leg: &str, survival: &[f64]| {
            let states: Vec<Value> = survival
                .iter()
                .map(|s| serde_json::json!({ "survival_pct": s, "rmse_avg": 0.2 }))
                .collect();
            serde_json::json!({ "command": format!("eval --leg {leg}"),
                                "report": { "leg": leg, "states": states } })
        };
        let evaluations = vec![
            evaluation("FL", &[100.0, 100.0]),
            evaluation("FR", &[100.0, 90.0]),
            // A narrower evaluation of FR does not replace the wider one.
            evaluation("FR", &[0.0]),
            evaluation("HL", &[80.0, 100.0]),
            evaluation("HR", &[100.0, 100.0]),
        ];
        let mut card = serde_json::json!({ "kind": "fault_any_leg", "evaluations": evaluations });
        let f = figures_of(&card);
        assert_eq!(f.survival_pct, Some(96.25));
        assert_eq!(f.command.as_deref(), Some("eval --leg HR"));
        // One leg's π^f: its widest evaluation, the latest of equals.
        card["kind"] = "fault".into();
        assert_eq!(figures_of(&card).survival_pct, Some(100.0));
    }
}
