//! Helpers shared by the export tests.

/// A small deterministic generator so the tests need no dependencies.
pub fn values(n: usize, seed: u32, scale: f32) -> Vec<f32> {
    let mut s = seed.wrapping_mul(2_654_435_761).wrapping_add(1);
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            scale * ((s as f32 / u32::MAX as f32) * 2.0 - 1.0)
        })
        .collect()
}

/// Runs a tract model on `rows` rows of `width` inputs.
pub fn run_tract(model: tract_onnx::prelude::TypedModel, rows: usize, x: &[f32]) -> Vec<f32> {
    use tract_onnx::prelude::*;
    let plan = model.into_optimized().unwrap().into_runnable().unwrap();
    let input = Tensor::from_shape(&[rows, x.len() / rows], x).unwrap();
    let out = plan.run(tvec!(input.into_tvalue())).unwrap();
    out[0]
        .to_plain_array_view::<f32>()
        .unwrap()
        .iter()
        .copied()
        .collect()
}

/// Runs ONNX bytes in tract-onnx on `rows` rows of `width` inputs.
#[cfg(feature = "onnx")]
pub fn run_onnx(bytes: &[u8], rows: usize, width: usize, x: &[f32]) -> Vec<f32> {
    use tract_onnx::prelude::*;
    let model = onnx()
        .model_for_read(&mut &bytes[..])
        .unwrap()
        .with_input_fact(0, f32::fact([rows, width]).into())
        .unwrap()
        .into_typed()
        .unwrap();
    run_tract(model, rows, x)
}
