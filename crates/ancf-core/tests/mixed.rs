//! The mixed (element pressure, condensed) incompressibility of the Newtonian fluid (issue 10
//! item 2, src/kernel_mixed.rs): its forces are the gradient of its energy, its tangent the
//! derivative of its forces (P0 and P1, deformed random states, with viscosity), rigid motions
//! cost nothing, a homogeneous deformation is projected exactly (mixed = penalty), and the
//! hydrostatic pressure `rho g (h - X3)` is represented exactly by the linear pressure.

#![allow(clippy::needless_range_loop)]

mod common;
#[path = "common/slosh.rs"]
mod slosh;

use ancf_core::{
    ElementKind, Incompressibility, Material, Mesh, Model, NewtonianFluid, PressureSpace,
};
use common::*;
use nalgebra::Matrix3;
use slosh::{hydrostatic_state, tank, G, RHO};
use std::sync::Arc;

const SPACES: [PressureSpace; 3] = [
    PressureSpace::Constant,
    PressureSpace::Linear,
    PressureSpace::Quadratic,
];
const KINDS: [ElementKind; 2] = [ElementKind::Brick3843, ElementKind::TetAncf];

/// A mixed fluid with the stabilization at 0.3 k, so both parts of the volumetric term matter.
fn mixed(mu: f64, k: f64, lambda_v: f64, space: PressureSpace) -> NewtonianFluid {
    NewtonianFluid::new(1000.0, mu, k, lambda_v)
        .unwrap()
        .with_incompressibility(Incompressibility::Mixed(space))
        .with_pressure_stabilization(0.3 * k)
        .unwrap()
}

fn small_mesh(kind: ElementKind) -> Mesh {
    Mesh::box_mesh([1.0, 0.8, 0.6], [2, 1, 1], kind, [0.1, 0.0, -0.2]).unwrap()
}

fn rel_max(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Q = dU/de: central differences of the energy (h = 1e-6, error ~h^2 |U'''| + eps |U| / h, ~1e-9
/// relative) on a deformed random state (|J - 1| ~ 0.1), inviscid so that all of Q is elastic.
/// Tolerance 1e-6: a missing factor or term (e.g. the point value k(J-1) instead of its
/// projection, which differs by O(1) on these states) fails by orders of magnitude.
#[test]
fn mixed_forces_are_the_gradient_of_the_energy() {
    // every (kind, pressure space)
    for (kind, space) in KINDS.into_iter().flat_map(|k| SPACES.map(|s| (k, s))) {
        let m = model(small_mesh(kind), Arc::new(mixed(0.0, 1.0e4, 0.0, space)));
        let e = random_state(m.mesh(), 0.05, 3);
        let q = m.internal_forces(&e).unwrap();
        let h = 1e-6;
        let fd: Vec<f64> = (0..e.len())
            .map(|i| {
                let (ep, em) = common::plus_minus(&e, i, h);
                (m.strain_energy(&ep).unwrap() - m.strain_energy(&em).unwrap()) / (2.0 * h)
            })
            .collect();
        let err = rel_max(&q, &fd);
        // and the projection matters on this state: the penalty's forces differ
        let pen = model(
            small_mesh(kind),
            Arc::new(NewtonianFluid::new(1000.0, 0.0, 1.0e4, 0.0).unwrap()),
        );
        let diff = rel_max(&q, &pen.internal_forces(&e).unwrap());
        eprintln!(
            "{kind:?} {space:?}: |Q - dU/de| / max|Q| = {err:.2e} (penalty differs by {diff:.2e})"
        );
        assert!(err < 1e-6, "{kind:?} {space:?}: {err:.2e}");
        assert!(
            diff > 1e-5,
            "{kind:?} {space:?}: mixed = penalty ({diff:.2e})"
        );
    }
}

/// K = dQ/de at fixed e' against central differences of the forces, with a viscous stress of the
/// size of the volumetric one (mu 10 at rates ~50/s against k |J - 1| ~ 1e3), so the viscous
/// F-dependence and the rank-n_p term both matter; and without velocities (the structured
/// kernel at rest, `element_tangent_mixed_at_rest`). Tolerance 1e-7 of max|K| (as
/// tests/fluid.rs: truncation and round-off ~1e-10).
#[test]
fn mixed_tangent_is_the_derivative_of_the_forces() {
    for kind in KINDS {
        for space in SPACES {
            let m = model(small_mesh(kind), Arc::new(mixed(10.0, 1.0e4, 3.0, space)));
            let e = random_state(m.mesh(), 0.05, 4);
            let v = common::random_velocity(m.mesh(), 50.0, 5);
            let k = m.pattern();
            let mut k = k;
            m.add_tangent(&e, Some(&v), 1.0, &mut k).unwrap();
            let kd = k.to_dense();
            let kmax = kd.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            let err = common::fd_error(&kd, &e, 1e-6, |x| {
                m.internal_forces_with_velocity(x, Some(&v)).unwrap()
            });
            eprintln!("{kind:?} {space:?}: |K - FD| / max|K| = {:.2e}", err / kmax);
            assert!(err < 1e-7 * kmax, "{kind:?} {space:?}: {:.2e}", err / kmax);
            // without velocities: the structured kernel at rest (blocks a <= b, mirrored)
            let mut k0 = m.pattern();
            m.add_tangent(&e, None, 1.0, &mut k0).unwrap();
            let kd = k0.to_dense();
            let kmax = kd.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            let err = common::fd_error(&kd, &e, 1e-6, |x| m.internal_forces(x).unwrap());
            eprintln!(
                "{kind:?} {space:?} at rest: |K - FD| / max|K| = {:.2e}",
                err / kmax
            );
            assert!(
                err < 1e-7 * kmax,
                "{kind:?} {space:?} at rest: {:.2e}",
                err / kmax
            );
        }
        // inviscid: the mixed tangent is symmetric (Cholesky applies; the structured kernel at
        // rest assembles blocks a <= b and mirrors them, so what is checked is that the mirror
        // is the derivative: the whole matrix against differences of the forces)
        let m = model(
            small_mesh(kind),
            Arc::new(mixed(0.0, 1.0e4, 0.0, PressureSpace::Linear)),
        );
        assert!(m.has_symmetric_tangent());
        let e = random_state(m.mesh(), 0.05, 6);
        let kd = m.tangent_stiffness(&e).unwrap().to_dense();
        let kmax = kd.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        let err = common::fd_error(&kd, &e, 1e-6, |x| m.internal_forces(x).unwrap());
        assert!(err < 1e-7 * kmax, "{kind:?} inviscid: {:.2e}", err / kmax);
    }
}

/// A homogeneous deformation `r -> A r + c` has J constant, which the projection keeps exactly:
/// the mixed energy and forces equal the penalty's (to round-off, 1e-12), for both spaces; and a
/// rigid motion of a deformed state changes neither the energy nor |Q| (frame invariance), and
/// leaves no force at the reference.
#[test]
fn homogeneous_deformation_and_rigid_motion() {
    let a = Matrix3::new(1.05, 0.1, -0.02, 0.03, 0.97, 0.05, -0.04, 0.02, 1.08);
    for kind in KINDS {
        let pen = model(
            small_mesh(kind),
            Arc::new(NewtonianFluid::new(1000.0, 0.0, 1.0e6, 0.0).unwrap()),
        );
        let e = affine_state(
            pen.mesh(),
            pen.mesh().reference_state(),
            &a,
            [0.1, -0.2, 0.3],
        );
        let (wp, qp) = (
            pen.strain_energy(&e).unwrap(),
            pen.internal_forces(&e).unwrap(),
        );
        let rot = rotation([0.3, -1.0, 0.5], 0.7);
        for space in SPACES {
            let m = model(small_mesh(kind), Arc::new(mixed(0.0, 1.0e6, 0.0, space)));
            let (wm, qm) = (m.strain_energy(&e).unwrap(), m.internal_forces(&e).unwrap());
            assert!(
                (wm - wp).abs() < 1e-12 * wp,
                "{kind:?} {space:?}: W {wm} vs {wp}"
            );
            let err = rel_max(&qp, &qm);
            assert!(err < 1e-12, "{kind:?} {space:?}: Q differs by {err:.2e}");
            let q0 = m.internal_forces(m.mesh().reference_state()).unwrap();
            // (round-off of J = 1: eps k per point)
            assert!(
                norm(&q0) < 1e-8 * 1.0e6,
                "{kind:?} {space:?}: force at rest {:.2e}",
                norm(&q0)
            );
            // rigid motion of a non-homogeneous deformed state
            let ed = random_state(m.mesh(), 0.05, 7);
            let er = affine_state(m.mesh(), &ed, &rot, [1.0, 2.0, -0.5]);
            let (w1, w2) = (m.strain_energy(&ed).unwrap(), m.strain_energy(&er).unwrap());
            let (n1, n2) = (
                norm(&m.internal_forces(&ed).unwrap()),
                norm(&m.internal_forces(&er).unwrap()),
            );
            assert!(
                (w1 - w2).abs() < 1e-12 * w1,
                "{kind:?} {space:?}: W {w1} vs {w2}"
            );
            assert!(
                (n1 - n2).abs() < 1e-11 * n1,
                "{kind:?} {space:?}: |Q| {n1} vs {n2}"
            );
        }
    }
}

/// Hydrostatics with the linear pressure: at the compressed column of the penalty continuum
/// (`p = rho g (h - X3) = -k (J - 1)`, `x3` quadratic in X3, which the cubic brick holds
/// exactly), the mixed P1 pressure at every quadrature point equals `rho g (h - X3)` to
/// round-off (1e-10 rho g h: J - 1 is linear in X3, so its projection onto P1 is itself), and the
/// reduced residual `B^T (Q_int - Q_g)` vanishes to round-off of the forces (1e-10 of rho g V):
/// it is the discrete equilibrium. With P0 (constant per element) the pressure is the element
/// mean: off by up to rho g (h/cells)/2 at the points, by construction (checked too, so the test
/// can tell the spaces apart).
#[test]
fn hydrostatic_pressure_is_exact_with_the_linear_pressure() {
    let (k, h, cells) = (1.0e6, 1.0, 2);
    for space in [PressureSpace::Constant, PressureSpace::Linear] {
        let mat = mixed(1.0e-3, k, 0.0, space);
        let (m, red) = tank(ElementKind::Brick3843, cells, Arc::new(mat));
        let e = hydrostatic_state(&m, k, h);
        let p = m.point_pressures(&e).unwrap();
        let mesh = m.mesh();
        let eo = mesh.reference_state();
        let pg = RHO * G * h;
        let mut worst: f64 = 0.0;
        for el in 0..mesh.n_elements() {
            let geo = m.geometry().of(el);
            let xo = mesh.gather::<32>(el, eo);
            for q in 0..geo.nq {
                let x3: f64 = (0..32).map(|a| geo.n[q * 32 + a] * xo[2][a]).sum();
                worst = worst.max((p[el * geo.nq + q] - RHO * G * (h - x3)).abs() / pg);
            }
        }
        let fint = m.internal_forces(&e).unwrap();
        let grav = m.gravity_forces([0.0, 0.0, -G]);
        let r: Vec<f64> = fint.iter().zip(&grav).map(|(a, b)| a - b).collect();
        let rr = norm(&red.reduce_vector(&r)) / (RHO * G * m.volume());
        eprintln!("{space:?}: |p - rho g (h - X3)| / (rho g h) <= {worst:.2e}; |B^T R| / (rho g V) = {rr:.2e}");
        match space {
            PressureSpace::Linear => {
                assert!(worst < 1e-10, "P1 pressure off by {worst:.2e}");
                assert!(rr < 1e-10, "P1 residual {rr:.2e}");
            }
            _ => {
                assert!(worst > 0.1 / cells as f64, "P0 should be the element mean");
            }
        }
    }
}

/// Bad input: a single-point rule cannot carry a linear pressure (singular Gram matrix): a clear
/// error naming the element, not a panic; unknown names are errors naming the choices.
#[test]
fn degenerate_pressure_space_and_names() {
    let mesh = Mesh::box_mesh([1.0; 3], [1, 1, 1], ElementKind::Tet4, [0.0; 3]).unwrap();
    let mat: Arc<dyn Material> = Arc::new(mixed(0.0, 1e6, 0.0, PressureSpace::Linear));
    let rule = ancf_core::quadrature::QuadratureRule {
        points: vec![[0.25, 0.25, 0.25]],
        weights: vec![1.0 / 6.0],
    };
    match Model::with_rule(Arc::new(mesh), mat, rule) {
        Ok(_) => panic!("a one-point rule with P1 must fail"),
        Err(e) => assert!(e.to_string().contains("Gram"), "{e}"),
    }
    let err = Incompressibility::parse("locking").unwrap_err().to_string();
    assert!(err.contains("penalty") && err.contains("mixed"), "{err}");
    for name in [
        "penalty",
        "mixed",
        "mixed_constant",
        "mixed_linear",
        "mixed_quadratic",
        "mixed_cubic",
    ] {
        let i = Incompressibility::parse(name).unwrap();
        assert_eq!(Incompressibility::parse(i.name()).unwrap(), i);
    }
}

/// Scenes: `[material] incompressibility = "mixed"` (and `pressure_stabilization`) build a
/// mixed fluid; a bad name or a negative k_s is an error naming the field; a solid with either
/// field is an error naming it.
#[test]
fn scene_fields_build_the_mixed_fluid() {
    use ancf_core::scene::Scene;
    let base = "[mesh]\nelement = \"brick\"\nsize = [1.0, 1.0, 1.0]\ncells = [1, 1, 1]\n\
                [material]\nmodel = \"newtonian_fluid\"\ndensity = 1000.0\nviscosity = 1e-3\n\
                bulk_modulus = 1e8\n";
    // a fluid scene is a dynamic one (its static problem is singular and refused)
    let dynamics = "[dynamics]\nt_end = 0.01\ndt = 0.01\n";
    let build =
        |extra: &str| Scene::from_toml(&format!("{base}{extra}{dynamics}")).and_then(|s| s.build());
    let (m, _, _) = build("incompressibility = \"mixed\"\npressure_stabilization = 2e5\n").unwrap();
    let f = m.terms();
    assert_eq!(
        f.incompressibility,
        Incompressibility::Mixed(PressureSpace::Linear)
    );
    assert_eq!(f.pressure_stabilization, 2e5);
    let (m, _, _) = build("").unwrap();
    let f = m.terms();
    assert_eq!(f.incompressibility, Incompressibility::Penalty);
    let e = build("incompressibility = \"bbar\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("material.incompressibility"), "{e}");
    let e = build("incompressibility = \"mixed\"\npressure_stabilization = -1.0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("pressure_stabilization"), "{e}");
    let solid = "[mesh]\nelement = \"brick\"\nsize = [1.0, 1.0, 1.0]\ncells = [1, 1, 1]\n\
                 [material]\nmodel = \"neo_hookean\"\ndensity = 1000.0\nyoung_modulus = 1e6\n\
                 poisson_ratio = 0.3\nincompressibility = \"mixed\"\n";
    let e = Scene::from_toml(solid)
        .and_then(|s| s.build())
        .unwrap_err()
        .to_string();
    assert!(e.contains("material.incompressibility"), "{e}");
}

/// The pressure a probe reads under the mixed form is the law's projected pressure, at any point
/// of any element: at the quadrature points of each element of a 2-element mesh (the two share
/// one deduplicated geometry and pressure basis, so the second one exercises the shift between
/// their centroids) [`Model::point_pressure`] equals [`Model::point_pressures`] (computed by the
/// kernels) to round-off, for P0, P1 and P2 and both element kinds, at a random deformed state
/// where J varies within the element (so the projection differs from the pointwise
/// `-k (J - 1)` by far more than the tolerance: checked, so a probe still reading the pointwise
/// value fails); and the scene probe (`Probe::locate_in_model` + `evaluate`) reads the same.
#[test]
fn pressure_probe_reads_the_mixed_law_pressure() {
    use ancf_core::output::probe::Probe;
    use ancf_core::scene::spec::{ProbeKind, ProbeSpec};
    let k = 1.0e8;
    for kind in KINDS {
        for space in SPACES {
            let mesh = small_mesh(kind);
            let m = Model::new(Arc::new(mesh), Arc::new(mixed(1e-3, k, 0.0, space))).unwrap();
            let mesh = m.mesh().clone();
            let e = random_state(&mesh, 0.03, 7);
            let pq = m.point_pressures(&e).unwrap();
            let nq = m.rule().len();
            let (mut worst, mut apart): (f64, f64) = (0.0, 0.0);
            let scale = pq.iter().fold(0.0f64, |a, p| a.max(p.abs()));
            for el in 0..mesh.n_elements() {
                for (q, &xi) in m.rule().points.iter().enumerate() {
                    let (j, p) = m.point_pressure(el, xi, &e).unwrap();
                    worst = worst.max((p - pq[el * nq + q]).abs() / scale);
                    apart = apart.max((p + k * (j - 1.0)).abs() / scale);
                }
            }
            eprintln!("{kind:?} {space:?}: |probe - kernel| <= {worst:.1e}, |probe - pointwise| up to {apart:.2} (of max |p| = {scale:.3e})");
            assert!(worst < 1e-9, "{kind:?} {space:?}: probe off by {worst:.2e}");
            assert!(
                apart > 1e-3,
                "{kind:?} {space:?}: the state does not tell the readings apart"
            );
            // the scene probe at the last element's first quadrature point
            let el = mesh.n_elements() - 1;
            let xi = m.rule().points[0];
            let (x, _) = mesh.evaluate(el, xi, mesh.reference_state()).unwrap();
            let spec = ProbeSpec {
                name: "P".into(),
                kind: ProbeKind::Pressure,
                point: Some([x[0], x[1], x[2]]),
                elements: None,
                direction: None,
                body: None,
                part: None,
            };
            let probe = Probe::locate_in_model(0, &spec, &m, &[], Some(k)).unwrap();
            let mut out = Vec::new();
            probe
                .evaluate(&mesh, &e, &vec![0.0; e.len()], &mut out)
                .unwrap();
            let (j, p) = m.point_pressure(el, xi, &e).unwrap();
            // the probe locates the point itself (Newton on the map): its parameters agree with
            // xi to ~1e-12, not bitwise
            assert!(
                (out[0] - j).abs() < 1e-9 && (out[1] - p).abs() < 1e-8 * scale,
                "{kind:?} {space:?}: probe {out:?} vs ({j}, {p})"
            );
        }
    }
}
