//! Reading an NNEF assignment's literals and named attributes (`shape = [1, 73]`,
//! `transposeB = true`, `axes = [2]`) into the values a step needs.

use crate::nnef_text::{Assignment, Value};
use crate::tensor::Tensor;

fn numbers(
    v: &Value,
    shape: &mut Vec<usize>,
    depth: usize,
    out: &mut Vec<f32>,
) -> Result<(), String> {
    match v {
        Value::Number(x) => out.push(*x as f32),
        Value::Bool(b) => out.push(f32::from(u8::from(*b))),
        Value::Array(items) => {
            if shape.len() == depth {
                shape.push(items.len());
            } else if shape[depth] != items.len() {
                return Err("a literal array is ragged".into());
            }
            for item in items {
                numbers(item, shape, depth + 1, out)?;
            }
        }
        _ => return Err(format!("{v:?} is not a number")),
    }
    Ok(())
}

pub(crate) fn literal(v: &Value) -> Result<Tensor, String> {
    let (mut shape, mut data) = (Vec::new(), Vec::new());
    numbers(v, &mut shape, 0, &mut data)?;
    Tensor::new(shape, data)
}

fn integers(a: &Assignment, name: &str) -> Result<Vec<i64>, String> {
    match a.attribute(name) {
        Some(Value::Array(items)) => items
            .iter()
            .map(|i| match i {
                Value::Number(x) if x.fract() == 0.0 => Ok(*x as i64),
                _ => Err(format!("`{name}` must hold integers")),
            })
            .collect(),
        _ => Err(format!("`{}` needs `{name}`", a.target)),
    }
}

pub(crate) fn indices(a: &Assignment, name: &str) -> Result<Vec<usize>, String> {
    integers(a, name)?
        .into_iter()
        .map(|i| usize::try_from(i).map_err(|_| format!("`{name}` must not be negative")))
        .collect()
}

pub(crate) fn number(a: &Assignment, name: &str, default: f64) -> Result<f64, String> {
    match a.attribute(name) {
        None => Ok(default),
        Some(Value::Number(x)) => Ok(*x),
        Some(v) => Err(format!("`{name}` must be a number, found {v:?}")),
    }
}

pub(crate) fn flag(a: &Assignment, name: &str) -> Result<bool, String> {
    match a.attribute(name) {
        None => Ok(false),
        Some(Value::Bool(b)) => Ok(*b),
        Some(v) => Err(format!("`{name}` must be true or false, found {v:?}")),
    }
}

/// The shape a reshape produces from `from`: `shape` replaces the axes
/// [axis_start, axis_start + axis_count) (all of them by default); 0 keeps an axis, −1 infers it.
pub(crate) fn reshaped(from: &[usize], a: &Assignment) -> Result<Vec<usize>, String> {
    let spec = integers(a, "shape")?;
    let start = number(a, "axis_start", 0.0)? as usize;
    let count = match a.attribute("axis_count") {
        Some(_) => number(a, "axis_count", 0.0)? as usize,
        None => from.len().saturating_sub(start),
    };
    let end = start
        .checked_add(count)
        .filter(|e| *e <= from.len())
        .ok_or("reshape axes out of range")?;
    let span: usize = from[start..end].iter().product();
    let mut middle = Vec::new();
    let mut infer = None;
    for (i, d) in spec.iter().enumerate() {
        match *d {
            0 => middle.push(*from.get(start + i).ok_or("reshape keeps a missing axis")?),
            -1 if infer.is_none() => {
                infer = Some(i);
                middle.push(1);
            }
            d if d > 0 => middle.push(d as usize),
            _ => return Err(format!("bad reshape shape {spec:?}")),
        }
    }
    let known: usize = middle.iter().product();
    if let Some(i) = infer {
        if known == 0 || !span.is_multiple_of(known) {
            return Err(format!("cannot infer an axis of {spec:?} from {from:?}"));
        }
        middle[i] = span / known;
    }
    let mut shape = from[..start].to_vec();
    shape.extend(middle);
    shape.extend(&from[end..]);
    Ok(shape)
}
