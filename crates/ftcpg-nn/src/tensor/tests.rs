//! Tests of `Tensor`: numpy broadcasting, batched and transposed products, reductions along an axis.

use super::*;

fn t(shape: &[usize], data: &[f32]) -> Tensor {
    Tensor::new(shape.to_vec(), data.to_vec()).unwrap()
}

#[test]
fn broadcasting_follows_numpy() {
    let a = t(&[2, 3], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    let row = t(&[1, 3], &[10.0, 20.0, 30.0]);
    let sum = Tensor::zip(&a, &row, |x, y| x + y).unwrap();
    assert_eq!(sum.data, [11.0, 22.0, 33.0, 14.0, 25.0, 36.0]);
    let col = t(&[2, 1], &[1.0, -1.0]);
    assert_eq!(
        Tensor::zip(&a, &col, |x, y| x * y).unwrap().data,
        [1.0, 2.0, 3.0, -4.0, -5.0, -6.0]
    );
    let s = Tensor::zip(&a, &Tensor::scalar(2.0), |x, y| x - y).unwrap();
    assert_eq!(s.shape, [2, 3]);
    assert!(Tensor::zip(&a, &t(&[2], &[1.0, 2.0]), |x, _| x).is_err());
    let cond = t(&[1, 3], &[1.0, 0.0, 1.0]);
    let picked = Tensor::select(&cond, &a, &Tensor::scalar(-1.0)).unwrap();
    assert_eq!(picked.data, [1.0, -1.0, 3.0, 4.0, -1.0, 6.0]);
}

#[test]
fn matmul_transposes_and_batches() {
    let a = t(&[2, 3], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    let b = t(&[3, 2], &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
    let c = Tensor::matmul(&a, &b, false, false).unwrap();
    assert_eq!(
        (c.shape.as_slice(), c.data.as_slice()),
        (&[2, 2][..], &[4.0, 5.0, 10.0, 11.0][..])
    );
    let bt = b.transpose(&[1, 0]).unwrap();
    assert_eq!(Tensor::matmul(&a, &bt, false, true).unwrap(), c);
    let at = a.transpose(&[1, 0]).unwrap();
    assert_eq!(Tensor::matmul(&at, &b, true, false).unwrap(), c);
    let batched = t(&[2, 1, 3], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    let c3 = Tensor::matmul(&batched, &b, false, false).unwrap();
    assert_eq!(
        (c3.shape.as_slice(), c3.data.as_slice()),
        (&[2, 1, 2][..], &[4.0, 5.0, 10.0, 11.0][..])
    );
    assert!(Tensor::matmul(&a, &a, false, false).is_err());
    let empty = Tensor::matmul(&t(&[2, 0], &[]), &t(&[0, 3], &[]), false, false).unwrap();
    assert_eq!(
        (empty.shape.as_slice(), empty.data.as_slice()),
        (&[2, 3][..], &[0.0; 6][..])
    );
    // Odd rows and columns beyond the blocks take the same path as the blocked ones.
    let wide: Vec<f32> = (0..3 * 37).map(|i| (i % 7) as f32 - 3.0).collect();
    let rows: Vec<f32> = (0..5 * 3).map(|i| (i % 5) as f32 * 0.5).collect();
    let p = Tensor::matmul(&t(&[5, 3], &rows), &t(&[3, 37], &wide), false, false).unwrap();
    for i in 0..5 {
        for j in 0..37 {
            let want: f32 = (0..3).map(|kk| rows[i * 3 + kk] * wide[kk * 37 + j]).sum();
            assert_eq!(p.data[i * 37 + j], want, "({i}, {j})");
        }
    }
}

#[test]
fn axis_operations() {
    let a = t(&[2, 3], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!(a.reduce(0, false).unwrap().data, [5.0, 7.0, 9.0]);
    assert_eq!(a.reduce(1, true).unwrap().data, [2.0, 5.0]);
    let s = a.softmax(1).unwrap();
    assert!((s.data[..3].iter().sum::<f32>() - 1.0).abs() < 1e-6 && s.data[2] > s.data[1]);
    let n = a.layer_norm(1, 0.0).unwrap();
    assert!((n.data[0] + 1.224_744_9).abs() < 1e-5 && n.data[1].abs() < 1e-6);
    assert_eq!(
        a.transpose(&[1, 0]).unwrap().data,
        [1.0, 4.0, 2.0, 5.0, 3.0, 6.0]
    );
    assert!(a.transpose(&[0, 0]).is_err() && a.reduce(2, false).is_err());
}
