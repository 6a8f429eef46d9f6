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
    /// Points in the reference parameter domain.
    pub points: Vec<[f64; 3]>,
    /// Weights, one per point.
    pub weights: Vec<f64>,
}

impl QuadratureRule {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// True for a rule without points (rejected by [`crate::model::Model::with_rule`]).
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

/// Expand symmetric orbits of barycentric points into a rule on the parameter tetrahedron
/// `(L2, L3, L4)`; `weights` are fractions of the volume (the rule's weights sum to 1/6).
fn tet_rule(orbits: &[(f64, [f64; 4])]) -> QuadratureRule {
    let mut points: Vec<[f64; 3]> = Vec::new();
    let mut weights = Vec::new();
    for &(w, b) in orbits {
        // all distinct permutations of b
        let mut perms: Vec<[f64; 4]> = Vec::new();
        let idx = [0usize, 1, 2, 3];
        for a in idx {
            for c in idx {
                for d in idx {
                    for e in idx {
                        let set = [a, c, d, e];
                        let mut seen = [false; 4];
                        let ok = set.iter().all(|&i| !std::mem::replace(&mut seen[i], true));
                        if !ok {
                            continue;
                        }
                        let p = [b[a], b[c], b[d], b[e]];
                        if !perms.iter().any(|q| q == &p) {
                            perms.push(p);
                        }
                    }
                }
            }
        }
        for p in perms {
            points.push([p[1], p[2], p[3]]);
            weights.push(w / 6.0);
        }
    }
    QuadratureRule { points, weights }
}

/// Keast's 24-point symmetric rule of degree 6 (P. Keast, "Moderate degree tetrahedral
/// quadrature formulas", CMAME 55 (1986), rule 7), all weights positive. Degree 6 is what the
/// ANCF tetrahedron's mass integrand (cubic x cubic) needs.
pub fn keast_degree6() -> QuadratureRule {
    let s31 = |w: f64, a: f64| (w, [a, a, a, 1.0 - 3.0 * a]);
    let (a, b) = (0.063_661_001_875_017_5, 0.269_672_331_458_315_9);
    tet_rule(&[
        s31(0.039_922_750_258_167_9, 0.214_602_871_259_151_7),
        s31(0.010_077_211_055_320_7, 0.040_673_958_534_611_3),
        s31(0.055_357_181_543_654_4, 0.322_337_890_142_275_7),
        (27.0 / 560.0, [a, a, b, 1.0 - 2.0 * a - b]),
    ])
}

/// A rule selected by a number: Gauss points per direction for the bricks (`n x n x n`), the
/// polynomial degree for tetrahedra (2 or 6, Keast's symmetric rules). The trilinear hex8 needs
/// n >= 2: one point leaves its mass matrix singular (and 12 hourglass modes per element), which
/// would otherwise surface as a singular-matrix error of the linear solver.
pub fn rule_for(kind: crate::ElementKind, n: usize) -> Result<QuadratureRule> {
    if kind == crate::ElementKind::Hex8 && n < 2 {
        return Err(AncfError::input(format!(
            "a hex8 mesh needs at least 2 Gauss points per direction (got {n}): one point leaves \
             the mass matrix singular"
        )));
    }
    if kind.is_tet() {
        match n {
            2 => Ok(keast_degree2()),
            6 => Ok(keast_degree6()),
            _ => Err(AncfError::input(format!(
                "tetrahedral quadrature is selected by degree: 2 or 6, got {n}"
            ))),
        }
    } else {
        gauss_cube([n; 3])
    }
}

/// The 4-point symmetric rule of degree 2 (exact for the linear tetrahedron's mass).
pub fn keast_degree2() -> QuadratureRule {
    let a = (5.0 - 5.0f64.sqrt()) / 20.0;
    tet_rule(&[(0.25, [a, a, a, 1.0 - 3.0 * a])])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn factorial(n: u32) -> f64 {
        (1..=n).map(|k| k as f64).product()
    }

    /// int over the unit tetrahedron of L1^a L2^b L3^c L4^d = a! b! c! d! 3! / (a+b+c+d+3)! / 6.
    fn check_tet_rule(rule: &QuadratureRule, degree: u32, tol: f64) {
        for a in 0..=degree {
            for b in 0..=degree - a {
                for c in 0..=degree - a - b {
                    for d in 0..=degree - a - b - c {
                        let q: f64 = rule
                            .points
                            .iter()
                            .zip(&rule.weights)
                            .map(|(p, w)| {
                                let l1 = 1.0 - p[0] - p[1] - p[2];
                                w * l1.powi(a as i32)
                                    * p[0].powi(b as i32)
                                    * p[1].powi(c as i32)
                                    * p[2].powi(d as i32)
                            })
                            .sum();
                        let exact = factorial(a) * factorial(b) * factorial(c) * factorial(d) * 6.0
                            / factorial(a + b + c + d + 3)
                            / 6.0;
                        assert!(
                            (q - exact).abs() < tol * exact,
                            "L^({a},{b},{c},{d}): {q} vs {exact}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn keast_rules_are_exact_to_their_degree() {
        let r6 = keast_degree6();
        assert_eq!(r6.len(), 24);
        assert!(r6.weights.iter().all(|&w| w > 0.0));
        // the tabulated constants carry 16 digits
        check_tet_rule(&r6, 6, 1e-13);
        let r2 = keast_degree2();
        assert_eq!(r2.len(), 4);
        check_tet_rule(&r2, 2, 1e-14);
    }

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
