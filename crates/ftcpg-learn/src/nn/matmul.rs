//! The one place that calls `gemm`: row-major matrix products with optional transposes.

use gemm::Parallelism;

/// A row-major matrix view, possibly read transposed.
#[derive(Clone, Copy, Debug)]
pub struct MatRef<'a> {
    pub data: &'a [f32],
    /// Rows and columns of the stored matrix.
    pub rows: usize,
    pub cols: usize,
    /// Read as its transpose.
    pub transposed: bool,
}

impl<'a> MatRef<'a> {
    pub fn new(data: &'a [f32], rows: usize, cols: usize) -> Self {
        assert_eq!(
            data.len(),
            rows * cols,
            "matrix data does not match its shape"
        );
        Self {
            data,
            rows,
            cols,
            transposed: false,
        }
    }

    pub fn t(self) -> Self {
        Self {
            transposed: !self.transposed,
            ..self
        }
    }

    /// Shape as read: (rows, cols) after the transpose.
    fn shape(&self) -> (usize, usize) {
        if self.transposed {
            (self.cols, self.rows)
        } else {
            (self.rows, self.cols)
        }
    }

    /// (row stride, column stride) as read.
    fn strides(&self) -> (isize, isize) {
        if self.transposed {
            (1, self.cols as isize)
        } else {
            (self.cols as isize, 1)
        }
    }
}

/// out (m × n, row-major) = a · b, or out += a · b when `accumulate`.
pub fn matmul(out: &mut [f32], a: MatRef, b: MatRef, accumulate: bool) {
    let (m, k) = a.shape();
    let (k2, n) = b.shape();
    assert_eq!(k, k2, "inner dimensions differ");
    assert_eq!(
        out.len(),
        m * n,
        "output does not match the product's shape"
    );
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        if !accumulate {
            out.fill(0.0);
        }
        return;
    }
    let (a_rs, a_cs) = a.strides();
    let (b_rs, b_cs) = b.strides();
    // Big products use every core; tiny ones are faster on one.
    let parallelism = if m * n * k >= 1 << 18 {
        Parallelism::Rayon(0)
    } else {
        Parallelism::None
    };
    #[allow(
        unsafe_code,
        reason = "gemm takes raw pointers; shapes and strides are checked above"
    )]
    // SAFETY: `out` holds m × n values with strides (n, 1); `a` holds m × k values read with
    // strides (a_rs, a_cs) within its slice and `b` k × n values likewise, as the asserts and
    // `MatRef::new` guarantee. `out` does not alias `a` or `b` (it is a unique borrow).
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            out.as_mut_ptr(),
            1,
            n as isize,
            accumulate,
            a.data.as_ptr(),
            a_cs,
            a_rs,
            b.data.as_ptr(),
            b_cs,
            b_rs,
            1.0,
            1.0,
            false,
            false,
            false,
            parallelism,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(a: &[f32], b: &[f32], m: usize, k: usize, n: usize) -> Vec<f32> {
        let mut out = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                out[i * n + j] = (0..k).map(|p| a[i * k + p] * b[p * n + j]).sum();
            }
        }
        out
    }

    fn transpose(a: &[f32], rows: usize, cols: usize) -> Vec<f32> {
        let mut t = vec![0.0; a.len()];
        for i in 0..rows {
            for j in 0..cols {
                t[j * rows + i] = a[i * cols + j];
            }
        }
        t
    }

    /// Each output as gemm's FMA kernels sum it: fused multiply-adds from zero over each of
    /// k's blocks in turn (k split into equal blocks of at most 512), the blocks added in order.
    fn blocked_fma(a: &[f32], b: &[f32], m: usize, k: usize, n: usize) -> Vec<f32> {
        let block = k.div_ceil(k.div_ceil(512));
        let mut out = vec![0.0f32; m * n];
        for i in 0..m {
            for j in 0..n {
                let mut sum = None;
                for start in (0..k).step_by(block) {
                    let mut acc = 0.0f32;
                    for p in start..(start + block).min(k) {
                        acc = a[i * k + p].mul_add(b[p * n + j], acc);
                    }
                    sum = Some(sum.map_or(acc, |s: f32| s + acc));
                }
                out[i * n + j] = sum.unwrap_or(0.0);
            }
        }
        out
    }

    /// A product's bits follow how gemm blocks k, which it derives from the L1 cache: a 48 KiB,
    /// 12-way L1 sums k = 2560 in 3 blocks instead of 5 (another minibatch loss and gradient on
    /// another machine). The vendored gemm-common's `fixed-depth-blocking` blocks for the built-in
    /// 32 KiB, 8-way L1 everywhere. (On a CPU without FMA gemm runs other kernels.)
    #[test]
    fn long_products_are_summed_in_the_same_blocks_on_every_machine() {
        for (m, k, n) in [(64, 2560, 64), (128, 2560, 64), (256, 640, 128)] {
            let a: Vec<f32> = (0..m * k).map(|i| (i as f32 * 0.37).sin()).collect();
            let b: Vec<f32> = (0..k * n).map(|i| (i as f32 * 0.91).cos()).collect();
            let mut out = vec![0.0; m * n];
            matmul(
                &mut out,
                MatRef::new(&a, m, k),
                MatRef::new(&b, k, n),
                false,
            );
            let want = blocked_fma(&a, &b, m, k, n);
            let same = out
                .iter()
                .zip(&want)
                .filter(|(o, w)| o.to_bits() == w.to_bits());
            assert_eq!(same.count(), m * n, "{m} × {k} · {k} × {n}");
        }
    }

    #[test]
    fn products_match_the_naive_loop_with_every_transpose() {
        let (m, k, n) = (7, 5, 3);
        let a: Vec<f32> = (0..m * k).map(|i| (i as f32 * 0.37).sin()).collect();
        let b: Vec<f32> = (0..k * n).map(|i| (i as f32 * 0.91).cos()).collect();
        let expected = naive(&a, &b, m, k, n);
        let (at, bt) = (transpose(&a, m, k), transpose(&b, k, n));
        for (ta, tb) in [(false, false), (true, false), (false, true), (true, true)] {
            let ma = if ta {
                MatRef::new(&at, k, m).t()
            } else {
                MatRef::new(&a, m, k)
            };
            let mb = if tb {
                MatRef::new(&bt, n, k).t()
            } else {
                MatRef::new(&b, k, n)
            };
            let mut out = vec![1.0; m * n];
            matmul(&mut out, ma, mb, false);
            for (o, e) in out.iter().zip(&expected) {
                assert!((o - e).abs() < 1e-5);
            }
            matmul(&mut out, ma, mb, true);
            for (o, e) in out.iter().zip(&expected) {
                assert!((o - 2.0 * e).abs() < 1e-5);
            }
        }
    }
}
