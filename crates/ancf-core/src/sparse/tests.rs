//! Tests of the sparse solvers.

use super::*;

/// 5-point Laplacian on an m x m grid plus `shift` on the diagonal (n = m^2, symmetric).
fn laplacian(m: usize, shift: f64) -> CscMatrix {
    CscMatrix::square_from_columns(m * m, |c| {
        let (i, j) = (c / m, c % m);
        let mut col = vec![(c, 4.0 + shift)];
        if i > 0 {
            col.push((c - m, -1.0));
        }
        if j > 0 {
            col.push((c - 1, -1.0));
        }
        if j + 1 < m {
            col.push((c + 1, -1.0));
        }
        if i + 1 < m {
            col.push((c + m, -1.0));
        }
        col.sort_by_key(|e| e.0);
        col
    })
}

fn residual(a: &CscMatrix, x: &[f64], b: &[f64]) -> f64 {
    a.mul_vec(x)
        .iter()
        .zip(b)
        .fold(0.0, |m, (ax, b)| m.max((ax - b).abs()))
}

#[test]
fn cholesky_and_lu_solve_a_positive_definite_system() {
    let a = laplacian(30, 0.01);
    let b: Vec<f64> = (0..a.nrows).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
    let mut chol = SparseLu::new_symmetric(&a).unwrap();
    assert!(format!("{chol:?}").contains("Cholesky"));
    chol.factorize(&a).unwrap();
    let mut x = b.clone();
    chol.solve_in_place(&mut x).unwrap();
    assert!(residual(&a, &x, &b) < 1e-10, "{}", residual(&a, &x, &b));
    let mut lu = SparseLu::new(&a).unwrap();
    lu.factorize(&a).unwrap();
    let mut y = b.clone();
    lu.solve_in_place(&mut y).unwrap();
    let diff = x
        .iter()
        .zip(&y)
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    assert!(diff < 1e-10, "{diff}");
    // symmetric products agree with the general one
    let d = a
        .mul_vec(&b)
        .iter()
        .zip(a.mul_vec_symmetric(&b))
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    assert!(d < 1e-12);
}

#[test]
fn an_indefinite_matrix_falls_back_to_lu() {
    // eigenvalues of the Laplacian lie in (0, 8): shifting by -3 makes it indefinite
    let a = laplacian(30, -3.0);
    let b: Vec<f64> = (0..a.nrows).map(|i| (i % 7) as f64).collect();
    let mut s = SparseLu::new_symmetric(&a).unwrap();
    s.factorize(&a).unwrap();
    assert!(format!("{s:?}").contains("sparse)"), "{s:?}");
    let mut x = b.clone();
    s.solve_in_place(&mut x).unwrap();
    assert!(residual(&a, &x, &b) < 1e-8, "{}", residual(&a, &x, &b));
}
