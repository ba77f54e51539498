//! Dense f32 tensors and the operations our NNEF graphs use, each computed in one fixed order
//! with `libm` maths so that a network gives the same bits natively and in wasm.

use crate::kernels::{dot, rows_times_matrix};

/// Row-major values with their shape; booleans are 1.0 / 0.0.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Tensor {
    pub shape: Vec<usize>,
    pub data: Vec<f32>,
}

type OpResult = Result<Tensor, String>;

impl Tensor {
    pub fn new(shape: Vec<usize>, data: Vec<f32>) -> OpResult {
        if shape.iter().product::<usize>() != data.len() {
            return Err(format!("{} values do not fill shape {shape:?}", data.len()));
        }
        Ok(Self { shape, data })
    }

    #[cfg(test)]
    pub fn scalar(v: f32) -> Self {
        Self {
            shape: Vec::new(),
            data: vec![v],
        }
    }

    pub fn map(&self, f: impl Fn(f32) -> f32) -> Self {
        Self {
            shape: self.shape.clone(),
            data: self.data.iter().map(|v| f(*v)).collect(),
        }
    }

    fn strides(shape: &[usize]) -> Vec<usize> {
        let mut s = vec![1; shape.len()];
        for i in (0..shape.len().saturating_sub(1)).rev() {
            s[i] = s[i + 1] * shape[i + 1];
        }
        s
    }

    /// Offsets `Σ index_i · strides_i` of every index of `shape` in row-major order, counted
    /// like an odometer (no divisions: transposes and broadcasts are on every forward pass).
    fn walk(shape: &[usize], strides: &[usize]) -> Vec<usize> {
        let len: usize = shape.iter().product();
        let mut out = Vec::with_capacity(len);
        let mut index = vec![0; shape.len()];
        let mut at = 0;
        for _ in 0..len {
            out.push(at);
            for i in (0..shape.len()).rev() {
                index[i] += 1;
                at += strides[i];
                if index[i] < shape[i] {
                    break;
                }
                at -= strides[i] * shape[i];
                index[i] = 0;
            }
        }
        out
    }

    /// `self` read as `shape` (right-aligned, size-1 axes repeated): offsets into `self.data`
    /// for each element of a tensor of `shape`.
    fn broadcast_offsets(&self, shape: &[usize]) -> Result<Vec<usize>, String> {
        let pad = shape.len().checked_sub(self.shape.len()).ok_or("rank")?;
        let own = Self::strides(&self.shape);
        let strides: Vec<usize> = (0..shape.len())
            .map(|i| match i.checked_sub(pad) {
                Some(j) if self.shape[j] == shape[i] => Ok(own[j]),
                Some(j) if self.shape[j] == 1 => Ok(0),
                Some(_) => Err(()),
                None => Ok(0),
            })
            .collect::<Result<_, _>>()
            .map_err(|()| format!("shape {:?} does not broadcast to {shape:?}", self.shape))?;
        Ok(Self::walk(shape, &strides))
    }

    /// The shape `a` and `b` broadcast to (NumPy rules).
    fn broadcast_shape(a: &[usize], b: &[usize]) -> Result<Vec<usize>, String> {
        let rank = a.len().max(b.len());
        let dim = |s: &[usize], i: usize| (i + s.len()).checked_sub(rank).map_or(1, |j| s[j]);
        (0..rank)
            .map(|i| match (dim(a, i), dim(b, i)) {
                (x, y) if x == y || y == 1 => Ok(x),
                (1, y) => Ok(y),
                _ => Err(format!("shapes {a:?} and {b:?} do not broadcast")),
            })
            .collect()
    }

    /// Element-wise `f` over `a` and `b` broadcast together.
    pub fn zip(a: &Self, b: &Self, f: impl Fn(f32, f32) -> f32) -> OpResult {
        if a.shape == b.shape {
            let data = a.data.iter().zip(&b.data).map(|(x, y)| f(*x, *y)).collect();
            return Ok(Self {
                shape: a.shape.clone(),
                data,
            });
        }
        let shape = Self::broadcast_shape(&a.shape, &b.shape)?;
        if let (Some((da, ma)), Some((db, mb))) = (a.repeats_in(&shape), b.repeats_in(&shape)) {
            let len = shape.iter().product();
            // Spelled out, both sides are plain slices: the loop below vectorises.
            let (ea, eb) = (a.expand(da, ma, len), b.expand(db, mb, len));
            let data = ea.iter().zip(eb.iter()).map(|(x, y)| f(*x, *y)).collect();
            return Ok(Self { shape, data });
        }
        let (ia, ib) = (a.broadcast_offsets(&shape)?, b.broadcast_offsets(&shape)?);
        let data = ia
            .iter()
            .zip(&ib)
            .map(|(i, j)| f(a.data[*i], b.data[*j]))
            .collect();
        Ok(Self { shape, data })
    }

    /// The `len` values `data[(k / d) % m]` (see [`Self::repeats_in`]); borrowed when that is
    /// `data` itself.
    fn expand(&self, d: usize, m: usize, len: usize) -> std::borrow::Cow<'_, [f32]> {
        if d == 1 && m == len {
            return std::borrow::Cow::Borrowed(&self.data);
        }
        if len == 0 || d == 0 || m == 0 {
            return std::borrow::Cow::Owned(Vec::new());
        }
        let mut out = Vec::with_capacity(len);
        while out.len() < len {
            if d == 1 {
                out.extend_from_slice(&self.data[..m]);
            } else {
                for v in &self.data[..m] {
                    out.extend(std::iter::repeat_n(*v, d));
                }
            }
        }
        out.truncate(len);
        std::borrow::Cow::Owned(out)
    }

    /// When `self` broadcast to `shape` is one block of axes repeated (a bias row [1, n]
    /// over [m, n], a column [m, 1] over [m, n], a scalar): (d, m) such that element k of the
    /// broadcast reads `data[(k / d) % m]`.
    fn repeats_in(&self, shape: &[usize]) -> Option<(usize, usize)> {
        let pad = shape.len().checked_sub(self.shape.len())?;
        let dim = |i: usize| i.checked_sub(pad).map_or(1, |j| self.shape[j]);
        let block: Vec<usize> = (0..shape.len()).filter(|i| dim(*i) != 1).collect();
        let (Some(&first), Some(&last)) = (block.first(), block.last()) else {
            return Some((1, 1));
        };
        (first..=last)
            .all(|i| dim(i) == shape[i])
            .then(|| (shape[last + 1..].iter().product(), self.data.len()))
    }

    /// `cond ? a : b`, all three broadcast together.
    pub fn select(cond: &Self, a: &Self, b: &Self) -> OpResult {
        let shape =
            Self::broadcast_shape(&Self::broadcast_shape(&cond.shape, &a.shape)?, &b.shape)?;
        let (ic, ia, ib) = (
            cond.broadcast_offsets(&shape)?,
            a.broadcast_offsets(&shape)?,
            b.broadcast_offsets(&shape)?,
        );
        let data = (0..ic.len())
            .map(|k| {
                if cond.data[ic[k]] != 0.0 {
                    a.data[ia[k]]
                } else {
                    b.data[ib[k]]
                }
            })
            .collect();
        Ok(Self { shape, data })
    }

    pub fn reshape(&self, shape: Vec<usize>) -> OpResult {
        Self::new(shape, self.data.clone())
    }

    pub fn transpose(&self, axes: &[usize]) -> OpResult {
        let rank = self.shape.len();
        let mut seen = vec![false; rank];
        if axes.len() != rank
            || axes
                .iter()
                .any(|a| *a >= rank || std::mem::replace(&mut seen[*a], true))
        {
            return Err(format!("axes {axes:?} do not permute a rank-{rank} tensor"));
        }
        let shape: Vec<usize> = axes.iter().map(|a| self.shape[*a]).collect();
        let own = Self::strides(&self.shape);
        let strides: Vec<usize> = axes.iter().map(|a| own[*a]).collect();
        let data = Self::walk(&shape, &strides)
            .into_iter()
            .map(|at| self.data[at])
            .collect();
        Ok(Self { shape, data })
    }

    /// (outer, axis length, inner) for work along `axis`.
    fn around(&self, axis: usize) -> Result<(usize, usize, usize), String> {
        if axis >= self.shape.len() {
            return Err(format!("axis {axis} of a rank-{} tensor", self.shape.len()));
        }
        let outer = self.shape[..axis].iter().product();
        let inner = self.shape[axis + 1..].iter().product();
        Ok((outer, self.shape[axis], inner))
    }

    /// Sum (or mean) over `axis`, kept with size 1.
    pub fn reduce(&self, axis: usize, mean: bool) -> OpResult {
        let (outer, n, inner) = self.around(axis)?;
        let mut data = vec![0.0; outer * inner];
        for o in 0..outer {
            for i in 0..inner {
                let mut s = 0.0;
                for k in 0..n {
                    s += self.data[(o * n + k) * inner + i];
                }
                data[o * inner + i] = if mean { s / n as f32 } else { s };
            }
        }
        let mut shape = self.shape.clone();
        shape[axis] = 1;
        Ok(Self { shape, data })
    }

    /// exp(x − max) / Σ exp(x − max) along `axis`.
    pub fn softmax(&self, axis: usize) -> OpResult {
        let (outer, n, inner) = self.around(axis)?;
        let mut out = self.clone();
        for o in 0..outer {
            for i in 0..inner {
                let at = |k: usize| (o * n + k) * inner + i;
                let max = (0..n)
                    .map(|k| self.data[at(k)])
                    .fold(f32::NEG_INFINITY, f32::max);
                let mut sum = 0.0;
                for k in 0..n {
                    let e = libm::expf(self.data[at(k)] - max);
                    out.data[at(k)] = e;
                    sum += e;
                }
                for k in 0..n {
                    out.data[at(k)] /= sum;
                }
            }
        }
        Ok(out)
    }

    /// (x − mean) / sqrt(var + eps) along `axis`, without gain or bias.
    pub fn layer_norm(&self, axis: usize, eps: f32) -> OpResult {
        let mean = self.reduce(axis, true)?;
        let centered = Self::zip(self, &mean, |x, m| x - m)?;
        let var = centered.map(|v| v * v).reduce(axis, true)?;
        Self::zip(&centered, &var, |c, v| c / libm::sqrtf(v + eps))
    }

    /// Batched matrix product over the last two axes (leading axes broadcast).
    pub fn matmul(a: &Self, b: &Self, transpose_a: bool, transpose_b: bool) -> OpResult {
        let (ra, rb) = (a.shape.len(), b.shape.len());
        if ra < 2 || rb < 2 {
            return Err("matmul needs tensors of rank 2 or more".into());
        }
        let swap_last = |t: &Self| {
            let mut axes: Vec<usize> = (0..t.shape.len()).collect();
            axes.swap(t.shape.len() - 2, t.shape.len() - 1);
            t.transpose(&axes)
        };
        let swapped;
        let a = if transpose_a {
            swapped = swap_last(a)?;
            &swapped
        } else {
            a
        };
        let (m, k) = (a.shape[ra - 2], a.shape[ra - 1]);
        // b as rows of length k: [.., n, k] when transposed, else [.., k, n].
        let (n, kb) = if transpose_b {
            (b.shape[rb - 2], b.shape[rb - 1])
        } else {
            (b.shape[rb - 1], b.shape[rb - 2])
        };
        if k != kb {
            return Err(format!(
                "matmul of {:?} and {:?}: inner sizes differ",
                a.shape, b.shape
            ));
        }
        let batch_of = |t: &Self| Self {
            shape: t.shape[..t.shape.len() - 2].to_vec(),
            data: Vec::new(),
        };
        let (batch_a, batch_b) = (batch_of(a), batch_of(b));
        let batch = Self::broadcast_shape(&batch_a.shape, &batch_b.shape)?;
        let (ia, ib) = (
            batch_a.broadcast_offsets(&batch)?,
            batch_b.broadcast_offsets(&batch)?,
        );
        let size = ia
            .len()
            .checked_mul(m)
            .and_then(|x| x.checked_mul(n))
            .filter(|x| x.checked_mul(k).is_some())
            .ok_or_else(|| format!("matmul of {:?} and {:?} is too large", a.shape, b.shape))?;
        let mut data = vec![0.0; size];
        if m * n * k == 0 {
            // Empty products are zeros (and `chunks_exact` takes no zero sizes).
            let mut shape = batch;
            shape.extend([m, n]);
            return Ok(Self { shape, data });
        }
        for (c, (pa, pb)) in data.chunks_exact_mut(m * n).zip(ia.iter().zip(&ib)) {
            let am = &a.data[pa * m * k..(pa + 1) * m * k];
            let bm = &b.data[pb * n * k..(pb + 1) * n * k];
            if transpose_b {
                for (row, out) in am.chunks_exact(k).zip(c.chunks_exact_mut(n)) {
                    for (o, column) in out.iter_mut().zip(bm.chunks_exact(k)) {
                        *o = dot(row, column);
                    }
                }
            } else {
                rows_times_matrix(am, bm, k, n, c);
            }
        }
        let mut shape = batch;
        shape.extend([m, n]);
        Ok(Self { shape, data })
    }
}

#[cfg(test)]
mod tests;
