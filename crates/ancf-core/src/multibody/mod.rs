//! Rigid bodies and nonlinear joints in the augmented equations of motion (Eq. 17).
//!
//! ## Rigid bodies in natural coordinates
//! A rigid body is stored like an ANCF node: 12 coordinates `[r0, u1, u2, u3]`, the position of
//! its local origin and the three columns of its rotation matrix A, so a body point is
//! `r = r0 + A s = r0 + s_k u_k`. Why: the kinetic energy is then quadratic with a **constant**
//! mass matrix (`M = [[m, m c^T], [m c, S]] (x) I3`, c the centre of mass, `S = int rho s s^T dV =
//! tr(J)/2 I - J` with J the inertia tensor about the local origin), there is no quadratic
//! velocity vector and no rotation parameter singularity, and a body shares the ANCF code path
//! (constant M, linear joints). The price: six rigidity constraints `u_i . u_j = delta_ij`,
//! which stay in the augmented system with Lagrange multipliers.
//!
//! ## Joints
//! In these coordinates the usual joints are **linear** and go to the preprocessing elimination:
//! a spherical joint between a body point s and an ANCF material point X is
//! `r0 + A s - S(X) e = 0`; a revolute joint to ground fixes a body point and keeps the body axis
//! `A a_b` along the ground axis (its two normal components zero; the third follows from
//! rigidity). Only the rigidity constraints are nonlinear.
//!
//! ## The augmented system
//! The bodies with the nonlinear (rigidity, bilinear joint and driving) constraints form the
//! augmented equations of motion (Eq. 17), integrated as a
//! [`crate::integrator::SecondOrderSystem`]: see [`AugmentedSystem`].

mod driven;
mod system;
mod walls;

pub use system::AugmentedSystem;

use crate::constraint::ConstraintRow;
use crate::error::{AncfError, Result};
use crate::model::Model;
use crate::sparse::CscMatrix;
use nalgebra::{Matrix3, Vector3};

/// A rigid body: mass, centre of mass and inertia tensor about its local origin (local frame),
/// and its initial pose.
#[derive(Debug, Clone)]
pub struct RigidBody {
    /// Mass m (kg), positive.
    pub mass: f64,
    /// Centre of mass c in the local frame (m, relative to the local origin).
    pub com: [f64; 3],
    /// Inertia tensor about the local origin, in the local frame.
    pub inertia: Matrix3<f64>,
    /// Initial world position of the local origin (m).
    pub position: [f64; 3],
    /// Initial rotation matrix A (local to world): its columns are the body axes `u1, u2, u3` in
    /// world coordinates; must be proper orthogonal.
    pub orientation: Matrix3<f64>,
}

impl RigidBody {
    /// The 4x4 scalar mass block `[[m, m c^T], [m c, S]]`.
    pub fn mass_block(&self) -> Result<[[f64; 4]; 4]> {
        if !(self.mass > 0.0) {
            return Err(AncfError::input(format!(
                "rigid body mass must be positive, got {}",
                self.mass
            )));
        }
        let s = Matrix3::identity() * (0.5 * self.inertia.trace()) - self.inertia;
        let mut b = [[0.0; 4]; 4];
        b[0][0] = self.mass;
        for k in 0..3 {
            b[0][k + 1] = self.mass * self.com[k];
            b[k + 1][0] = self.mass * self.com[k];
            for l in 0..3 {
                b[k + 1][l + 1] = s[(k, l)];
            }
        }
        // positive definite <=> a physical body (checked through Cholesky)
        let m = nalgebra::Matrix4::from_fn(|i, j| b[i][j]);
        if m.cholesky().is_none() {
            return Err(AncfError::input(
                "rigid body mass properties are not physical (mass matrix not positive definite)",
            ));
        }
        Ok(b)
    }
    /// Initial natural coordinates `[r0, u1, u2, u3]`.
    pub fn coordinates(&self) -> [f64; 12] {
        let mut c = [0.0; 12];
        c[..3].copy_from_slice(&self.position);
        for k in 0..3 {
            for i in 0..3 {
                c[3 + 3 * k + i] = self.orientation[(i, k)];
            }
        }
        c
    }
}

/// A driving constraint prescribing the rotation angle phi(t) of a body about a ground axis
/// (with a revolute joint about that axis): the body vector `vector` (local, normal to the
/// joint's body axis) stays at angle phi(t) from its initial direction w1 in the plane normal to
/// `axis`: `(A v) . (-sin(phi) w1 + cos(phi) w2) = 0`, `w2 = axis x w1`. Linear in the
/// coordinates with time-dependent coefficients, so it stays in the augmented system.
#[derive(Debug, Clone)]
pub struct Driver {
    /// Index of the driven body in [`MultibodySystem::bodies`].
    pub body: usize,
    /// The body vector v (local frame), normal to the revolute joint's body axis.
    pub vector: [f64; 3],
    /// The ground axis of rotation (world frame).
    pub axis: [f64; 3],
    /// The prescribed angle phi(t) (rad); `phi(0)` must be 0.
    pub phi: crate::constraint::TimeFunction,
}

/// A flexible model plus rigid bodies. Full coordinates: the mesh's, then 12 per body.
#[derive(Debug)]
pub struct MultibodySystem<'a> {
    /// The flexible model; its coordinates come first in the full vector.
    pub model: &'a Model,
    /// The rigid bodies, 12 natural coordinates each after the mesh's.
    pub bodies: Vec<RigidBody>,
    /// The driving constraints added with [`MultibodySystem::add_driver`].
    pub drivers: Vec<Driver>,
    /// Bilinear constraints of joints between bodies (axis alignment of revolute joints).
    joint_rows: Vec<Bilinear>,
    /// Bodies welded to the ground or to another body (their pose follows from linear rows;
    /// their rigidity rows are dropped).
    fixed: Vec<bool>,
    /// The body each welded body follows (None: free, or welded to the ground).
    follows: Vec<Option<usize>>,
    /// The position rows of the carried walls ([`MultibodySystem::carry_wall`]): which wall
    /// (the order of the calls), the row's index in `joint_rows`, the body and the wall's normal
    /// in the body's axes. Their multipliers are the walls' normal forces.
    carried: Vec<walls::CarriedRow>,
    /// Number of [`MultibodySystem::carry_wall`] calls (one per wall).
    n_carried_walls: usize,
}

/// A bilinear scalar constraint `sum_p c_p (x[i_p..i_p+3] . x[j_p..j_p+3]) = rhs` on body
/// vectors: rigidity (`u_i . u_j = delta_ij`) and the axis conditions of revolute joints
/// between bodies. Its Hessian pairs give both the `lambda`-Hessian and the velocity term
/// `2 sum c_p x'_i . x'_j` of its second time derivative.
#[derive(Debug, Clone)]
struct Bilinear {
    pairs: Vec<(usize, usize, f64)>,
    rhs: f64,
}

impl Bilinear {
    fn value(&self, e: &[f64]) -> f64 {
        self.pairs
            .iter()
            .map(|&(i, j, c)| c * (0..3).map(|k| e[i + k] * e[j + k]).sum::<f64>())
            .sum::<f64>()
            - self.rhs
    }
    fn row(&self, e: &[f64]) -> Vec<(usize, f64)> {
        let mut r = Vec::with_capacity(6 * self.pairs.len());
        for &(i, j, c) in &self.pairs {
            for k in 0..3 {
                r.push((i + k, c * e[j + k]));
                r.push((j + k, c * e[i + k]));
            }
        }
        r
    }
    fn velocity_term(&self, v: &[f64]) -> f64 {
        2.0 * self
            .pairs
            .iter()
            .map(|&(i, j, c)| c * (0..3).map(|k| v[i + k] * v[j + k]).sum::<f64>())
            .sum::<f64>()
    }
}

impl<'a> MultibodySystem<'a> {
    /// The system of `model` and `bodies`, without joints or drivers. Errors when a body's mass
    /// properties are not physical (mass not positive, mass block not positive definite) or its
    /// orientation is not a rotation matrix, naming the body.
    pub fn new(model: &'a Model, bodies: Vec<RigidBody>) -> Result<Self> {
        for (b, body) in bodies.iter().enumerate() {
            body.mass_block()
                .map_err(|e| AncfError::input(format!("body {b}: {e}")))?;
            let a = body.orientation;
            if (a.transpose() * a - Matrix3::identity()).norm() > 1e-10 || a.determinant() <= 0.0 {
                return Err(AncfError::input(format!(
                    "body {b}: the orientation is not a rotation matrix"
                )));
            }
        }
        let n = bodies.len();
        Ok(Self {
            model,
            bodies,
            drivers: Vec::new(),
            joint_rows: Vec::new(),
            fixed: vec![false; n],
            follows: vec![None; n],
            carried: Vec::new(),
            n_carried_walls: 0,
        })
    }

    /// Add a driving constraint (see [`Driver`]).
    pub fn add_driver(&mut self, d: Driver) -> Result<()> {
        self.check_body(d.body)?;
        d.phi.validate()?;
        if d.phi.eval(0.0)[0].abs() > 1e-12 {
            return Err(AncfError::input(
                "driver: phi(0) must be 0 (angles are measured from the initial pose)",
            ));
        }
        self.drivers.push(d);
        Ok(())
    }

    /// A fixed joint to the ground: the body keeps its initial pose. Returns the 12 linear rows
    /// (every coordinate held); its rigidity rows leave the augmented system, where they would
    /// be dependent on these.
    pub fn fix_body(&mut self, b: usize) -> Result<Vec<ConstraintRow>> {
        self.check_body(b)?;
        if self.fixed[b] {
            return Err(AncfError::input(format!(
                "body {b} is already fixed (to the ground or to another body)"
            )));
        }
        self.fixed[b] = true;
        let o = self.body_offset(b);
        let c = self.bodies[b].coordinates();
        Ok((0..12)
            .map(|k| ConstraintRow {
                name: format!("fixed joint body {b}: coordinate {k}"),
                entries: vec![(o + k, 1.0)],
                rhs: c[k],
                rhs_fn: None,
            })
            .collect())
    }

    /// A fixed joint between bodies: `follower` keeps its initial pose relative to `leader`.
    /// In natural coordinates this is linear: with `C = A_l0^T A_f0` and `d = A_l0^T (r_f0 -
    /// r_l0)`, `u_f,k = sum_j C_jk u_l,j` (9 rows) and `r_f = r_l + sum_j d_j u_l,j` (3 rows),
    /// returned for the elimination. The follower's rigidity then follows from the leader's, so
    /// its rigidity rows leave the augmented system (they would be dependent). A body can
    /// follow only one other body and the chain must end at a body that is not a follower.
    pub fn weld(&mut self, follower: usize, leader: usize) -> Result<Vec<ConstraintRow>> {
        self.check_body(follower)?;
        self.check_body(leader)?;
        if follower == leader {
            return Err(AncfError::input("a fixed joint needs two different bodies"));
        }
        if self.fixed[follower] {
            return Err(AncfError::input(format!(
                "fixed joint bodies {follower}/{leader}: body {follower} is already fixed (to the ground or to another body); weld body {leader} to it instead"
            )));
        }
        // walk the leader's chain: it must not come back to the follower
        let mut b = leader;
        while let Some(next) = self.follows[b] {
            if next == follower {
                return Err(AncfError::input(format!(
                    "fixed joint bodies {follower}/{leader}: the fixed joints form a cycle"
                )));
            }
            b = next;
        }
        let (bf, bl) = (&self.bodies[follower], &self.bodies[leader]);
        let c = bl.orientation.transpose() * bf.orientation;
        let d =
            bl.orientation.transpose() * (Vector3::from(bf.position) - Vector3::from(bl.position));
        let (of, ol) = (self.body_offset(follower), self.body_offset(leader));
        let mut rows = Vec::with_capacity(12);
        for i in 0..3 {
            let mut entries = vec![(of + i, 1.0), (ol + i, -1.0)];
            for j in 0..3 {
                if d[j] != 0.0 {
                    entries.push((ol + 3 + 3 * j + i, -d[j]));
                }
            }
            rows.push(ConstraintRow {
                name: format!("fixed joint bodies {follower}/{leader}: position {}", i + 1),
                entries,
                rhs: 0.0,
                rhs_fn: None,
            });
        }
        for k in 0..3 {
            for i in 0..3 {
                let mut entries = vec![(of + 3 + 3 * k + i, 1.0)];
                for j in 0..3 {
                    if c[(j, k)].abs() > 1e-15 {
                        entries.push((ol + 3 + 3 * j + i, -c[(j, k)]));
                    }
                }
                rows.push(ConstraintRow {
                    name: format!(
                        "fixed joint bodies {follower}/{leader}: axis u{} component {}",
                        k + 1,
                        i + 1
                    ),
                    entries,
                    rhs: 0.0,
                    rhs_fn: None,
                });
            }
        }
        self.fixed[follower] = true;
        self.follows[follower] = Some(leader);
        Ok(rows)
    }

    /// Spherical joint between the points `s_a` of body a and `s_b` of body b (local
    /// coordinates), or, with `b = None`, between `s_a` and the ground point `c`: three linear
    /// rows.
    pub fn spherical_bodies(
        &self,
        a: usize,
        s_a: [f64; 3],
        b: Option<(usize, [f64; 3])>,
        c: [f64; 3],
    ) -> Result<Vec<ConstraintRow>> {
        self.check_body(a)?;
        if let Some((b, _)) = b {
            self.check_body(b)?;
            if a == b {
                return Err(AncfError::input(
                    "a spherical joint between bodies needs two different bodies",
                ));
            }
        }
        let pa = self.body_offset(a);
        Ok((0..3)
            .map(|i| {
                let mut entries = vec![(pa + i, 1.0)];
                for k in 0..3 {
                    if s_a[k] != 0.0 {
                        entries.push((pa + 3 + 3 * k + i, s_a[k]));
                    }
                }
                let mut rhs = c[i];
                if let Some((b, s_b)) = b {
                    rhs = 0.0;
                    let pb = self.body_offset(b);
                    entries.push((pb + i, -1.0));
                    for k in 0..3 {
                        if s_b[k] != 0.0 {
                            entries.push((pb + 3 + 3 * k + i, -s_b[k]));
                        }
                    }
                }
                ConstraintRow {
                    name: match b {
                        Some((b, _)) => {
                            format!("spherical joint bodies {a}/{b}: component {}", i + 1)
                        }
                        None => format!("spherical joint body {a} / ground: component {}", i + 1),
                    },
                    entries,
                    rhs,
                    rhs_fn: None,
                }
            })
            .collect())
    }

    /// The rigid velocity of every body with the given velocity of its local origin and angular
    /// velocity (world frame): `r0' = v`, `u_k' = omega x u_k` (12 per body, after the mesh).
    pub fn body_velocities(&self, v: &[[f64; 3]], omega: &[[f64; 3]]) -> Result<Vec<f64>> {
        if v.len() != self.bodies.len() || omega.len() != self.bodies.len() {
            return Err(AncfError::input(format!(
                "body velocities: expected {} entries",
                self.bodies.len()
            )));
        }
        let mut out = Vec::with_capacity(12 * self.bodies.len());
        for (b, body) in self.bodies.iter().enumerate() {
            out.extend_from_slice(&v[b]);
            let w = Vector3::from(omega[b]);
            for k in 0..3 {
                let u: Vector3<f64> = body.orientation.column(k).into();
                out.extend_from_slice(w.cross(&u).as_slice());
            }
        }
        Ok(out)
    }

    /// All bilinear constraints: the rigidity of each free body, then the joints'.
    fn bilinear(&self) -> Vec<Bilinear> {
        let mut out = Vec::with_capacity(6 * self.bodies.len() + self.joint_rows.len());
        for b in 0..self.bodies.len() {
            if self.fixed[b] {
                continue;
            }
            let off = self.body_offset(b) + 3;
            for (i, j) in PAIRS {
                out.push(Bilinear {
                    pairs: vec![(off + 3 * i, off + 3 * j, 1.0)],
                    rhs: if i == j { 1.0 } else { 0.0 },
                });
            }
        }
        out.extend(self.joint_rows.iter().cloned());
        out
    }

    /// Revolute joint between bodies a and b: the points `s_a` of a and `s_b` of b coincide
    /// (three linear rows, returned for the elimination) and a's axis `axis_a` stays normal to two
    /// vectors normal to b's axis `axis_b` (two bilinear rows, kept in the augmented system).
    #[allow(clippy::too_many_arguments)]
    pub fn add_revolute(
        &mut self,
        a: usize,
        s_a: [f64; 3],
        axis_a: [f64; 3],
        b: usize,
        s_b: [f64; 3],
        axis_b: [f64; 3],
    ) -> Result<Vec<ConstraintRow>> {
        self.check_body(a)?;
        self.check_body(b)?;
        if a == b {
            return Err(AncfError::input(
                "a revolute joint needs two different bodies",
            ));
        }
        let (aa, ab) = (Vector3::from(axis_a), Vector3::from(axis_b));
        if !(aa.norm() > 0.0 && ab.norm() > 0.0) {
            return Err(AncfError::input("revolute joint axes must be non-zero"));
        }
        let (aa, ab) = (aa.normalize(), ab.normalize());
        // the axes must be aligned in the initial pose
        let wa = self.bodies[a].orientation * aa;
        let wb = self.bodies[b].orientation * ab;
        if (wa - wb).norm() > 1e-9 {
            return Err(AncfError::input(format!(
                "revolute joint between bodies {a} and {b}: the axes are not aligned initially"
            )));
        }
        let helper = if ab[0].abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let n1 = ab.cross(&helper).normalize();
        let n2 = ab.cross(&n1);
        let (oa, ob) = (self.body_offset(a) + 3, self.body_offset(b) + 3);
        for n in [n1, n2] {
            let mut pairs = Vec::new();
            for k in 0..3 {
                for l in 0..3 {
                    let c = aa[k] * n[l];
                    if c.abs() > 1e-15 {
                        pairs.push((oa + 3 * k, ob + 3 * l, c));
                    }
                }
            }
            self.joint_rows.push(Bilinear { pairs, rhs: 0.0 });
        }
        let (pa, pb) = (self.body_offset(a), self.body_offset(b));
        Ok((0..3)
            .map(|i| {
                let mut entries = vec![(pa + i, 1.0), (pb + i, -1.0)];
                for k in 0..3 {
                    if s_a[k] != 0.0 {
                        entries.push((pa + 3 + 3 * k + i, s_a[k]));
                    }
                    if s_b[k] != 0.0 {
                        entries.push((pb + 3 + 3 * k + i, -s_b[k]));
                    }
                }
                ConstraintRow {
                    name: format!("revolute joint bodies {a}/{b}: point, component {}", i + 1),
                    entries,
                    rhs: 0.0,
                    rhs_fn: None,
                }
            })
            .collect())
    }

    /// Unit vectors (w1, w2) of a driver's plane and the body vector.
    fn driver_frame(&self, d: &Driver) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let a = Vector3::from(d.axis).normalize();
        let v = Vector3::from(d.vector);
        let w1 = (self.bodies[d.body].orientation * v).normalize();
        (w1, a.cross(&w1), v)
    }

    /// Nonlinear constraints at (e, t): values, Jacobian rows on the full coordinates, and the
    /// time derivatives of the values and of the rows (for consistent starts and projection).
    /// `bil` are the system's bilinear rows ([`MultibodySystem::bilinear`], built once by the
    /// caller: they do not depend on the state).
    fn nonlinear(&self, bil: &[Bilinear], e: &[f64], t: f64) -> Nonlinear {
        let mut phi: Vec<f64> = bil.iter().map(|r| r.value(e)).collect();
        let mut rows: Vec<Vec<(usize, f64)>> = bil.iter().map(|r| r.row(e)).collect();
        let mut phi_t = vec![0.0; phi.len()];
        let mut rows_t = vec![Vec::new(); phi.len()];
        let mut phi_tt = vec![0.0; phi.len()];
        for d in &self.drivers {
            let (w1, w2, v) = self.driver_frame(d);
            let [ph, dph, ddph] = d.phi.eval(t);
            let n = -ph.sin() * w1 + ph.cos() * w2;
            let m = ph.cos() * w1 + ph.sin() * w2;
            let nt = -dph * m;
            let ntt = -ddph * m - dph * dph * n;
            let off = self.body_offset(d.body) + 3;
            let mut r = Vec::new();
            let mut rt = Vec::new();
            let (mut val, mut val_t, mut val_tt) = (0.0, 0.0, 0.0);
            for k in 0..3 {
                for i in 0..3 {
                    let uki = e[off + 3 * k + i];
                    r.push((off + 3 * k + i, v[k] * n[i]));
                    rt.push((off + 3 * k + i, v[k] * nt[i]));
                    val += v[k] * n[i] * uki;
                    val_t += v[k] * nt[i] * uki;
                    val_tt += v[k] * ntt[i] * uki;
                }
            }
            phi.push(val);
            rows.push(r);
            phi_t.push(val_t);
            rows_t.push(rt);
            phi_tt.push(val_tt);
        }
        Nonlinear {
            phi,
            rows,
            phi_t,
            rows_t,
            phi_tt,
        }
    }
    /// Number of mesh coordinates (the first block of the full vector).
    pub fn n_mesh(&self) -> usize {
        self.model.n_dofs()
    }
    /// Number of full coordinates: the mesh's plus 12 per body.
    pub fn n_full(&self) -> usize {
        self.n_mesh() + 12 * self.bodies.len()
    }
    /// First full coordinate of body b.
    pub fn body_offset(&self, b: usize) -> usize {
        self.n_mesh() + 12 * b
    }
    /// Initial full state: the mesh's reference state and the bodies' poses.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut e = self.model.reference_state().to_vec();
        for b in &self.bodies {
            e.extend_from_slice(&b.coordinates());
        }
        e
    }

    fn check_body(&self, b: usize) -> Result<()> {
        if b >= self.bodies.len() {
            return Err(AncfError::input(format!(
                "body {b} does not exist ({} bodies)",
                self.bodies.len()
            )));
        }
        Ok(())
    }

    /// Spherical joint between the body point `s` (local) and the material point X of `element`:
    /// three linear rows.
    pub fn spherical(
        &self,
        b: usize,
        s: [f64; 3],
        element: usize,
        x: [f64; 3],
    ) -> Result<Vec<ConstraintRow>> {
        self.spherical_in_part(b, s, 0, element, x)
    }

    /// [`Self::spherical`] to the material point X of `element` of part `part` (a body joined to
    /// any part of a model of several).
    pub fn spherical_in_part(
        &self,
        b: usize,
        s: [f64; 3],
        part: usize,
        element: usize,
        x: [f64; 3],
    ) -> Result<Vec<ConstraintRow>> {
        self.check_body(b)?;
        if part >= self.model.n_parts() {
            return Err(AncfError::input(format!(
                "part {part} does not exist (the model has {} parts)",
                self.model.n_parts()
            )));
        }
        let mesh = self.model.part(part).mesh();
        let off = self.model.part_dofs(part).start;
        let xi = mesh.locate_in(element, x)?;
        let sh = mesh.effective_shape(element, xi, false);
        let o = self.body_offset(b);
        Ok((0..3)
            .map(|i| {
                let mut entries = vec![(o + i, 1.0)];
                for k in 0..3 {
                    if s[k] != 0.0 {
                        entries.push((o + 3 + 3 * k + i, s[k]));
                    }
                }
                for a in 0..sh.nf {
                    if sh.n[a].abs() > 1e-15 {
                        entries.push((off + mesh.dof(element, a, i), -sh.n[a]));
                    }
                }
                ConstraintRow {
                    name: format!(
                        "spherical joint body {b} / element {element} at X = {x:?}, component {}",
                        i + 1
                    ),
                    entries,
                    rhs: 0.0,
                    rhs_fn: None,
                }
            })
            .collect())
    }

    /// Revolute joint to ground: the body point `s` stays at `c`, the body axis `axis_b` (local)
    /// stays along the ground axis `axis` (5 linear rows).
    pub fn revolute_ground(
        &self,
        b: usize,
        s: [f64; 3],
        axis_b: [f64; 3],
        c: [f64; 3],
        axis: [f64; 3],
    ) -> Result<Vec<ConstraintRow>> {
        self.check_body(b)?;
        let o = self.body_offset(b);
        let a = Vector3::from(axis);
        let ab = Vector3::from(axis_b);
        if !(a.norm() > 0.0 && ab.norm() > 0.0) {
            return Err(AncfError::input("revolute joint axes must be non-zero"));
        }
        let a = a.normalize();
        let ab = ab.normalize();
        let helper = if a[0].abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let w1 = a.cross(&helper).normalize();
        let w2 = a.cross(&w1);
        let mut rows = Vec::new();
        for i in 0..3 {
            let mut entries = vec![(o + i, 1.0)];
            for k in 0..3 {
                if s[k] != 0.0 {
                    entries.push((o + 3 + 3 * k + i, s[k]));
                }
            }
            rows.push(ConstraintRow {
                name: format!("revolute joint body {b}: point, component {}", i + 1),
                entries,
                rhs: c[i],
                rhs_fn: None,
            });
        }
        for (n, w) in [w1, w2].iter().enumerate() {
            // (A ab) . w = sum_k ab_k (u_k . w) = 0
            let mut entries = Vec::new();
            for k in 0..3 {
                for i in 0..3 {
                    let v = ab[k] * w[i];
                    if v.abs() > 1e-15 {
                        entries.push((o + 3 + 3 * k + i, v));
                    }
                }
            }
            rows.push(ConstraintRow {
                name: format!("revolute joint body {b}: axis, normal component {}", n + 1),
                entries,
                rhs: 0.0,
                rhs_fn: None,
            });
        }
        Ok(rows)
    }

    /// Mass matrix on the full coordinates: the model's (its pattern) followed by body blocks.
    fn mass(&self) -> Result<CscMatrix> {
        let mut blocks = self.body_blocks();
        for (b, body) in self.bodies.iter().enumerate() {
            let m = body.mass_block()?;
            let block = blocks
                .get_mut(&(b, b))
                .expect("every body has its own block");
            for k in 0..4 {
                for l in 0..4 {
                    for i in 0..3 {
                        block[3 * k + i][3 * l + i] = m[k][l];
                    }
                }
            }
        }
        Ok(append_blocks(self.model.mass_matrix(), &blocks))
    }

    /// The 12 x 12 blocks of the body coordinates a full matrix can fill, all zero: every body's
    /// own block and, both ways, the blocks of two bodies joined by a bilinear row (the
    /// lambda-Hessian couples them). Mass, tangent and iteration matrices share this pattern,
    /// which grows with the number of bodies and joints, not with its square.
    fn body_blocks(&self) -> BodyBlocks {
        let nm = self.n_mesh();
        let mut blocks = BodyBlocks::new();
        for b in 0..self.bodies.len() {
            blocks.insert((b, b), [[0.0; 12]; 12]);
        }
        for row in &self.joint_rows {
            // (a carried wall's pairs of a mesh vector and a body axis couple the mesh to the
            // body: `coupling_entries`)
            for &(i, j, _) in row.pairs.iter().filter(|p| p.0 >= nm && p.1 >= nm) {
                let (bi, bj) = ((i - nm) / 12, (j - nm) / 12);
                blocks.insert((bi, bj), [[0.0; 12]; 12]);
                blocks.insert((bj, bi), [[0.0; 12]; 12]);
            }
        }
        blocks
    }
}

/// 12 x 12 blocks of the body coordinates keyed by (column body, row body): the iteration order
/// is the column-major order of the CSC they are appended to.
type BodyBlocks = std::collections::BTreeMap<(usize, usize), [[f64; 12]; 12]>;

/// The nonlinear constraints at a state: rigidity and bilinear joint rows first, then the drivers.
struct Nonlinear {
    /// Values Phi.
    phi: Vec<f64>,
    /// Jacobian rows Phi_e on the full coordinates.
    rows: Vec<Vec<(usize, f64)>>,
    /// Partial time derivatives of the values (drivers).
    phi_t: Vec<f64>,
    /// Partial time derivatives of the rows (drivers; empty for the bilinear rows).
    rows_t: Vec<Vec<(usize, f64)>>,
    /// Second partial time derivatives of the values (drivers).
    phi_tt: Vec<f64>,
}

const PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// `[[a, 0], [0, D]]` as CSC, with the body part D given by its 12 x 12 blocks (keys (column
/// body, row body), each block by rows).
fn append_blocks(a: &CscMatrix, blocks: &BodyBlocks) -> CscMatrix {
    let nbc = 12 * (blocks.keys().map(|k| k.0 + 1).max().unwrap_or(0));
    let n = a.nrows + nbc;
    let nnz = a.nnz() + 144 * blocks.len();
    let mut out = CscMatrix {
        nrows: n,
        ncols: n,
        col_ptr: Vec::with_capacity(n + 1),
        row_idx: Vec::with_capacity(nnz),
        values: Vec::with_capacity(nnz),
    };
    out.col_ptr.extend_from_slice(&a.col_ptr);
    out.row_idx.extend_from_slice(&a.row_idx);
    out.values.extend_from_slice(&a.values);
    for cb in 0..nbc / 12 {
        for j in 0..12 {
            for (&(_, rb), block) in blocks.range((cb, 0)..(cb + 1, 0)) {
                for (i, row) in block.iter().enumerate() {
                    out.row_idx.push(a.nrows + 12 * rb + i);
                    out.values.push(row[j]);
                }
            }
            out.col_ptr.push(out.row_idx.len());
        }
    }
    out
}
