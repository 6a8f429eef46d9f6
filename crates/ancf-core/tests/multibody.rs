//! Rigid bodies in natural coordinates and joints (issue 5): the rigid pendulum against
//! 2 pi sqrt(I / (m g l)), energy conservation at large amplitude, rigidity at tolerance, and a
//! soft bar hanging from a rigid body through spherical joints.

mod common;
use ancf_core::constraint::ConstraintRow;
use ancf_core::dynamics::DynamicOptions;
use ancf_core::multibody::{MultibodySystem, RigidBody};
use ancf_core::reduce::Reduction;
use ancf_core::{ElementKind, Mesh, Model, NeoHookean};
use nalgebra::{Matrix3, Vector3};
use std::sync::Arc;

const G: f64 = 9.81;

/// A one-brick mesh far from the bodies, held fixed: the systems need a model, it takes no part.
fn idle_model() -> (Arc<Mesh>, Model) {
    common::bar_at(
        [0.1, 0.1, 0.1],
        [1, 1, 1],
        [5.0, 5.0, 5.0],
        Arc::new(NeoHookean::new(1e6, 0.3, 1000.0).unwrap()),
    )
}

/// Every mesh coordinate held at its reference value.
fn fixed_mesh_rows(mesh: &Mesh) -> Vec<ConstraintRow> {
    (0..mesh.n_dofs())
        .map(|d| ConstraintRow {
            name: format!("fixed {d}"),
            entries: vec![(d, 1.0)],
            rhs: mesh.reference_state()[d],
            rhs_fn: None,
        })
        .collect()
}

/// The history of the bar's point `(el, xi)` over a run of `model` alone.
fn bar_history(
    model: &Model,
    red: &Reduction,
    e0: &[f64],
    v0: &[f64],
    opts: &DynamicOptions,
    (el, xi): (usize, [f64; 3]),
) -> Vec<Vector3<f64>> {
    let mut out = Vec::new();
    model
        .simulate(red, e0, v0, opts, &mut |_, e, _| {
            out.push(model.mesh().evaluate(el, xi, e)?.0);
            Ok(())
        })
        .unwrap();
    out
}

/// The largest distance between the points of two histories.
fn largest_distance(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max)
}

/// Rotation by `a` about X2.
fn rot_y(a: f64) -> Matrix3<f64> {
    Matrix3::new(a.cos(), 0.0, a.sin(), 0.0, 1.0, 0.0, -a.sin(), 0.0, a.cos())
}

/// Mean period from the downward zero crossings of a sampled signal (t, x).
fn period_from_crossings(xs: &[(f64, f64)]) -> f64 {
    let mut crossings = Vec::new();
    for w in xs.windows(2) {
        if w[0].1 > 0.0 && w[1].1 <= 0.0 {
            crossings.push(w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1));
        }
    }
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

/// A thin rod (length 1, mass 2, radius 0.01) pivoted at its end (the local origin), released
/// at angle theta0 from the downward vertical; returns (period estimate, max |K - W| / max W,
/// max rigidity/joint violation).
fn rod_pendulum(theta0: f64, dt: f64, periods: f64, rho: f64) -> (f64, f64, f64, f64) {
    let (mesh, model) = idle_model();
    let (m, l, r) = (2.0, 1.0, 0.01);
    let i_end = m * l * l / 3.0 + m * r * r / 4.0;
    let inertia = Matrix3::from_diagonal(&nalgebra::Vector3::new(m * r * r / 2.0, i_end, i_end));
    let alpha = std::f64::consts::FRAC_PI_2 - theta0;
    let orientation = rot_y(alpha);
    let body = RigidBody {
        mass: m,
        com: [0.5 * l, 0.0, 0.0],
        inertia,
        position: [0.0; 3],
        orientation,
    };
    let sys = MultibodySystem::new(&model, vec![body]).unwrap();
    let mut rows: Vec<ConstraintRow> = fixed_mesh_rows(&mesh);
    rows.extend(
        sys.revolute_ground(0, [0.0; 3], [0.0, 1.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0])
            .unwrap(),
    );
    let red = Reduction::new(sys.n_full(), &rows, 1e-10).unwrap();
    let period_theory = 2.0 * std::f64::consts::PI * (i_end / (m * G * 0.5 * l)).sqrt();
    let opts = tight_under_gravity(dt, periods * period_theory, rho);
    let e0 = sys.initial_state();
    let v0 = vec![0.0; sys.n_full()];
    let o = sys.body_offset(0);
    let mut xs = Vec::new();
    let (mut wmax, mut dev, mut viol): (f64, f64, f64) = (0.0, 0.0, 0.0);
    sys.simulate(&red, &e0, &v0, &opts, &mut |info, e, _| {
        xs.push((info.t, e[o] + 0.5 * l * e[o + 3]));
        wmax = wmax.max(info.external_work.abs());
        dev = dev.max((info.kinetic - info.external_work).abs());
        viol = viol.max(info.constraint_violation);
        Ok(())
    })
    .unwrap();
    let period = period_from_crossings(&xs);
    (period, period_theory, dev / wmax.max(1e-300), viol)
}

/// Small amplitude (0.05 rad): the period of a physical pendulum, 2 pi sqrt(I / (m g l_c)),
/// within 5e-4 (the amplitude correction theta0^2/16 = 1.6e-4, time discretization at T/400).
#[test]
fn rigid_pendulum_small_amplitude_period() {
    let (period, theory, _, viol) = rod_pendulum(
        0.05,
        2.0 * std::f64::consts::PI * (1.0f64 / 3.0 / (0.5 * G)).sqrt() / 400.0,
        4.2,
        0.9,
    );
    let err = (period - theory).abs() / theory;
    eprintln!("rigid pendulum: period {period:.6} s vs {theory:.6} s (rel. {err:.2e}), max violation {viol:.1e}");
    assert!(err < 5e-4, "period error {err}");
    assert!(viol < 1e-9, "rigidity/joint violation {viol}");
}

/// Large amplitude (2 rad, near the horizontal) with rho_inf = 1 (no numerical damping): kinetic
/// energy equals the work of gravity to 1e-3 of the largest work over three periods, and the
/// rigidity and joint constraints hold at the Newton tolerance.
#[test]
fn rigid_pendulum_large_amplitude_conserves_energy() {
    let (_, _, dev, viol) = rod_pendulum(2.0, 2e-3, 3.0, 1.0);
    eprintln!(
        "rigid pendulum, 2 rad: energy deviation {dev:.2e} of the work, max violation {viol:.1e}"
    );
    assert!(dev < 1e-3, "energy deviation {dev}");
    assert!(viol < 1e-9, "violation {viol}");
}

/// A 1 kg body at the origin, unrotated, its centre of mass there and its inertia 0.01 I.
fn unit_body() -> RigidBody {
    RigidBody {
        mass: 1.0,
        com: [0.0; 3],
        inertia: Matrix3::identity() * 0.01,
        position: [0.0; 3],
        orientation: Matrix3::identity(),
    }
}

/// `dt`, `t_end`, `rho_inf` under gravity, with Newton to 1e-12.
fn tight_under_gravity(dt: f64, t_end: f64, rho_inf: f64) -> DynamicOptions {
    DynamicOptions {
        dt,
        t_end,
        rho_inf,
        gravity: Some([0.0, 0.0, -G]),
        tolerance: 1e-12,
        ..Default::default()
    }
}

/// The paper's soft Neo-Hookean bar, 1 x 0.2 x 0.2 m in 2 bricks, its corner at `origin`.
fn soft_bar_at(origin: [f64; 3]) -> (Arc<Mesh>, Model) {
    common::bar_at(
        [1.0, 0.2, 0.2],
        [2, 1, 1],
        origin,
        common::paper_neo_hookean(),
    )
}

/// A soft bar hanging from a free-swinging rigid body (revolute to ground about X2) through four
/// spherical joints at the corners of its end face, under gravity: runs, the joints and rigidity
/// hold, energy is bounded by the work of gravity (numerical damping rho_inf = 0.8).
#[test]
fn soft_bar_on_a_swinging_body() {
    let (_, model) = soft_bar_at([0.1, -0.1, -0.1]);
    let inertia = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.01, 0.01, 0.01));
    let body = RigidBody {
        mass: 1.0,
        com: [0.05, 0.0, 0.0],
        inertia,
        position: [0.0; 3],
        orientation: Matrix3::identity(),
    };
    let sys = MultibodySystem::new(&model, vec![body]).unwrap();
    let mut rows = sys
        .revolute_ground(0, [0.0; 3], [0.0, 1.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0])
        .unwrap();
    for corner in [
        [0.1, -0.1, -0.1],
        [0.1, 0.1, -0.1],
        [0.1, -0.1, 0.1],
        [0.1, 0.1, 0.1],
    ] {
        rows.extend(sys.spherical(0, corner, 0, corner).unwrap());
    }
    let red = Reduction::new(sys.n_full(), &rows, 1e-10).unwrap();
    let opts = DynamicOptions {
        dt: 2e-3,
        t_end: 0.5,
        rho_inf: 0.8,
        gravity: Some([0.0, 0.0, -G]),
        ..Default::default()
    };
    let e0 = sys.initial_state();
    let v0 = vec![0.0; sys.n_full()];
    let (mut viol, mut excess, mut wmax): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let sum = sys
        .simulate(&red, &e0, &v0, &opts, &mut |info, _, _| {
            viol = viol.max(info.constraint_violation);
            excess = excess.max(info.kinetic + info.strain - info.external_work);
            wmax = wmax.max(info.external_work);
            Ok(())
        })
        .unwrap();
    eprintln!("soft bar on a swinging body: {} steps, {} Newton, max violation {viol:.1e}, energy excess {:.1e} of work {wmax:.3e}", sum.steps, sum.newton_iterations, excess / wmax);
    assert!(viol < 1e-9);
    assert!(wmax > 0.0 && excess < 1e-2 * wmax);
}

/// The paper's soft pendulum as a multibody system (Eq. 17): a rigid body on a revolute joint
/// about X2 with a driving constraint phi(t) = 2 omega t, holding the two-brick bar through four
/// spherical joints. The same motion as the prescribed-joint-point formulation (the body's motion
/// is fully determined by the joint and the driver), so the two tip histories must agree to the
/// Newton tolerance: an independent check of both the augmented system and the elimination.
#[test]
fn driven_body_pendulum_matches_prescribed_points() {
    use ancf_core::constraint::Rotation;
    use ancf_core::multibody::Driver;
    use ancf_core::{Constraints, TimeFunction};
    let (mesh, model) = common::bar([2.0, 0.2, 0.2], [2, 1, 1], common::paper_neo_hookean());
    let (rate, cz) = (2.0, 0.1);
    let rot = Rotation {
        axis: [0.0, 1.0, 0.0],
        point: [0.0, 0.0, cz],
        rate,
    };
    let corners = ancf_core::loads::nodes_on_plane(&mesh, 0, 0.0).unwrap();
    let w = nalgebra::Vector3::new(0.0, rate, 0.0);
    let eo = mesh.reference_state().to_vec();
    // initial velocity of the bar: rigid rotation about the axis
    let v_bar = rot.rigid_velocity(&mesh).unwrap();
    let opts = DynamicOptions {
        dt: 2e-3,
        t_end: 0.6,
        rho_inf: 0.8,
        tolerance: 1e-12,
        ..Default::default()
    };
    let (el, xi) = mesh.locate([2.0, 0.1, 0.1]).unwrap();
    // (a) prescribed joint points, eliminated
    let mut c = Constraints::new(mesh.clone());
    for &nd in &corners {
        c.rotate_point(mesh.nodes()[nd], &rot).unwrap();
    }
    let red = c.reduce().unwrap();
    let tip_a = bar_history(&model, &red, &eo, &v_bar, &opts, (el, xi));
    // (b) rigid body + revolute + driver + spherical joints, augmented
    let body = RigidBody {
        mass: 1.0,
        com: [0.0; 3],
        inertia: Matrix3::from_diagonal(&nalgebra::Vector3::new(0.01, 0.01, 0.01)),
        position: [0.0, 0.1, cz],
        orientation: Matrix3::identity(),
    };
    let mut sys = MultibodySystem::new(&model, vec![body]).unwrap();
    sys.add_driver(Driver {
        body: 0,
        vector: [0.0, 0.0, 1.0],
        axis: [0.0, 1.0, 0.0],
        phi: TimeFunction::Polynomial(vec![0.0, rate]),
    })
    .unwrap();
    let mut rows = sys
        .revolute_ground(
            0,
            [0.0; 3],
            [0.0, 1.0, 0.0],
            [0.0, 0.1, cz],
            [0.0, 1.0, 0.0],
        )
        .unwrap();
    for &nd in &corners {
        let x = mesh.nodes()[nd];
        rows.extend(
            sys.spherical(0, [x[0], x[1] - 0.1, x[2] - cz], 0, x)
                .unwrap(),
        );
    }
    let red2 = Reduction::new(sys.n_full(), &rows, 1e-10).unwrap();
    let e0 = sys.initial_state();
    let mut v0 = v_bar.clone();
    let o = sys.body_offset(0);
    v0.extend(std::iter::repeat_n(0.0, 12));
    for k in 0..3 {
        let u = nalgebra::Vector3::from_column_slice(&e0[o + 3 + 3 * k..o + 6 + 3 * k]);
        v0[o + 3 + 3 * k..o + 6 + 3 * k].copy_from_slice(w.cross(&u).as_slice());
    }
    let mut tip_b = Vec::new();
    let mut viol: f64 = 0.0;
    sys.simulate(&red2, &e0, &v0, &opts, &mut |info, e, _| {
        viol = viol.max(info.constraint_violation);
        tip_b.push(mesh.evaluate(el, xi, &e[..mesh.n_dofs()])?.0);
        Ok(())
    })
    .unwrap();
    assert_eq!(tip_a.len(), tip_b.len());
    let diff = largest_distance(&tip_a, &tip_b);
    eprintln!("driven body vs prescribed points: max tip difference {diff:.2e} over {} steps; max violation {viol:.1e}", tip_a.len() - 1);
    assert!(viol < 1e-9);
    assert!(diff < 1e-7, "tip histories differ by {diff}");
}

/// A double pendulum of two rods (revolute to ground, revolute between them, both about X2),
/// released from the horizontal: with rho_inf = 1 the kinetic energy equals the work of gravity
/// to 1e-3 of its largest value over 2 s (a chaotic motion), and every joint and rigidity
/// condition holds at the Newton tolerance.
#[test]
fn double_pendulum_conserves_energy() {
    let (mesh, model) = idle_model();
    let (m, l, r) = (1.0, 1.0, 0.01);
    let i_end = m * l * l / 3.0 + m * r * r / 4.0;
    let inertia = Matrix3::from_diagonal(&nalgebra::Vector3::new(m * r * r / 2.0, i_end, i_end));
    let rod = |x0: f64| RigidBody {
        mass: m,
        com: [0.5 * l, 0.0, 0.0],
        inertia,
        position: [x0, 0.0, 0.0],
        orientation: Matrix3::identity(),
    };
    let mut sys = MultibodySystem::new(&model, vec![rod(0.0), rod(l)]).unwrap();
    let mut rows: Vec<ConstraintRow> = fixed_mesh_rows(&mesh);
    rows.extend(
        sys.revolute_ground(0, [0.0; 3], [0.0, 1.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0])
            .unwrap(),
    );
    rows.extend(
        sys.add_revolute(
            0,
            [l, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            1,
            [0.0; 3],
            [0.0, 1.0, 0.0],
        )
        .unwrap(),
    );
    let red = Reduction::new(sys.n_full(), &rows, 1e-10).unwrap();
    let opts = tight_under_gravity(1e-3, 2.0, 1.0);
    let e0 = sys.initial_state();
    let v0 = vec![0.0; sys.n_full()];
    let (mut wmax, mut dev, mut viol): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let o1 = sys.body_offset(1);
    let mut lowest: f64 = 0.0;
    sys.simulate(&red, &e0, &v0, &opts, &mut |info, e, _| {
        wmax = wmax.max(info.external_work.abs());
        dev = dev.max((info.kinetic - info.external_work).abs());
        viol = viol.max(info.constraint_violation);
        lowest = lowest.min(e[o1 + 2] + l * e[o1 + 5]); // tip of the second rod
        Ok(())
    })
    .unwrap();
    eprintln!("double pendulum: energy deviation {:.2e} of the work {wmax:.3e}, max violation {viol:.1e}, lowest tip z {lowest:.3}", dev / wmax);
    assert!(dev < 1e-3 * wmax, "energy deviation {}", dev / wmax);
    assert!(viol < 1e-9, "violation {viol}");
    assert!(
        (-2.0 - 1e-9..-1.0).contains(&lowest),
        "the tip stays within reach: {lowest}"
    );
}

/// A soft bar hanging from a body welded to the ground (fixed joint) by four spherical joints
/// behaves as the bar clamped in position at those points: same tip history as with the
/// prescribed (fixed) positions, and the body does not move.
#[test]
fn fixed_body_matches_fixed_points() {
    let (mesh, model) = soft_bar_at([0.0, -0.1, -0.1]);
    let opts = tight_under_gravity(2e-3, 0.2, 0.8);
    let (el, xi) = mesh.locate([1.0, 0.0, 0.0]).unwrap();
    let red = common::fix_points_on_plane(&mesh, 0.0);
    let e0 = mesh.reference_state().to_vec();
    let tip_a = bar_history(
        &model,
        &red,
        &e0,
        &vec![0.0; mesh.n_dofs()],
        &opts,
        (el, xi),
    );
    let body = unit_body();
    let mut sys = MultibodySystem::new(&model, vec![body]).unwrap();
    let red2 = common::welded_to_fixed_body(&mut sys, &mesh, 0.0);
    let e1 = sys.initial_state();
    let o = sys.body_offset(0);
    let mut tip_b = Vec::new();
    let mut moved: f64 = 0.0;
    let v1 = vec![0.0; sys.n_full()];
    sys.simulate(&red2, &e1, &v1, &opts, &mut |_, e, _| {
        tip_b.push(mesh.evaluate(el, xi, &e[..mesh.n_dofs()])?.0);
        moved = moved.max(
            (0..12)
                .map(|k| (e[o + k] - e1[o + k]).abs())
                .fold(0.0, f64::max),
        );
        Ok(())
    })
    .unwrap();
    let diff = largest_distance(&tip_a, &tip_b);
    assert!(moved < 1e-14, "the welded body moved by {moved}");
    assert!(diff < 1e-8, "tip histories differ by {diff}");
}

/// A composite pendulum: a rod (mass 2, length 1) on a revolute joint to the ground at its end,
/// and a second body (mass 1, inertia 0.01 I about its centre, turned by an arbitrary rotation)
/// welded at the rod's tip by a fixed joint. Small-amplitude period against
/// `2 pi sqrt(I_O / (g (m_a l/2 + m_b l)))`, `I_O = m_a l^2/3 + I_b + m_b l^2`; and the same
/// rod with a spherical joint to the ground instead of the revolute one (released in the x-z
/// plane, it stays there): the same period. The welded body keeps its relative pose.
#[test]
fn welded_composite_pendulum_and_spherical_pivot() {
    let (mesh, model) = idle_model();
    let (ma, l, mb, ib) = (2.0, 1.0, 1.0, 0.01);
    let theta0: f64 = 0.05;
    let alpha = std::f64::consts::FRAC_PI_2 - theta0;
    let rod = RigidBody {
        mass: ma,
        com: [0.5 * l, 0.0, 0.0],
        inertia: Matrix3::from_diagonal(&nalgebra::Vector3::new(
            1e-4,
            ma * l * l / 3.0,
            ma * l * l / 3.0,
        )),
        position: [0.0; 3],
        orientation: rot_y(alpha),
    };
    let tip = rot_y(alpha) * nalgebra::Vector3::new(l, 0.0, 0.0);
    // an arbitrary proper rotation for the welded body
    let q = nalgebra::UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1);
    let ball = RigidBody {
        mass: mb,
        com: [0.0; 3],
        inertia: Matrix3::identity() * ib,
        position: [tip[0], tip[1], tip[2]],
        orientation: *q.to_rotation_matrix().matrix(),
    };
    let period_theory = {
        let io = ma * l * l / 3.0 + ib + mb * l * l;
        2.0 * std::f64::consts::PI * (io / (G * (0.5 * ma * l + mb * l))).sqrt()
    };
    let fixed_mesh: Vec<ConstraintRow> = fixed_mesh_rows(&mesh);
    let run = |with_ball: bool, spherical: bool| -> (f64, f64, f64) {
        let bodies = if with_ball {
            vec![rod.clone(), ball.clone()]
        } else {
            vec![rod.clone()]
        };
        let mut sys = MultibodySystem::new(&model, bodies).unwrap();
        let mut rows = fixed_mesh.clone();
        if spherical {
            rows.extend(sys.spherical_bodies(0, [0.0; 3], None, [0.0; 3]).unwrap());
        } else {
            rows.extend(
                sys.revolute_ground(0, [0.0; 3], [0.0, 1.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0])
                    .unwrap(),
            );
        }
        if with_ball {
            rows.extend(sys.weld(1, 0).unwrap());
        }
        let red = Reduction::new(sys.n_full(), &rows, 1e-10).unwrap();
        let period = if with_ball {
            period_theory
        } else {
            2.0 * std::f64::consts::PI * ((ma * l * l / 3.0) / (ma * G * 0.5 * l)).sqrt()
        };
        let opts = tight_under_gravity(period / 400.0, 3.0 * period, 1.0);
        let e0 = sys.initial_state();
        let o = sys.body_offset(0);
        let (mut xs, mut viol, mut rel) = (Vec::new(), 0.0f64, 0.0f64);
        sys.simulate(
            &red,
            &e0,
            &vec![0.0; sys.n_full()],
            &opts,
            &mut |info, e, _| {
                xs.push((info.t, e[o] + 0.5 * l * e[o + 3]));
                viol = viol.max(info.constraint_violation);
                if with_ball {
                    // the ball's axes in the rod's frame stay as they started
                    let ua = |b: usize, k: usize| {
                        let p = sys.body_offset(b) + 3 + 3 * k;
                        nalgebra::Vector3::new(e[p], e[p + 1], e[p + 2])
                    };
                    let ua0 = |b: usize, k: usize| {
                        let p = sys.body_offset(b) + 3 + 3 * k;
                        nalgebra::Vector3::new(e0[p], e0[p + 1], e0[p + 2])
                    };
                    for j in 0..3 {
                        for k in 0..3 {
                            rel = rel
                                .max((ua(0, j).dot(&ua(1, k)) - ua0(0, j).dot(&ua0(1, k))).abs());
                        }
                    }
                }
                Ok(())
            },
        )
        .unwrap();
        let measured = period_from_crossings(&xs);
        ((measured - period).abs() / period, viol, rel)
    };
    let (err, viol, rel) = run(true, false);
    eprintln!("welded composite pendulum: period error {err:.2e}, violation {viol:.1e}, relative pose drift {rel:.1e}");
    assert!(err < 5e-4, "composite period error {err}");
    assert!(
        viol < 1e-9 && rel < 1e-9,
        "violation {viol}, relative pose {rel}"
    );
    let (err_r, _, _) = run(false, false);
    let (err_s, viol_s, _) = run(false, true);
    eprintln!("rod pendulum: revolute period error {err_r:.2e}, spherical {err_s:.2e} (violation {viol_s:.1e})");
    assert!(
        err_s < 5e-4 && (err_s - err_r).abs() < 1e-6,
        "spherical {err_s} vs revolute {err_r}"
    );
    assert!(viol_s < 1e-9);
}

/// Fixed joints: a body cannot follow two bodies, and welds cannot form a cycle.
#[test]
fn weld_errors_name_the_bodies() {
    let mesh =
        Arc::new(Mesh::box_mesh([0.1; 3], [1, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap());
    let model = Model::new(mesh, Arc::new(NeoHookean::new(1e6, 0.3, 1000.0).unwrap())).unwrap();
    let b = unit_body();
    let mut sys = MultibodySystem::new(&model, vec![b.clone(), b.clone(), b]).unwrap();
    sys.weld(0, 1).unwrap();
    sys.weld(1, 2).unwrap();
    let e = sys.weld(0, 2).unwrap_err().to_string();
    assert!(e.contains("body 0 is already fixed"), "{e}");
    let e = sys.weld(2, 0).unwrap_err().to_string();
    assert!(e.contains("cycle"), "{e}");
    let e = sys.weld(1, 1).unwrap_err().to_string();
    assert!(e.contains("two different bodies"), "{e}");
}
