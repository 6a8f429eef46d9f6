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
//! ## Augmented Newton (index 3, generalized-alpha)
//! Unknowns q'' and lambda; residuals `M_q q'' + B^T (Q_int + M e_p'' - Q_ext + Phi_e^T lambda)`
//! and `Phi(q) / c_K` (scaled by the step's c_K for conditioning); iteration matrix
//! `[[M_q + c_K (K_q + B^T H_lambda B), G^T], [G, 0]]`, `G = Phi_e B`, `H_lambda` the Hessian of
//! `lambda . Phi`. The run starts from consistent accelerations and multipliers (the system
//! solved at t = 0 with `G q'' = -gamma`, the velocity terms of Phi''). After each step the
//! velocities are projected on the constraint manifold in the mass metric (index 3 alone leaves
//! them off it by O(h), which shows as an energy error of the rigid modes).

use crate::constraint::ConstraintRow;
use crate::dynamics::{DynamicOptions, DynamicSummary, StepInfo};
use crate::error::{AncfError, Result};
use crate::model::Model;
use crate::reduce::Reduction;
use crate::sparse::{CscMatrix, SparseLu};
use nalgebra::{Matrix3, Vector3};
use std::time::Instant;

/// A rigid body: mass, centre of mass and inertia tensor about its local origin (local frame),
/// and its initial pose.
#[derive(Debug, Clone)]
pub struct RigidBody {
    pub mass: f64,
    pub com: [f64; 3],
    /// Inertia tensor about the local origin, in the local frame.
    pub inertia: Matrix3<f64>,
    pub position: [f64; 3],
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
    pub body: usize,
    pub vector: [f64; 3],
    pub axis: [f64; 3],
    pub phi: crate::constraint::TimeFunction,
}

/// A flexible model plus rigid bodies. Full coordinates: the mesh's, then 12 per body.
#[derive(Debug)]
pub struct MultibodySystem<'a> {
    pub model: &'a Model,
    pub bodies: Vec<RigidBody>,
    pub drivers: Vec<Driver>,
    /// Bilinear constraints of joints between bodies (axis alignment of revolute joints).
    joint_rows: Vec<Bilinear>,
    /// Bodies welded to the ground or to another body (their pose follows from linear rows;
    /// their rigidity rows are dropped).
    fixed: Vec<bool>,
    /// The body each welded body follows (None: free, or welded to the ground).
    follows: Vec<Option<usize>>,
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
    /// time derivatives of the values and of the rows (for consistent starts and projection):
    /// returns (phi, rows, phi_t (partial in t), rows_t . e' terms are formed by the caller).
    fn nonlinear(
        &self,
        e: &[f64],
        t: f64,
    ) -> (
        Vec<f64>,
        Vec<Vec<(usize, f64)>>,
        Vec<f64>,
        Vec<Vec<(usize, f64)>>,
        Vec<f64>,
    ) {
        let bil = self.bilinear();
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
        (phi, rows, phi_t, rows_t, phi_tt)
    }
    pub fn n_mesh(&self) -> usize {
        self.model.n_dofs()
    }
    pub fn n_full(&self) -> usize {
        self.n_mesh() + 12 * self.bodies.len()
    }
    /// First full coordinate of body b.
    pub fn body_offset(&self, b: usize) -> usize {
        self.n_mesh() + 12 * b
    }
    /// Initial full state: the mesh's reference state and the bodies' poses.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut e = self.model.mesh().reference_state().to_vec();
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
        self.check_body(b)?;
        let mesh = self.model.mesh();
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
                        entries.push((mesh.dof(element, a, i), -sh.n[a]));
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
        let nbc = 12 * self.bodies.len();
        let mut dense = vec![vec![0.0; nbc]; nbc];
        for (b, body) in self.bodies.iter().enumerate() {
            let m = body.mass_block()?;
            for k in 0..4 {
                for l in 0..4 {
                    for i in 0..3 {
                        dense[12 * b + 3 * k + i][12 * b + 3 * l + i] = m[k][l];
                    }
                }
            }
        }
        Ok(append_dense(self.model.mass_matrix(), &dense))
    }
}

const PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// `[[a, 0], [0, d]]` as CSC, with the body block d dense (small: 12 per body).
fn append_dense(a: &CscMatrix, d: &[Vec<f64>]) -> CscMatrix {
    let m = d.len();
    let n = a.nrows + m;
    let mut out = CscMatrix {
        nrows: n,
        ncols: n,
        col_ptr: a.col_ptr.clone(),
        row_idx: a.row_idx.clone(),
        values: a.values.clone(),
    };
    for c in 0..m {
        for (r, row) in d.iter().enumerate() {
            out.row_idx.push(a.nrows + r);
            out.values.push(row[c]);
        }
        out.col_ptr.push(out.row_idx.len());
    }
    out
}

impl MultibodySystem<'_> {
    /// Integrate the augmented system (generalized-alpha, index 3). `red` eliminates the linear
    /// constraints on the full coordinates (`n_full`); `e0`, `v0` full state and velocity.
    pub fn simulate(
        &self,
        red: &Reduction,
        e0: &[f64],
        v0: &[f64],
        o: &DynamicOptions,
        observe: &mut dyn FnMut(&StepInfo, &[f64], &[f64]) -> Result<()>,
    ) -> Result<DynamicSummary> {
        let wall = Instant::now();
        let n = self.n_full();
        let nm = self.n_mesh();
        let nb = self.bodies.len();
        let bil = self.bilinear();
        let nb_rows = bil.len();
        let nc = nb_rows + self.drivers.len();
        if red.n_full != n || e0.len() != n || v0.len() != n {
            return Err(AncfError::input(format!(
                "the reduction and the states must have the system's {n} coordinates"
            )));
        }
        o.validate()?;
        let crate::dynamics::Coeffs {
            am,
            af,
            gamma,
            beta,
        } = crate::dynamics::Coeffs::new(o.rho_inf);
        let m_full = self.mass()?;
        let mq = red.reduce_matrix(&m_full);
        // the mesh's external forces and energy bookkeeping as in the flexible integrator, plus
        // the bodies' gravity (constant: its work is exact)
        let energetics = crate::dynamics::Energetics::new(self.model, o)?;
        let mut g_body = vec![0.0; n];
        if let Some(g) = o.gravity {
            for (b, body) in self.bodies.iter().enumerate() {
                let off = self.body_offset(b);
                for i in 0..3 {
                    g_body[off + i] = body.mass * g[i];
                    for k in 0..3 {
                        g_body[off + 3 + 3 * k + i] = body.mass * body.com[k] * g[i];
                    }
                }
            }
        }
        // G = Phi_e B as dense rows over the reduced coordinates
        // (B by rows, built once)
        let mut col_of: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        for k in 0..red.n_reduced {
            for p in red.b.col_ptr[k]..red.b.col_ptr[k + 1] {
                col_of[red.b.row_idx[p]].push((k, red.b.values[p]));
            }
        }
        let g_of = |rows: &[Vec<(usize, f64)>]| -> Vec<Vec<(usize, f64)>> {
            rows.iter()
                .map(|r| {
                    let mut acc = std::collections::BTreeMap::new();
                    for &(c, v) in r {
                        for &(k, bv) in &col_of[c] {
                            *acc.entry(k).or_insert(0.0) += v * bv;
                        }
                    }
                    acc.into_iter().collect()
                })
                .collect()
        };
        let rate = self.model.is_rate_dependent();
        // (the velocities only matter for rate-dependent materials)
        let forces = |e: &[f64], ev: &[f64], t: f64| -> Result<Vec<f64>> {
            let mut f = vec![0.0; n];
            let fint = if rate {
                self.model
                    .internal_forces_with_velocity(&e[..nm], Some(&ev[..nm]))?
            } else {
                self.model.internal_forces(&e[..nm])?
            };
            let f_mesh = energetics.forces_at(t);
            for i in 0..nm {
                f[i] = fint[i] - f_mesh[i];
            }
            let mapp = m_full.mul_vec_symmetric(&red.e_p(t, 2));
            for i in 0..n {
                f[i] += mapp[i] - g_body[i];
            }
            Ok(f)
        };
        let energy = |e: &[f64], ev: &[f64]| -> Result<(f64, f64)> {
            let mv = m_full.mul_vec_symmetric(ev);
            Ok((
                0.5 * ev.iter().zip(&mv).map(|(a, b)| a * b).sum::<f64>(),
                self.model.strain_energy(&e[..nm])?,
            ))
        };
        let nq = red.n_reduced;
        // augmented matrix [[S, G^T], [G, 0]] from S (reduced CSC) and G rows
        // [[S, G^T], [G, 0]] in CSC directly: S's rows are < nq, the G^T rows nq + i come after
        // them in increasing i, and the columns nq + i hold G's row i (sorted) and the diagonal
        // (kept in the pattern), so no sort is needed
        let augmented = |s: &CscMatrix, g: &[Vec<(usize, f64)>]| -> CscMatrix {
            let mut gt: Vec<Vec<(usize, f64)>> = vec![Vec::new(); nq];
            for (i, r) in g.iter().enumerate() {
                for &(k, v) in r {
                    gt[k].push((nq + i, v));
                }
            }
            let nnz = s.nnz() + 2 * g.iter().map(|r| r.len()).sum::<usize>() + nc;
            let mut out = CscMatrix {
                nrows: nq + nc,
                ncols: nq + nc,
                col_ptr: Vec::with_capacity(nq + nc + 1),
                row_idx: Vec::with_capacity(nnz),
                values: Vec::with_capacity(nnz),
            };
            out.col_ptr.push(0);
            for c in 0..nq {
                out.row_idx
                    .extend_from_slice(&s.row_idx[s.col_ptr[c]..s.col_ptr[c + 1]]);
                out.values
                    .extend_from_slice(&s.values[s.col_ptr[c]..s.col_ptr[c + 1]]);
                for &(r, v) in &gt[c] {
                    out.row_idx.push(r);
                    out.values.push(v);
                }
                out.col_ptr.push(out.row_idx.len());
            }
            for (i, r) in g.iter().enumerate() {
                for &(k, v) in r {
                    out.row_idx.push(k);
                    out.values.push(v);
                }
                out.row_idx.push(nq + i);
                out.values.push(0.0);
                out.col_ptr.push(out.row_idx.len());
            }
            out
        };
        // Velocities onto the constraint manifold in the mass metric (the smallest change in
        // kinetic energy): [[M_q, G^T], [G, 0]] [dv; mu] = [0; -Phi'], Phi' = Phi_e (B v + e_p')
        // + Phi_t. The pattern of the matrix is the same at every step: analysed once.
        let mut proj_lu: Option<SparseLu> = None;
        let mut project = |q1: &[f64], v1: &mut [f64], t1: f64| -> Result<()> {
            let e1 = red.expand(q1, t1)?;
            let (_, jr1, phi_t1, _, _) = self.nonlinear(&e1, t1);
            let g1 = g_of(&jr1);
            let p = augmented(&mq, &g1);
            if proj_lu.is_none() {
                proj_lu = Some(SparseLu::new(&p)?);
            }
            let plu = proj_lu.as_mut().expect("set above");
            plu.factorize(&p)?;
            let mut rhs = vec![0.0; nq + nc];
            let evp = red.e_p(t1, 1);
            for (i, row) in jr1.iter().enumerate() {
                rhs[nq + i] = -row.iter().map(|&(c, gv)| gv * evp[c]).sum::<f64>() - phi_t1[i];
            }
            for (i, row) in g1.iter().enumerate() {
                rhs[nq + i] -= row.iter().map(|&(k, gv)| gv * v1[k]).sum::<f64>();
            }
            plu.solve_in_place(&mut rhs)?;
            for k in 0..nq {
                v1[k] += rhs[k];
            }
            Ok(())
        };
        // consistent start: the velocities projected (given ones that violate the joints, e.g.
        // a body at rest with a driver starting at a non-zero rate, are corrected), then
        // [[M_q, G^T], [G, 0]] [acc; lambda] = [-B^T f; -gamma]
        let mut q = red.project(e0);
        let mut v = red.project(v0);
        project(&q, &mut v, 0.0)?;
        let e = red.expand(&q, 0.0)?;
        let ev = red.expand_velocity(&v, 0.0);
        let (_, jr, phi_t0, rows_t0, phi_tt0) = self.nonlinear(&e, 0.0);
        let g = g_of(&jr);
        let a0 = augmented(&mq, &g);
        let mut lu0 = SparseLu::new(&a0)?;
        lu0.factorize(&a0)?;
        let mut rhs: Vec<f64> = red
            .reduce_vector(&forces(&e, &ev, 0.0)?)
            .iter()
            .map(|x| -x)
            .collect();
        // G q'' = -(Phi_e e_p'' + (Phi_e)' e' + (Phi_e)_t e' + Phi_tt), the velocity terms of Phi''
        let app = red.e_p(0.0, 2);
        for (k, row) in jr.iter().enumerate() {
            let mut gmm: f64 = row.iter().map(|&(c, gv)| gv * app[c]).sum();
            if k < nb_rows {
                gmm += bil[k].velocity_term(&ev);
            } else {
                gmm += 2.0 * rows_t0[k].iter().map(|&(c, gv)| gv * ev[c]).sum::<f64>() + phi_tt0[k];
            }
            rhs.push(-gmm);
        }
        let _ = &phi_t0;
        lu0.solve_in_place(&mut rhs)?;
        let mut acc: Vec<f64> = rhs[..nq].to_vec();
        let mut lam: Vec<f64> = rhs[nq..].to_vec();
        let mut a = acc.clone();
        let (k0, u0) = energy(&e, &ev)?;
        energetics.record(self.model, 0.0, 0.0, &e[..nm], &ev[..nm], &e0[..nm])?;
        let viol0 = self
            .nonlinear(&e, 0.0)
            .0
            .iter()
            .fold(red.violation(&e, 0.0), |m, x| m.max(x.abs()));
        observe(
            &StepInfo {
                t: 0.0,
                kinetic: k0,
                strain: u0,
                external_work: 0.0,
                dissipated: 0.0,
                newton_iterations: 0,
                constraint_violation: viol0,
            },
            &e,
            &ev,
        )?;
        let mut k_full = self.model.pattern();
        let mut lu: Option<SparseLu> = None;
        // modified Newton as in the flexible integrator: the factorized iteration matrix is kept
        // across iterations and steps while the corrections shrink at least by half; `lu_ck` is
        // the c_K it was built with (None: stale)
        let mut lu_ck: Option<f64> = None;
        let mut factorizations = 0usize;
        let (mut t, mut steps, mut total_it) = (0.0, 0usize, 0usize);
        let mut h_nom = o.dt;
        let mut rejected = 0usize;
        while t < o.t_end * (1.0 - 1e-12) {
            let h = h_nom.min(o.t_end - t);
            let t1 = t + h;
            let ratio = (1.0 - af) / (1.0 - am);
            let ck = h * h * beta * ratio;
            let mut acc1 = acc.clone();
            let mut lam1 = lam.clone();
            let state = |acc1: &[f64]| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
                let mut a1 = vec![0.0; nq];
                let mut q1 = vec![0.0; nq];
                let mut v1 = vec![0.0; nq];
                for i in 0..nq {
                    a1[i] = ((1.0 - af) * acc1[i] + af * acc[i] - am * a[i]) / (1.0 - am);
                    q1[i] = q[i] + h * v[i] + h * h * ((0.5 - beta) * a[i] + beta * a1[i]);
                    v1[i] = v[i] + h * ((1.0 - gamma) * a[i] + gamma * a1[i]);
                }
                (a1, q1, v1)
            };
            // one Newton solve; None (or an error) rejects the step
            let mut attempt = || -> Result<Option<usize>> {
                let (mut last_d, mut prev_d) = (f64::INFINITY, f64::INFINITY);
                let max_it = if o.reuse_jacobian {
                    3 * o.max_iterations
                } else {
                    o.max_iterations
                };
                for it in 1..=max_it {
                    let (_, q1, v1) = state(&acc1);
                    let e = red.expand(&q1, t1)?;
                    let ev = if rate {
                        red.expand_velocity(&v1, t1)
                    } else {
                        Vec::new()
                    };
                    let (phi, jr, _, _, _) = self.nonlinear(&e, t1);
                    let g = g_of(&jr);
                    // residuals
                    let mut f = forces(&e, &ev, t1)?;
                    for (row, l) in jr.iter().zip(&lam1) {
                        for &(c, v) in row {
                            f[c] += v * l;
                        }
                    }
                    let mut r = red.reduce_vector(&f);
                    for (x, y) in r.iter_mut().zip(mq.mul_vec_symmetric(&acc1)) {
                        *x += y;
                    }
                    let stale = lu_ck != Some(ck)
                        || !o.reuse_jacobian
                        || (it > 1 && prev_d <= 2.0 * last_d);
                    if stale {
                        // iteration matrix: M_q + c_K (K_q + B^T H B)
                        k_full.values.fill(0.0);
                        if rate {
                            let cc = h * gamma * ratio;
                            self.model
                                .add_tangent(&e[..nm], Some(&ev[..nm]), 1.0, &mut k_full)?;
                            self.model
                                .add_damping(&e[..nm], &ev[..nm], cc / ck, &mut k_full)?;
                        } else {
                            self.model.add_tangent(&e[..nm], None, 1.0, &mut k_full)?;
                        }
                        // lambda-Hessian of the bilinear rows on the body coordinates (dense, small)
                        let nbc = 12 * nb;
                        let mut hess = vec![vec![0.0; nbc]; nbc];
                        for (row, l) in bil.iter().zip(&lam1) {
                            for &(i, j, c) in &row.pairs {
                                for k in 0..3 {
                                    hess[i + k - nm][j + k - nm] += l * c;
                                    hess[j + k - nm][i + k - nm] += l * c;
                                }
                            }
                        }
                        let k_sys = append_dense(&k_full, &hess);
                        let mut s = red.reduce_matrix(&k_sys);
                        for (x, m) in s.values.iter_mut().zip(&mq.values) {
                            *x = m + ck * *x;
                        }
                        let aug = augmented(&s, &g);
                        if lu.is_none() {
                            lu = Some(SparseLu::new(&aug)?);
                        }
                        let solver = lu.as_mut().expect("set");
                        solver.factorize(&aug)?;
                        lu_ck = Some(ck);
                        factorizations += 1;
                    }
                    let solver = lu.as_ref().expect("factorized above");
                    let mut d: Vec<f64> = r
                        .iter()
                        .map(|x| -x)
                        .chain(phi.iter().map(|p| -p / ck))
                        .collect();
                    solver.solve_in_place(&mut d)?;
                    for i in 0..nq {
                        acc1[i] += d[i];
                    }
                    for i in 0..nc {
                        lam1[i] += d[nq + i];
                    }
                    let dn = d[..nq].iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    prev_d = if stale { f64::INFINITY } else { last_d };
                    last_d = dn;
                    let dq = ck * dn;
                    let scale = 1.0 + q1.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    if dq <= o.tolerance * scale && phi.iter().all(|p| p.abs() <= 1e3 * o.tolerance * scale) {
                        return Ok(Some(it));
                    }
                }
                Ok(None)
            };
            let its = match attempt() {
                Ok(Some(its)) => its,
                outcome => {
                    rejected += 1;
                    h_nom *= 0.5;
                    if h_nom < o.min_dt {
                        let why = match outcome {
                            Err(e) => e.to_string(),
                            _ => format!(
                                "Newton did not converge in {} iterations",
                                o.max_iterations
                            ),
                        };
                        return Err(AncfError::Convergence(format!(
                            "time step rejected down to {h_nom:.3e} < min_dt {:.1e} at t = {t:.6}: {why}",
                            o.min_dt
                        )));
                    }
                    continue;
                }
            };
            h_nom = (2.0 * h_nom).min(o.dt);
            total_it += its;
            steps += 1;
            let (a1, q1, mut v1) = state(&acc1);
            // Index 3 leaves the velocities off the constraint manifold by O(h): project them.
            project(&q1, &mut v1, t1)?;
            a = a1;
            q = q1;
            v = v1;
            acc = acc1;
            lam = lam1;
            t = t1;
            let e = red.expand(&q, t)?;
            let ev = red.expand_velocity(&v, t);
            let (kin, strain) = energy(&e, &ev)?;
            let (mesh_work, dissipated) =
                energetics.record(self.model, t, h, &e[..nm], &ev[..nm], &e0[..nm])?;
            let work: f64 = mesh_work
                + g_body
                    .iter()
                    .zip(&e)
                    .zip(e0)
                    .map(|((f, x), x0)| f * (x - x0))
                    .sum::<f64>();
            let viol = self
                .nonlinear(&e, t)
                .0
                .iter()
                .fold(red.violation(&e, t), |m, x| m.max(x.abs()));
            if !(kin.is_finite() && strain.is_finite()) {
                return Err(AncfError::Convergence(format!(
                    "non-finite energy at t = {t}"
                )));
            }
            observe(
                &StepInfo {
                    t,
                    kinetic: kin,
                    strain,
                    external_work: work,
                    dissipated,
                    newton_iterations: its,
                    constraint_violation: viol,
                },
                &e,
                &ev,
            )?;
        }
        Ok(DynamicSummary {
            steps,
            rejected_steps: rejected,
            newton_iterations: total_it,
            wall_time: wall.elapsed().as_secs_f64(),
            t_final: t,
            n_reduced: nq,
            factorizations,
        })
    }
}
