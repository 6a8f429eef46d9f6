//! The linearized spectrum of the water cube in the open tank, shared by the hex8 fluid tests
//! (`hex8_fluid.rs`, `hex8_hourglass.rs`; `dense` in `hex8_stiffening.rs` too): the reduced
//! generalized eigenproblem `B^T K B v = omega^2 B^T M B v` on dense matrices, and the stable
//! mode closest (mass-weighted) to the potential-flow sloshing mode.
#![allow(dead_code)]

use ancf_core::{CscMatrix, Mesh, Model, Reduction, StaticOptions, StaticProblem};
use nalgebra::{DMatrix, DVector};

/// The dense form of a sparse matrix.
pub fn dense(m: &CscMatrix) -> DMatrix<f64> {
    let d = m.to_dense();
    DMatrix::from_fn(d.len(), d[0].len(), |i, j| d[i][j])
}

/// The hydrostatic state of the water cube under gravity `-g` along X3: `solver` (a stable model of
/// it) solved statically on `red`; and the largest reduced residual `|B^T (Q(e) - Q_g)|` (N) of
/// `model` there (zero where `model` gives the same forces as `solver` on that state).
pub fn hydrostatic(solver: &Model, model: &Model, red: &Reduction, g: f64) -> (Vec<f64>, f64) {
    let sol = solver
        .solve_static_reduced(
            &StaticProblem {
                gravity: Some([0.0, 0.0, -g]),
                ..Default::default()
            },
            red,
            &StaticOptions::default(),
        )
        .unwrap();
    let r = red.reduce_vector(&model.internal_forces(&sol.e).unwrap());
    let q = red.reduce_vector(&model.gravity_forces([0.0, 0.0, -g]));
    let res = r
        .iter()
        .zip(&q)
        .fold(0.0f64, |s, (a, b)| s.max((a - b).abs()));
    (sol.e, res)
}

/// The symmetric part `(m + m^T) / 2`.
pub fn sym(m: DMatrix<f64>) -> DMatrix<f64> {
    0.5 * (&m + m.transpose())
}

/// The first sloshing mode of potential flow in the 1 m tank filled 1 m, at the nodes:
/// `u = grad phi`, `phi = cos(pi X1) cosh(pi X3)` (a standing wave along X1).
pub fn potential_mode(mesh: &Mesh) -> DVector<f64> {
    let pi = std::f64::consts::PI;
    let mut u = DVector::zeros(mesh.n_dofs());
    for (a, x) in mesh.nodes().iter().enumerate() {
        u[3 * a] = -pi * (pi * x[0]).sin() * (pi * x[2]).cosh();
        u[3 * a + 2] = pi * (pi * x[0]).cos() * (pi * x[2]).sinh();
    }
    u
}

/// `|u . M w| / sqrt(u . M u  w . M w)`: 1 for the same shape, 0 for M-orthogonal ones.
pub fn overlap(m: &DMatrix<f64>, u: &DVector<f64>, w: &DVector<f64>) -> f64 {
    (u.dot(&(m * w))).abs() / (u.dot(&(m * u)) * w.dot(&(m * w))).sqrt()
}

/// The modes of a reduced linearization.
pub struct Spectrum {
    /// The unknowns (columns of B).
    pub free: usize,
    /// omega^2, ascending.
    pub omega2: Vec<f64>,
    /// omega of the stable mode most like the target (the potential-flow sloshing mode), and
    /// its overlap.
    pub sloshing: f64,
    pub overlap: f64,
}

impl Spectrum {
    /// Print under `label` the modes with omega^2 < -1e-6 (unstable beyond round-off), the
    /// smallest omega^2 and the sloshing mode against the theory's `omega1`; (that count, the
    /// sloshing frequency's relative error).
    pub fn report(&self, label: &str, omega1: f64) -> (usize, f64) {
        let neg = self.omega2.iter().filter(|w| **w < -1e-6).count();
        let err = self.sloshing / omega1 - 1.0;
        println!(
            "{label}: {neg} modes with omega^2 < 0 (min {:.3e}), \
             sloshing {:.4} rad/s ({:+.2}%, overlap {:.2})",
            self.omega2[0],
            self.sloshing,
            100.0 * err,
            self.overlap
        );
        (neg, err)
    }
}

/// How the mode most like the target is picked.
#[derive(Clone, Copy, PartialEq)]
pub enum Closest {
    /// The eigenvector with the largest overlap.
    Vector,
    /// The eigenspace (eigenvalues equal within 1e-8 relative) with the largest overlap, the
    /// cosine to the whole space, sqrt(sum o_i^2) over its M-orthonormal vectors: the cube's
    /// symmetry makes eigenvalues multiple, and the basis the solver returns for their
    /// eigenspace is arbitrary (it changes with the rounding of the assembly).
    Eigenspace,
}

/// The spectrum of `B^T K B v = omega^2 B^T M B v` (`k`, `m`: the full matrices), and the stable
/// mode closest to `target` (full coordinates) by `closest`.
pub fn spectrum(
    b: &DMatrix<f64>,
    m: &DMatrix<f64>,
    k: &DMatrix<f64>,
    target: &DVector<f64>,
    closest: Closest,
) -> Spectrum {
    let mr = sym(b.transpose() * m * b);
    let kr = sym(b.transpose() * k * b);
    let linv = mr.cholesky().unwrap().l().try_inverse().unwrap();
    let a = sym(&linv * kr * linv.transpose());
    let eig = a.symmetric_eigen();
    let mut omega2: Vec<f64> = eig.eigenvalues.iter().copied().collect();
    omega2.sort_by(f64::total_cmp);
    let mode = |i: usize| b * (linv.transpose() * eig.eigenvectors.column(i));
    let mut best = (0.0, f64::NAN);
    match closest {
        Closest::Vector => {
            let mt = m * target;
            let tt = target.dot(&mt);
            for (i, &w2) in eig.eigenvalues.iter().enumerate() {
                if w2 > 0.0 {
                    let u = mode(i);
                    let o = u.dot(&mt).abs() / (u.dot(&(m * &u)) * tt).sqrt();
                    if o > best.0 {
                        best = (o, w2.sqrt());
                    }
                }
            }
        }
        Closest::Eigenspace => {
            let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
            order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
            let mut start = 0;
            while start < order.len() {
                let w2 = eig.eigenvalues[order[start]];
                let mut end = start + 1;
                while end < order.len()
                    && eig.eigenvalues[order[end]] - w2 <= 1e-8 * w2.abs().max(1.0)
                {
                    end += 1;
                }
                if w2 > 0.0 {
                    let o2: f64 = order[start..end]
                        .iter()
                        .map(|&i| overlap(m, &mode(i), target).powi(2))
                        .sum();
                    if o2.sqrt() > best.0 {
                        best = (o2.sqrt(), w2.sqrt());
                    }
                }
                start = end;
            }
        }
    }
    Spectrum {
        free: b.ncols(),
        omega2,
        sloshing: best.1,
        overlap: best.0,
    }
}
