//! Products with a symmetric matrix that may be a scalar matrix times `I_3` (a mass matrix:
//! ANCF and linear elements have `M = S (x) I_3`, each position or gradient coordinate's three
//! components coupled alike, interleaved `x y z`).
//!
//! [`CscMatrix::mul_vec_symmetric`] gathers one entry of `x` per stored value; for `S (x) I_3` it
//! reads every row index and value three times (once per component). [`SymmetricProduct`]
//! detects that structure and keeps `S`, reading each index and value once for the three
//! components. Each output entry is summed over the same values in the same order, with the
//! same four partial sums, as [`CscMatrix::mul_vec_symmetric`]: the results are bitwise equal.
//! A matrix without the structure (rigid bodies appended, a reduction that drops single
//! components, such as a slip wall's normal) takes the general product.

use super::CscMatrix;
use rayon::prelude::*;

/// A symmetric matrix ready for products: the matrix, and its scalar factor `S` when it is
/// `S (x) I_3` with interleaved components.
#[derive(Debug, Clone)]
pub struct SymmetricProduct {
    a: CscMatrix,
    scalar: Option<CscMatrix>,
}

/// Below this many stored values of `A`, products run on the calling thread (this one and
/// [`CscMatrix::mul_vec_symmetric`]).
pub(super) const PARALLEL_NNZ: usize = 1 << 16;

impl SymmetricProduct {
    /// `a` (structurally and numerically symmetric, square) and its scalar factor if it has one.
    pub fn new(a: CscMatrix) -> Self {
        assert_eq!(
            a.nrows, a.ncols,
            "a symmetric product needs a square matrix"
        );
        let scalar = scalar_factor(&a);
        Self { a, scalar }
    }

    /// The matrix.
    pub fn matrix(&self) -> &CscMatrix {
        &self.a
    }

    /// Whether the products use the scalar factor `S` of `A = S (x) I_3`.
    pub fn is_scalar_times_identity(&self) -> bool {
        self.scalar.is_some()
    }

    /// `A x`, bitwise equal to [`CscMatrix::mul_vec_symmetric`].
    pub fn mul(&self, x: &[f64]) -> Vec<f64> {
        let Some(s) = &self.scalar else {
            return self.a.mul_vec_symmetric(x);
        };
        assert_eq!(x.len(), self.a.ncols, "the vector's length");
        let triplet = |j: usize| -> [f64; 3] {
            let (p0, p1) = (s.col_ptr[j], s.col_ptr[j + 1]);
            let (ri, vi) = (&s.row_idx[p0..p1], &s.values[p0..p1]);
            let (rc, vc) = (ri.chunks_exact(4), vi.chunks_exact(4));
            let (rr, vr) = (rc.remainder(), vc.remainder());
            let mut acc = [[0.0f64; 4]; 3];
            for (r, v) in rc.zip(vc) {
                for k in 0..4 {
                    let xr = &x[3 * r[k]..3 * r[k] + 3];
                    for (a, xi) in acc.iter_mut().zip(xr) {
                        a[k] += v[k] * xi;
                    }
                }
            }
            let mut out = [0.0; 3];
            for (i, (o, a)) in out.iter_mut().zip(&acc).enumerate() {
                let mut sum = (a[0] + a[1]) + (a[2] + a[3]);
                for (r, v) in rr.iter().zip(vr) {
                    sum += v * x[3 * r + i];
                }
                *o = sum;
            }
            out
        };
        let mut y = vec![0.0; self.a.ncols];
        if self.a.nnz() < PARALLEL_NNZ || rayon::current_num_threads() == 1 {
            for (j, yj) in y.chunks_exact_mut(3).enumerate() {
                yj.copy_from_slice(&triplet(j));
            }
        } else {
            y.par_chunks_mut(3 * 171)
                .enumerate()
                .for_each(|(k, chunk)| {
                    for (j, yj) in chunk.chunks_exact_mut(3).enumerate() {
                        yj.copy_from_slice(&triplet(171 * k + j));
                    }
                });
        }
        y
    }
}

/// `S` with `a = S (x) I_3` (entry `(3 i + k, 3 j + k)` of `a` is `S_ij` for k = 0, 1, 2, and
/// `a` has no other entries), or None.
fn scalar_factor(a: &CscMatrix) -> Option<CscMatrix> {
    let n = a.ncols;
    if n == 0 || !n.is_multiple_of(3) {
        return None;
    }
    let m = n / 3;
    let mut s = CscMatrix {
        nrows: m,
        ncols: m,
        col_ptr: Vec::with_capacity(m + 1),
        row_idx: Vec::new(),
        values: Vec::new(),
    };
    s.col_ptr.push(0);
    for j in 0..m {
        let col = |k: usize| {
            let c = 3 * j + k;
            let (p0, p1) = (a.col_ptr[c], a.col_ptr[c + 1]);
            (&a.row_idx[p0..p1], &a.values[p0..p1])
        };
        let (r0, v0) = col(0);
        if r0.iter().any(|r| r % 3 != 0) {
            return None;
        }
        for k in 1..3 {
            let (rk, vk) = col(k);
            let same = rk.len() == r0.len()
                && rk.iter().zip(r0).all(|(a, b)| *a == b + k)
                && vk.iter().zip(v0).all(|(a, b)| a.to_bits() == b.to_bits());
            if !same {
                return None;
            }
        }
        s.row_idx.extend(r0.iter().map(|r| r / 3));
        s.values.extend_from_slice(v0);
        s.col_ptr.push(s.row_idx.len());
    }
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetric `S (x) I_3` (S: a 1D Laplacian plus couplings to `j + 3`) of `m` triplets.
    fn kron(m: usize) -> CscMatrix {
        let s = |i: usize, j: usize| -> f64 {
            match i.abs_diff(j) {
                0 => 4.0 + i as f64 * 0.01,
                1 => -1.0 - 0.001 * (i + j) as f64,
                3 => 0.25,
                _ => 0.0,
            }
        };
        CscMatrix::square_from_columns(3 * m, |c| {
            let (j, k) = (c / 3, c % 3);
            (0..m)
                .filter(|&i| s(i, j) != 0.0)
                .map(|i| (3 * i + k, s(i, j)))
                .collect()
        })
    }

    #[test]
    fn scalar_times_identity_products_are_the_general_ones_bitwise() {
        for m in [1, 5, 700, 9000] {
            let a = kron(m);
            let p = SymmetricProduct::new(a.clone());
            assert!(p.is_scalar_times_identity(), "m = {m}");
            let x: Vec<f64> = (0..3 * m)
                .map(|i| ((i * 7919) % 113) as f64 - 50.3)
                .collect();
            let (fast, general) = (p.mul(&x), a.mul_vec_symmetric(&x));
            assert!(fast
                .iter()
                .zip(&general)
                .all(|(u, v)| u.to_bits() == v.to_bits()));
            // and the exact product up to rounding
            let exact = a.mul_vec(&x);
            let d = fast
                .iter()
                .zip(&exact)
                .fold(0.0f64, |d, (u, v)| d.max((u - v).abs()));
            assert!(d < 1e-10, "m = {m}: {d}");
        }
    }

    #[test]
    fn a_matrix_without_the_structure_takes_the_general_product() {
        let mut a = kron(40);
        // one component coupled differently: no longer S (x) I_3
        let p = a.col_ptr[4];
        a.values[p] *= 2.0;
        let q = a.position(a.row_idx[p], 4).unwrap();
        assert_eq!(q, p);
        // keep it symmetric: the transposed entry
        let (r, c) = (a.row_idx[p], 4);
        let t = a.position(c, r).unwrap();
        a.values[t] = a.values[p];
        let prod = SymmetricProduct::new(a.clone());
        assert!(!prod.is_scalar_times_identity());
        let x: Vec<f64> = (0..a.ncols).map(|i| i as f64 * 0.5 - 3.0).collect();
        assert_eq!(prod.mul(&x), a.mul_vec_symmetric(&x));
        // a size that is not a multiple of 3
        let b = CscMatrix::square_from_columns(4, |c| vec![(c, 1.0)]);
        assert!(!SymmetricProduct::new(b).is_scalar_times_identity());
    }
}
