//! The free-sloshing set-up shared by tests/sloshing.rs and examples/locking_study.rs: the 1 m
//! tank (slip walls x-, x+, y-, y+, bottom; top open) filled to h, the exact hydrostatic state of
//! the penalty continuum, the potential-flow first mode's velocity and a least-squares sine fit.
#![allow(dead_code)]

use ancf_core::dynamics::DynamicOptions;
use ancf_core::loads::nodes_on_plane;
use ancf_core::{Constraints, ElementKind, Material, Mesh, Model, Reduction, TimeFunction};
use std::f64::consts::PI;
use std::sync::Arc;

pub const G: f64 = 9.81;
pub const RHO: f64 = 1000.0;

/// Potential flow, first mode of the tank of length 1 m and depth h:
/// `omega_1 = sqrt(g k1 tanh(k1 h))`, `k1 = pi`.
pub fn omega_theory(h: f64) -> f64 {
    (G * PI * (PI * h).tanh()).sqrt()
}

/// The first mode of the compressible penalty continuum (`p = -k (J - 1)`, barotropic, sound
/// speed `c^2 = k / rho`) in the same tank, about its hydrostatic state (depth `h' = h (1 - rho g
/// h / (2 k))` after the compression). Linearized potential flow with the base density gradient
/// `rho0'/rho0 = -g / c^2`: `lap phi - (g / c^2) phi_z - phi_tt / c^2 = 0`, bottom `phi_z = 0`,
/// free surface `phi_tt + g phi_z = 0`; with `phi = cos(pi x) f(z) e^{i w t}`,
/// `f = s2 e^{s1 z} - s1 e^{s2 z}`, `s_{1,2} = g/(2c^2) +- sqrt(g^2/(4c^4) + pi^2 - w^2/c^2)`,
/// and w the root of `-w^2 f(h') + g f'(h') = 0` near [`omega_theory`] (bisection). At k = 1e6:
/// 5.54070 rad/s (-0.0077% from the incompressible 5.54113, mostly the shallower depth); at 1e8:
/// -7.6e-7.
pub fn omega_compressible(h: f64, k: f64) -> f64 {
    let c2 = k / RHO;
    let hc = h * (1.0 - RHO * G * h / (2.0 * k));
    let f = |w: f64| {
        let a = G / (2.0 * c2);
        let b = (a * a + PI * PI - w * w / c2).sqrt();
        let (s1, s2) = (a + b, a - b);
        let (e1, e2) = ((s1 * hc).exp(), (s2 * hc).exp());
        let (f, fp) = (s2 * e1 - s1 * e2, s1 * s2 * (e1 - e2));
        -w * w * f + G * fp
    };
    let w0 = omega_theory(h);
    let (mut lo, mut hi) = (0.9 * w0, 1.1 * w0);
    assert!(f(lo) * f(hi) < 0.0, "no root bracketed");
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The walls of the open tank, bottom first: the faces `X[axis] = side` of [`slip_faces`].
pub const OPEN_TOP: [(usize, f64); 5] = [(2, 0.0), (0, 0.0), (0, 1.0), (1, 0.0), (1, 1.0)];

/// Slip walls on the faces `X[axis] = side` of the unit box, in the order given: the nodes on
/// each face slide on it (`n . r = side`, normal `n = e_axis`, and their gradients stay tangent).
pub fn slip_faces(c: &mut Constraints, faces: &[(usize, f64)]) {
    let mesh = c.mesh().clone();
    for &(axis, side) in faces {
        let nodes = nodes_on_plane(&mesh, axis, side).unwrap();
        let mut n = [0.0; 3];
        n[axis] = 1.0;
        c.slip_plane(&nodes, n, TimeFunction::Constant(side))
            .unwrap();
    }
}

/// The unit-cube tank on `cells^3` elements of `kind`, filled to 1 m, and its reduction.
pub fn tank(kind: ElementKind, cells: usize, mat: Arc<dyn Material>) -> (Model, Reduction) {
    let mesh = Arc::new(Mesh::box_mesh([1.0; 3], [cells; 3], kind, [0.0; 3]).unwrap());
    tank_on(mesh, mat)
}

/// The unit-cube tank on a given mesh of it (e.g. `nx x 1 x nz` bricks for the y-uniform first
/// mode), and its reduction.
pub fn tank_on(mesh: Arc<Mesh>, mat: Arc<dyn Material>) -> (Model, Reduction) {
    let m = Model::new(mesh.clone(), mat).unwrap();
    let mut c = Constraints::new(mesh.clone());
    slip_faces(&mut c, &OPEN_TOP);
    let red = c.reduce().unwrap();
    (m, red)
}

/// The hydrostatic state of the compressible penalty continuum, `p = rho g (h - X3) =
/// -k (J - 1)`: `x3 = X3 - (rho g / k) (h X3 - X3^2 / 2)`, `r_X3 = (0, 0, J(X3))` (quadratic,
/// so a cubic ANCF brick holds it exactly; the mixed form with a linear pressure too).
pub fn hydrostatic_state(m: &Model, k: f64, h: f64) -> Vec<f64> {
    let mesh = m.mesh();
    let dpn = mesh.dofs_per_node();
    let mut e = mesh.reference_state().to_vec();
    let c = RHO * G / k;
    for (n, x) in mesh.nodes().iter().enumerate() {
        let z = x[2];
        e[n * dpn + 2] = z - c * (h * z - 0.5 * z * z);
        if dpn == 12 {
            e[n * dpn + 11] = 1.0 - c * (h - z);
        }
    }
    e
}

/// The first mode's velocity `u = grad phi`, `phi = A cos(pi X1) cosh(pi X3)`, with the nodal
/// gradients' rates `grad u` (it satisfies every wall: `u . n = 0` and `d u_n / d X_t = 0`).
pub fn mode_velocity(m: &Model, a: f64) -> Vec<f64> {
    let mesh = m.mesh();
    let dpn = mesh.dofs_per_node();
    let k = PI;
    let mut v = vec![0.0; mesh.n_dofs()];
    for (n, x) in mesh.nodes().iter().enumerate() {
        let (s, c) = ((k * x[0]).sin(), (k * x[0]).cos());
        let (sh, ch) = ((k * x[2]).sinh(), (k * x[2]).cosh());
        let b = n * dpn;
        v[b] = -a * k * s * ch;
        v[b + 2] = a * k * c * sh;
        if dpn == 12 {
            let kk = a * k * k;
            v[b + 3] = -kk * c * ch; // du1/dX1
            v[b + 5] = -kk * s * sh; // du3/dX1
            v[b + 9] = -kk * s * sh; // du1/dX3
            v[b + 11] = kk * c * ch; // du3/dX3
        }
    }
    v
}

/// Least-squares fit of `s(t) = a sin(w t) + b cos(w t) + c` over w (a scan then golden
/// section on the residual): returns (w, amplitude, relative rms residual).
pub fn fit_sine(t: &[f64], s: &[f64], w_lo: f64, w_hi: f64) -> (f64, f64, f64) {
    let resid = |w: f64| -> (f64, f64) {
        // normal equations of the 3 linear unknowns
        let mut ata = nalgebra::Matrix3::<f64>::zeros();
        let mut atb = nalgebra::Vector3::<f64>::zeros();
        for (&ti, &si) in t.iter().zip(s) {
            let r = nalgebra::Vector3::new((w * ti).sin(), (w * ti).cos(), 1.0);
            ata += r * r.transpose();
            atb += r * si;
        }
        let x = ata.try_inverse().map(|i| i * atb).unwrap_or_default();
        let res: f64 = t
            .iter()
            .zip(s)
            .map(|(&ti, &si)| {
                let f = x[0] * (w * ti).sin() + x[1] * (w * ti).cos() + x[2];
                (si - f).powi(2)
            })
            .sum();
        (res, x[0].hypot(x[1]))
    };
    let n = 400;
    let mut best = (f64::INFINITY, w_lo);
    for i in 0..=n {
        let w = w_lo + (w_hi - w_lo) * i as f64 / n as f64;
        let r = resid(w).0;
        if r < best.0 {
            best = (r, w);
        }
    }
    let dw = (w_hi - w_lo) / n as f64;
    let (mut lo, mut hi) = (best.1 - dw, best.1 + dw);
    let gr = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (x1, x2) = (hi - gr * (hi - lo), lo + gr * (hi - lo));
        if resid(x1).0 < resid(x2).0 {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    let w = 0.5 * (lo + hi);
    let (r, amp) = resid(w);
    let mean = s.iter().sum::<f64>() / s.len() as f64;
    let var: f64 = s.iter().map(|x| (x - mean).powi(2)).sum();
    (w, amp, (r / var).sqrt())
}

/// The first-mode frequency of a free-sloshing run of [`slosh_signal`], fitted to its signal:
/// the first surface mode's amplitude, `s(t) = sum_n w_n cos(pi X1_n) x3_n(t)`
/// over the surface nodes (trapezoid weights in X1), which filters the other standing waves
/// (cos(n pi X1) are orthogonal under those weights) and the bulk compression ripple. Returns
/// the fitted omega, the fit's relative rms residual, the run summary.
pub fn fit_slosh(
    (ts, ss, summary): (Vec<f64>, Vec<f64>, ancf_core::integrator::DynamicSummary),
) -> (f64, f64, ancf_core::integrator::DynamicSummary) {
    let w0 = omega_theory(1.0);
    let (w, _, rel) = fit_sine(&ts, &ss, 0.8 * w0, 1.2 * w0);
    (w, rel, summary)
}

/// One free-sloshing run from the rest state `e0` (the hydrostatic state) plus the first mode
/// of amplitude `a`, `t_end` at `dt`, for [`fit_slosh`]: the times, the first surface mode's amplitude, the summary.
pub fn slosh_signal(
    m: &Model,
    red: &Reduction,
    e0: &[f64],
    a: f64,
    dt: f64,
    t_end: f64,
    rho_inf: f64,
) -> ancf_core::Result<(Vec<f64>, Vec<f64>, ancf_core::integrator::DynamicSummary)> {
    let mesh = m.mesh();
    let dpn = mesh.dofs_per_node();
    let surface: Vec<(usize, f64)> = mesh
        .nodes()
        .iter()
        .enumerate()
        .filter(|(_, x)| (x[2] - 1.0).abs() < 1e-12)
        .map(|(n, x)| {
            let edge = x[0].abs() < 1e-12 || (x[0] - 1.0).abs() < 1e-12;
            (n, (PI * x[0]).cos() * if edge { 0.5 } else { 1.0 })
        })
        .collect();
    let v0 = mode_velocity(m, a);
    let o = DynamicOptions {
        dt,
        t_end,
        rho_inf,
        gravity: Some([0.0, 0.0, -G]),
        max_iterations: 20,
        ..Default::default()
    };
    let (mut ts, mut ss) = (Vec::new(), Vec::new());
    let summary = m.simulate(red, e0, &v0, &o, &mut |info, e, _| {
        ts.push(info.t);
        ss.push(
            surface
                .iter()
                .map(|&(n, w)| w * e[n * dpn + 2])
                .sum::<f64>(),
        );
        Ok(())
    })?;
    Ok((ts, ss, summary))
}

/// `B^T K B` dense and symmetrized.
pub fn reduced_dense(red: &Reduction, k: &ancf_core::CscMatrix) -> nalgebra::DMatrix<f64> {
    let d = red.reduce_matrix(k).to_dense();
    let n = d.len();
    nalgebra::DMatrix::from_fn(n, n, |i, j| 0.5 * (d[i][j] + d[j][i]))
}

/// The first sloshing frequency of the discretization itself: the linearized eigenproblem at the
/// hydrostatic state (`K w = omega^2 M w` on the reduced coordinates, dense), the mode with the
/// largest mass-weighted overlap with the potential-flow first mode. Returns (omega, overlap
/// `|w^T M v| / (|w|_M |v|_M)`). (The free sloshing runs' time signal must agree with it: that is
/// the frequency extraction's error.) Use an inviscid fluid (at rest the viscous stress is zero
/// anyway; the damping matrix is not part of this).
pub fn eigen_omega(m: &Model, red: &Reduction, k: f64) -> (f64, f64) {
    let e = hydrostatic_state(m, k, 1.0);
    let kh = reduced_dense(red, &m.tangent_stiffness(&e).unwrap());
    let mm = reduced_dense(red, m.mass_matrix());
    let l = mm.cholesky().expect("mass SPD").l();
    let li = l.clone().try_inverse().unwrap();
    let a = &li * kh * li.transpose();
    let eig = ((&a + a.transpose()) * 0.5).symmetric_eigen();
    let v = mode_velocity(m, 1.0);
    let y = l.transpose() * nalgebra::DVector::from_vec(red.project(&v));
    let mut best = (0.0, 0.0);
    for (i, &lam) in eig.eigenvalues.iter().enumerate() {
        let c = eig.eigenvectors.column(i).dot(&y).abs();
        if c > best.0 {
            best = (c, lam);
        }
    }
    (best.1.max(0.0).sqrt(), best.0 / y.norm())
}
