//! The hex8 fluid in the open tank (issue 10 items 2 and 4): what the trilinear brick needs
//! before it can slosh, measured on the linearized spectrum of the water cube (1 m, k = 1e6 Pa,
//! walls x-, x+, y-, y+, bottom; the slip walls eliminated like every linear constraint).
//!
//! - Divergence-free modes: the null space of the reduced stiffness `B^T K B` at the stress-free
//!   reference (a fluid has no deviatoric stiffness, so K is the penalty's `k (grad . u)^2` alone
//!   and its null space is the motions with `J = 1` at every quadrature point).
//! - Sloshing: `omega^2` of `B^T K(e*) B v = omega^2 B^T M B v` at the hydrostatic equilibrium
//!   e* (the prestress `p = rho g (h - X3)` gives the gravity restoring force); potential flow:
//!   `omega_1 = sqrt(g k1 tanh(k1 h))`, `k1 = pi / L` = 5.541 rad/s (5.5407 for the penalty
//!   continuum at k = 1e6).
//!
//! Measured (`-- --nocapture`; "sloshing": the stable mode closest, mass-weighted, to the
//! potential-flow mode `grad(cos(pi X1) cosh(pi X3))`):
//! ```text
//!  cells  free | 2^3: div-free  sloshing      | 1-point, Q1/P0: div-free  sloshing  omega^2<0
//!  1^3      4  |      0        54.77 (+888%) |         3 (75%)         -          0 / 0
//!  2^3     36  |      0        62.88         |        28 (78%)   7.118 (+28%)     3 / 7
//!  4^3    250  |      0        11.73 (+112%) |       186 (74%)   5.987 (+8.0%)   45 / 75
//!  6^3    784  |      0         8.33 (+50%)  |       568 (72%)   5.719 (+3.2%)  175 / 255
//! ```
//! (most negative omega^2 on 6^3: -159 (1-point), -297 s^-2 (Q1/P0), growth times ~0.06 s.)
//! So the fully integrated hex8 fluid is completely locked (not one divergence-free mode: 8
//! volumetric constraints per element against 3 DOF per node), its sloshing comes down only
//! slowly (+112%, +50%). Relaxing the volumetric term to one value per element (the 1-point rule
//! or the mean dilatation Q1/P0, "selective integration" for a fluid, which has no deviatoric
//! stiffness) frees three quarters of the DOF and gives the right sloshing mode with O(h^2)
//! convergence, but leaves the hydrostatic state unstable: the pressure prestress acting on the
//! freed vortical / hourglass modes (measured growing with refinement; the Q1/P0 Hessian checked
//! against its energy below). This is why LS-DYNA's fluid bricks need hourglass control, and
//! what the hex8 sloshing comparison will need on top of `incompressibility = "mixed"`: a
//! Flanagan-Belytschko hourglass stiffness of 0.2 rho g h h_el removes every unstable mode here
//! (sloshing then +15% on 4^3, +8.1% on 6^3; see the last test).

mod common;
#[path = "common/spectrum.rs"]
mod spectrum;

use ancf_core::curvature::shape_derivatives_x;
use ancf_core::quadrature::gauss_cube;
use ancf_core::scene::build::parts;
use ancf_core::scene::Scene;
use ancf_core::{Model, Reduction};
use nalgebra::{DMatrix, DVector};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spectrum::{dense, potential_mode, sym, Closest, Spectrum};
use std::sync::Arc;

const G: f64 = 9.81;
const K: f64 = 1.0e6;

/// The volumetric form of the linearization.
#[derive(Clone, Copy, PartialEq)]
enum Volumetric {
    /// Q1/P0 plus a Flanagan-Belytschko hourglass stiffness (coefficient, see [`hourglass`]).
    MeanDilatationHourglass(f64),
    /// The penalty at every point of a `n^3` Gauss rule.
    Rule(usize),
    /// Q1/P0 (mean dilatation): the penalty of the element mean `Jbar = int J dV / V_e`,
    /// energy `k V_e (Jbar - 1)^2 / 2`, built here from the 2^3 model (see [`q1p0_shift`]).
    MeanDilatation,
}

/// `K_Q1P0 - K_2^3` at a state with J constant in every element (the reference, the
/// hydrostatic column): the Hessians of `k V_e (Jbar - 1)^2 / 2` and of `int k (J - 1)^2 / 2 dV`
/// share the term `k (J - 1) int d2J dV` there, so they differ by
/// `(k / V_e) b b^T - k int dJ dJ^T dV` per element, `b = int dJ dV`, `dJ/de_(a,i) = J (F^-T g_a)_i`.
fn q1p0_shift(model: &Model, e: &[f64], k: f64) -> DMatrix<f64> {
    let mesh = model.mesh();
    let n = mesh.n_dofs();
    let mut out = DMatrix::zeros(n, n);
    let rule = model.rule();
    for el in 0..mesh.n_elements() {
        let nodes = mesh.element_nodes(el);
        let dofs: Vec<usize> = nodes
            .iter()
            .flat_map(|&a| [3 * a, 3 * a + 1, 3 * a + 2])
            .collect();
        let mut b = DVector::zeros(24);
        let mut full = DMatrix::zeros(24, 24);
        let mut volume = 0.0;
        for (xi, w) in rule.points.iter().zip(&rule.weights) {
            let (_, g, _) = shape_derivatives_x(mesh, el, *xi).unwrap();
            let sh = mesh.effective_shape(el, *xi, false);
            let dv = w * mesh
                .parameter_gradient(el, &sh, mesh.reference_state())
                .determinant();
            let (_, f) = mesh.evaluate(el, *xi, e).unwrap();
            let j = f.determinant();
            let fit = f.try_inverse().unwrap().transpose();
            let mut dj = DVector::zeros(24);
            for a in 0..8 {
                let v = j * (fit * g[a]);
                for i in 0..3 {
                    dj[3 * a + i] = v[i];
                }
            }
            b += &dj * dv;
            full += &dj * dj.transpose() * (k * dv);
            volume += dv;
        }
        let local = &b * b.transpose() * (k / volume) - full;
        for (p, &dp) in dofs.iter().enumerate() {
            for (q, &dq) in dofs.iter().enumerate() {
                out[(dp, dq)] += local[(p, q)];
            }
        }
    }
    out
}

/// Flanagan-Belytschko hourglass stiffness, `alpha rho g h h_el sum_q gamma_q gamma_q^T` per
/// element and spatial component: `gamma_q = h_q - (h_q . x_b) B_b` with the four hourglass base
/// vectors `h_q` (products of the nodes' +-1 parameter signs) made orthogonal to every linear
/// field (B: the shape-function X-gradients at the centre), so it resists only the hourglass
/// modes; `alpha` is relative to the bottom pressure times the element size.
fn hourglass(model: &Model, alpha: f64) -> DMatrix<f64> {
    let mesh = model.mesh();
    let n = mesh.n_dofs();
    let mut out = DMatrix::zeros(n, n);
    let el0 = mesh.element();
    let sign: Vec<[f64; 3]> = (0..8)
        .map(|a| el0.node_param(a).map(|t| 2.0 * t - 1.0))
        .collect();
    let base: [Vec<f64>; 4] = [
        sign.iter().map(|s| s[0] * s[1]).collect(),
        sign.iter().map(|s| s[1] * s[2]).collect(),
        sign.iter().map(|s| s[2] * s[0]).collect(),
        sign.iter().map(|s| s[0] * s[1] * s[2]).collect(),
    ];
    for el in 0..mesh.n_elements() {
        let nodes = mesh.element_nodes(el);
        let (_, g, _) = shape_derivatives_x(mesh, el, [0.5; 3]).unwrap();
        let x: Vec<[f64; 3]> = nodes.iter().map(|&a| mesh.nodes()[a]).collect();
        let size = (0..3)
            .map(|d| x[6][d] - x[0][d])
            .fold(0.0f64, |s, v| s.max(v.abs()));
        let c = alpha * 1000.0 * G * 1.0 * size;
        for h in &base {
            let hx: [f64; 3] = std::array::from_fn(|j| (0..8).map(|b| h[b] * x[b][j]).sum());
            let gamma: Vec<f64> = (0..8)
                .map(|a| h[a] - (0..3).map(|j| hx[j] * g[a][j]).sum::<f64>())
                .collect();
            let norm2: f64 = gamma.iter().map(|v| v * v).sum();
            for a in 0..8 {
                for b in 0..8 {
                    for i in 0..3 {
                        out[(3 * nodes[a] + i, 3 * nodes[b] + i)] +=
                            c * gamma[a] * gamma[b] / norm2;
                    }
                }
            }
        }
    }
    out
}

/// The water cube on `n^3` hex8 cells at hydrostatic equilibrium.
struct Column {
    /// With the `quad^3` rule for forces and tangent.
    model: Arc<Model>,
    /// With the full 2^3 rule (the mass; a 1-point rule leaves M singular).
    full: Model,
    red: Reduction,
    /// The hydrostatic equilibrium e*.
    e: Vec<f64>,
}

fn column(n: usize, quad: usize) -> Column {
    let text = common::water_cube_hex8(n, K, G, "incompressibility = \"penalty\"");
    let p = parts(&Scene::from_toml(&text).unwrap()).unwrap();
    let red: Reduction = p.constraints.reduce().unwrap();
    // scenes refuse a 1-point hex8 rule (singular mass): the model is built here directly
    let full = Model::new(p.model.mesh().clone(), p.model.material().clone()).unwrap();
    let rule = gauss_cube([quad; 3]).unwrap();
    let model = Arc::new(
        Model::with_rule(p.model.mesh().clone(), p.model.material().clone(), rule).unwrap(),
    );
    // Hydrostatic equilibrium, solved with the full rule: it is one-dimensional (u3(X3), linear
    // in each element), so F is constant in every element and each rule (and the element mean
    // of Q1/P0) gives the same forces there: checked on the reduced residual.
    let (e, res) = spectrum::hydrostatic(&full, &model, &red, G);
    assert!(
        res < 1e-8 * 1000.0 * G,
        "{quad}^3 rule: not in equilibrium ({res:e} N)"
    );
    Column {
        model,
        full,
        red,
        e,
    }
}

/// The spectrum of the water cube on `n^3` hex8 cells with the volumetric form `vol` at the
/// hydrostatic equilibrium ("sloshing": the eigenspace closest to the potential-flow mode), and
/// its divergence-free modes: the null space of the reduced stiffness at the reference.
fn spectrum(n: usize, vol: Volumetric) -> (Spectrum, usize) {
    let quad = match vol {
        Volumetric::Rule(q) => q,
        Volumetric::MeanDilatation | Volumetric::MeanDilatationHourglass(_) => 2,
    };
    let c = column(n, quad);
    let m = &c.model;
    let b = dense(&c.red.b);
    let mfull = dense(c.full.mass_matrix());
    let stiffness = |e: &[f64]| {
        let k = dense(&m.tangent_stiffness(e).unwrap());
        match vol {
            Volumetric::MeanDilatation => k + q1p0_shift(m, e, K),
            Volumetric::MeanDilatationHourglass(a) => k + q1p0_shift(m, e, K) + hourglass(m, a),
            Volumetric::Rule(_) => k,
        }
    };
    let e0 = m.mesh().reference_state().to_vec();
    let k0 = sym(b.transpose() * stiffness(&e0) * &b);
    let kmax = k0.amax();
    let divergence_free = k0
        .symmetric_eigenvalues()
        .iter()
        .filter(|v| v.abs() < 1e-9 * kmax)
        .count();
    let target = potential_mode(m.mesh());
    let s = spectrum::spectrum(&b, &mfull, &stiffness(&c.e), &target, Closest::Eigenspace);
    (s, divergence_free)
}

/// The Q1/P0 linearization [`q1p0_shift`] is the Hessian of its energy: at the hydrostatic state
/// of 2^3 cells, `d . (K_2^3 + shift) d` against the central second difference of
/// `U(e) = sum_e k V_e (Jbar_e - 1)^2 / 2` along random directions (step 1e-4 of the size:
/// truncation ~1e-8 relative; tolerance 1e-5), and the 2^3 model's tangent against its own
/// strain energy the same way.
#[test]
fn mean_dilatation_linearization_is_the_energy_hessian() {
    let c = column(2, 2);
    let m = &c.model;
    let mesh = m.mesh();
    let rule = m.rule().clone();
    let energy = |e: &[f64]| -> f64 {
        (0..mesh.n_elements())
            .map(|el| {
                let (mut jv, mut v) = (0.0, 0.0);
                for (xi, w) in rule.points.iter().zip(&rule.weights) {
                    let sh = mesh.effective_shape(el, *xi, false);
                    let dv = w * mesh
                        .parameter_gradient(el, &sh, mesh.reference_state())
                        .determinant();
                    jv += mesh.evaluate(el, *xi, e).unwrap().1.determinant() * dv;
                    v += dv;
                }
                0.5 * K * v * (jv / v - 1.0).powi(2)
            })
            .sum()
    };
    let k = dense(&m.tangent_stiffness(&c.e).unwrap());
    let kmd = &k + q1p0_shift(m, &c.e, K);
    let mut r = StdRng::seed_from_u64(87);
    let h = 1e-4;
    for _ in 0..5 {
        let d = DVector::from_fn(mesh.n_dofs(), |_, _| r.random::<f64>() - 0.5);
        let at =
            |s: f64| -> Vec<f64> { c.e.iter().zip(d.iter()).map(|(e, d)| e + s * d).collect() };
        let second = |f: &dyn Fn(&[f64]) -> f64| (f(&at(h)) - 2.0 * f(&c.e) + f(&at(-h))) / (h * h);
        let fd_md = second(&energy);
        let fd_full = second(&|e| m.strain_energy(e).unwrap());
        let (an_md, an_full) = (d.dot(&(&kmd * &d)), d.dot(&(&k * &d)));
        println!(
            "d.K.d: Q1/P0 {an_md:.6e} vs FD {fd_md:.6e}; 2^3 {an_full:.6e} vs FD {fd_full:.6e}"
        );
        assert!(
            (an_md - fd_md).abs() < 1e-5 * an_full.abs(),
            "Q1/P0: {an_md} vs {fd_md}"
        );
        assert!(
            (an_full - fd_full).abs() < 1e-5 * an_full.abs(),
            "2^3: {an_full} vs {fd_full}"
        );
    }
}

/// The table of the module doc, asserted (omega_1 = 5.5411 rad/s):
/// - 2^3 rule: no divergence-free mode on any mesh (locked), a stable spectrum, and the
///   sloshing-shaped mode far too stiff (more than +40% on 6^3 cells), falling under refinement;
/// - 1-point rule and Q1/P0: over 70% of the free DOF divergence-free (the same null space: on a
///   parallelepiped the element mean of `div u` is its centre value), the sloshing mode within
///   4% on 6^3 cells and converging (O(h^2): +28%, +8.0%, +3.2%), but from 2^3 cells on modes
///   with `omega^2 < 0` below -10 s^-2 (of size p / (rho h_el^2): the hydrostatic prestress on
///   the freed vortical and hourglass modes), more of them with every refinement.
#[test]
fn hex8_fluid_locks_with_the_full_rule_and_is_unstable_without_it() {
    let (k1, h) = (std::f64::consts::PI, 1.0);
    let omega1 = (G * k1 * (k1 * h).tanh()).sqrt();
    let mut previous = [f64::INFINITY; 2];
    let mut negatives = [0usize; 2];
    for n in [1, 2, 4, 6] {
        let (full, full_divergence_free) = spectrum(n, Volumetric::Rule(2));
        let relaxed = [
            spectrum(n, Volumetric::Rule(1)),
            spectrum(n, Volumetric::MeanDilatation),
        ];
        println!(
            "hex8 {n}^3: {} free DOF; 2^3 rule: {} divergence-free, lowest omega {:.4}, sloshing \
             mode {:.4} rad/s ({:+.1}%, overlap {:.2})",
            full.free,
            full_divergence_free,
            full.omega2[0].sqrt(),
            full.sloshing,
            100.0 * (full.sloshing / omega1 - 1.0),
            full.overlap
        );
        assert_eq!(full_divergence_free, 0, "{n}^3: the full rule locks");
        assert!(full.omega2[0] > 0.0, "{n}^3: full rule unstable");
        if n >= 2 {
            assert!(
                full.sloshing < previous[0],
                "{n}^3: {} after {}",
                full.sloshing,
                previous[0]
            );
            previous[0] = full.sloshing;
        }
        for (k, (name, (s, divergence_free))) in
            ["1-point", "Q1/P0"].iter().zip(&relaxed).enumerate()
        {
            let neg = s.omega2.iter().filter(|w| **w < -1e-6).count();
            println!(
                "    {name}: {} divergence-free ({:.0}%), {neg} modes with omega^2 < 0 (min \
                 {:.3e}), sloshing mode {:.4} rad/s ({:+.2}%, overlap {:.2})",
                divergence_free,
                100.0 * *divergence_free as f64 / s.free as f64,
                s.omega2[0],
                s.sloshing,
                100.0 * (s.sloshing / omega1 - 1.0),
                s.overlap
            );
            assert!(
                *divergence_free as f64 > 0.7 * s.free as f64,
                "{name} {n}^3"
            );
            assert_eq!(*divergence_free, relaxed[0].1, "{name} {n}^3");
            if n >= 2 {
                assert!(
                    s.omega2[0] < -10.0,
                    "{name} {n}^3: min omega^2 {}",
                    s.omega2[0]
                );
                assert!(neg > negatives[k], "{name} {n}^3: {neg} unstable modes");
                assert!(
                    s.sloshing < previous[1] + 1e-9,
                    "{name} {n}^3: {}",
                    s.sloshing
                );
                negatives[k] = neg;
            }
        }
        if n >= 2 {
            previous[1] = relaxed[1].0.sloshing;
        }
        if n == 6 {
            assert!(
                full.sloshing > 1.4 * omega1,
                "6^3 full rule: {}",
                full.sloshing
            );
            for (s, _) in &relaxed {
                assert!(
                    (s.sloshing / omega1 - 1.0).abs() < 0.04,
                    "6^3: {}",
                    s.sloshing
                );
            }
        }
    }
}

/// Hourglass control (measured here in the linearization; the element code has none yet): the
/// Flanagan-Belytschko stiffness [`hourglass`] on top of Q1/P0, coefficient alpha relative to
/// `rho g h h_el`. Measured (negative omega^2 count (min), sloshing mode):
/// ```text
///  alpha   4^3 cells                6^3 cells
///  0       75 (-181), 5.987 (+8.0%)  255 (-297), 5.719 (+3.2%)
///  0.1      2 (-0.05), -             2 (-0.05), -
///  0.2      0,        6.383 (+15%)   0,        5.988 (+8.1%)
///  0.5      0,        6.462 (+17%)   0,        6.307 (+14%)
///  1        0,        7.874 (+42%)   0,        6.182 (+12%)
///  10       0,        9.406          0,        6.923
/// ```
/// (at alpha = 0.1 the mode closest to the sloshing shape mixes with the slow spurious ones: no
/// clean frequency). So a stiffness-type hourglass control of about alpha = 0.2 removes every
/// unstable mode of the hydrostatic state, at the price of a stiffer sloshing (+8.1% on 6^3,
/// falling with h since the control scales with h_el). Asserted: alpha = 0.2 on 4^3 and 6^3 has
/// no omega^2 < 0, and the sloshing error falls and is below 10% on 6^3.
#[test]
fn hourglass_stiffness_stabilizes_the_mean_dilatation_column() {
    let omega1 = (G * std::f64::consts::PI * std::f64::consts::PI.tanh()).sqrt();
    let mut previous = f64::INFINITY;
    for n in [4, 6] {
        let (s, _) = spectrum(n, Volumetric::MeanDilatationHourglass(0.2));
        let (neg, err) = s.report(&format!("hex8 {n}^3 Q1/P0 + hourglass 0.2"), omega1);
        assert_eq!(neg, 0, "{n}^3: unstable modes left, min {}", s.omega2[0]);
        assert!(err.abs() < previous, "{n}^3: sloshing error {err}");
        previous = err.abs();
    }
    assert!(previous < 0.10, "6^3 sloshing error {previous}");
}
