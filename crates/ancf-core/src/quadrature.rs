//! Quadrature rules on the reference domains.
//!
//! Gauss-Legendre points on [0, 1] are computed by Newton iteration on the Legendre polynomial
//! (exact to round-off for any order), tensorised for the brick. An n-point rule integrates
//! polynomials of degree 2n - 1 exactly per direction; the 3843 mass integrand is degree 6 per
//! direction, so 4 points are exact for the mass matrix.

use crate::error::{AncfError, Result};

/// A quadrature rule: points in the element's parameter domain and weights summing to the
/// domain's measure (1 for the unit cube).
#[derive(Debug, Clone, PartialEq)]
pub struct QuadratureRule {
    pub points: Vec<[f64; 3]>,
    pub weights: Vec<f64>,
}

impl QuadratureRule {
    pub fn len(&self) -> usize {
        self.points.len()
    }
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// Gauss-Legendre points and weights on [0, 1] (weights sum to 1).
pub fn gauss_legendre_01(n: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    if n == 0 || n > 64 {
        return Err(AncfError::input(format!(
            "Gauss-Legendre order must be in 1..=64, got {n}"
        )));
    }
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        // Chebyshev-like initial guess, then Newton on P_n.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 1 { z } else { p1 };
            let pm1 = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pm1) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        // Map from [-1, 1] to [0, 1].
        x[n - 1 - i] = 0.5 * (z + 1.0);
        w[n - 1 - i] = 1.0 / ((1.0 - z * z) * dp * dp);
    }
    Ok((x, w))
}

/// Tensor-product Gauss rule on the unit cube, `n[d]` points in direction d.
pub fn gauss_cube(n: [usize; 3]) -> Result<QuadratureRule> {
    let (x0, w0) = gauss_legendre_01(n[0])?;
    let (x1, w1) = gauss_legendre_01(n[1])?;
    let (x2, w2) = gauss_legendre_01(n[2])?;
    let mut points = Vec::with_capacity(n[0] * n[1] * n[2]);
    let mut weights = Vec::with_capacity(points.capacity());
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                points.push([x0[i], x1[j], x2[k]]);
                weights.push(w0[i] * w1[j] * w2[k]);
            }
        }
    }
    Ok(QuadratureRule { points, weights })
}

/// Tensor Gauss rule on the unit square (for face integrals), `n x n` points.
pub fn gauss_square(n: usize) -> Result<(Vec<[f64; 2]>, Vec<f64>)> {
    let (x, w) = gauss_legendre_01(n)?;
    let mut p = Vec::with_capacity(n * n);
    let mut ww = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            p.push([x[i], x[j]]);
            ww.push(w[i] * w[j]);
        }
    }
    Ok((p, ww))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_integrates_degree_2n_minus_1() {
        for n in 1..=8 {
            let (x, w) = gauss_legendre_01(n).unwrap();
            for deg in 0..(2 * n) {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let exact = 1.0 / (deg as f64 + 1.0);
                assert!((q - exact).abs() < 1e-14, "n={n} deg={deg}: {q} vs {exact}");
            }
        }
    }
}
