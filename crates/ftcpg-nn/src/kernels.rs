//! The inner loops of [`crate::tensor`]: matrix products whose every sum is taken in one
//! fixed order, so that blocking for speed never changes a bit.

/// Columns of [`rows_times_matrix`] kept in registers at a time.
const COLUMN_BLOCK: usize = 16;

/// `out[i][j] = Σ_kk rows[i][kk] · matrix[kk][j]` (row-major; `rows` has `k` columns, `matrix`
/// and `out` have `n`; neither is 0), each sum
/// taken in `kk` order. Two rows and a block of columns accumulate in registers across the
/// whole matrix, so each loaded block of the matrix serves both rows.
pub(crate) fn rows_times_matrix(rows: &[f32], matrix: &[f32], k: usize, n: usize, out: &mut [f32]) {
    let mut pairs_in = rows.chunks_exact(2 * k);
    let mut pairs_out = out.chunks_exact_mut(2 * n);
    for (pair, out) in (&mut pairs_in).zip(&mut pairs_out) {
        let (a0, a1) = pair.split_at(k);
        let (o0, o1) = out.split_at_mut(n);
        let blocked = n - n % COLUMN_BLOCK;
        for j0 in (0..blocked).step_by(COLUMN_BLOCK) {
            let mut acc0 = [0.0f32; COLUMN_BLOCK];
            let mut acc1 = [0.0f32; COLUMN_BLOCK];
            for ((x0, x1), b) in a0.iter().zip(a1).zip(matrix.chunks_exact(n)) {
                let b: &[f32; COLUMN_BLOCK] = b[j0..j0 + COLUMN_BLOCK].try_into().expect("a block");
                for l in 0..COLUMN_BLOCK {
                    acc0[l] += x0 * b[l];
                    acc1[l] += x1 * b[l];
                }
            }
            o0[j0..j0 + COLUMN_BLOCK].copy_from_slice(&acc0);
            o1[j0..j0 + COLUMN_BLOCK].copy_from_slice(&acc1);
        }
        row_times_columns(a0, matrix, blocked, o0);
        row_times_columns(a1, matrix, blocked, o1);
    }
    for (row, out) in pairs_in
        .remainder()
        .chunks_exact(k)
        .zip(pairs_out.into_remainder().chunks_exact_mut(n))
    {
        let blocked = n - n % COLUMN_BLOCK;
        for j0 in (0..blocked).step_by(COLUMN_BLOCK) {
            let mut acc = [0.0f32; COLUMN_BLOCK];
            for (x, b) in row.iter().zip(matrix.chunks_exact(n)) {
                let b: &[f32; COLUMN_BLOCK] = b[j0..j0 + COLUMN_BLOCK].try_into().expect("a block");
                for l in 0..COLUMN_BLOCK {
                    acc[l] += x * b[l];
                }
            }
            out[j0..j0 + COLUMN_BLOCK].copy_from_slice(&acc);
        }
        row_times_columns(row, matrix, blocked, out);
    }
}

/// `out[j]` for the columns `from..` that do not fill a block, in the same `kk` order.
fn row_times_columns(row: &[f32], matrix: &[f32], from: usize, out: &mut [f32]) {
    let n = out.len();
    let tail = &mut out[from..];
    tail.fill(0.0);
    for (x, b) in row.iter().zip(matrix.chunks_exact(n)) {
        for (o, y) in tail.iter_mut().zip(&b[from..]) {
            *o += x * y;
        }
    }
}

/// Σ a·b in eight interleaved partial sums, added pairwise: the same order everywhere, and
/// one compilers vectorise.
pub(crate) fn dot(a: &[f32], b: &[f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f32 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..8 {
            acc[l] += x[l] * y[l];
        }
    }
    ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7])) + tail
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dot_product_is_a_sum_of_products() {
        let x: Vec<f32> = (0..19).map(|i| i as f32 * 0.25).collect();
        let plain: f32 = x.iter().map(|v| v * v).sum();
        assert!((dot(&x, &x) - plain).abs() < 1e-3);
    }

    #[test]
    fn blocked_products_give_the_bits_of_the_plain_loop() {
        let (m, k, n) = (5, 7, 37);
        let a: Vec<f32> = (0..m * k)
            .map(|i| ((i * 13 % 17) as f32 - 8.0) * 0.37)
            .collect();
        let b: Vec<f32> = (0..k * n)
            .map(|i| ((i * 7 % 23) as f32 - 11.0) * 0.11)
            .collect();
        let mut out = vec![0.0; m * n];
        rows_times_matrix(&a, &b, k, n, &mut out);
        for i in 0..m {
            for j in 0..n {
                let mut s = 0.0f32;
                for kk in 0..k {
                    s += a[i * k + kk] * b[kk * n + j];
                }
                assert_eq!(out[i * n + j].to_bits(), s.to_bits(), "({i}, {j})");
            }
        }
    }
}
