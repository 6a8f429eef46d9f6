//! Linear constraints `C e = d(t)` (docs/design.md §4), built per scalar equation.
//!
//! Every constraint here is linear with constant coefficients: fixed coordinates, position /
//! gradient / curvature continuity between points of two elements (or two points of one element,
//! Eq. 10, any order independently of the others), slip planes with a moving offset, raw rows.
//! Rows carry a name so that redundant and inconsistent ones can be reported by name.

pub mod curvature;
pub mod interface;
pub mod ties;

use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
pub use crate::reduce::ConstraintRow;
pub use crate::time_function::{rigid_motion_velocity, Rotation, TimeFunction};
use curvature::{curvature_row, gradient_row, position_row, QuantityRow};
use nalgebra::Vector3;
use std::collections::BTreeMap;
use std::sync::Arc;
pub use ties::{PointJoint, Tie, TieKind};

/// Where a quantity is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum At {
    /// A node of the element (its local position).
    Node(usize),
    /// A reference point, located in the element.
    Point([f64; 3]),
}

/// What is made equal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    /// The position `r` itself (C0 continuity, Eq. 9).
    Position,
    /// `r_X beta`
    Gradient(Vector3<f64>),
    /// `u^T r_XX v`
    Curvature(Vector3<f64>, Vector3<f64>),
}

impl Quantity {
    fn label(&self) -> String {
        let name = |v: &Vector3<f64>| -> String {
            for j in 0..3 {
                if (v - Vector3::ith(j, 1.0)).norm() < 1e-15 {
                    return format!("X{}", j + 1);
                }
            }
            format!("({:.3},{:.3},{:.3})", v[0], v[1], v[2])
        };
        match self {
            Quantity::Position => "r".into(),
            Quantity::Gradient(b) => format!("r_{}", name(b)),
            Quantity::Curvature(u, v) => format!("r_{}{}", name(u), name(v)),
        }
    }
}

/// A builder of linear constraints on one mesh.
#[derive(Debug, Clone)]
pub struct Constraints {
    mesh: Arc<Mesh>,
    rows: Vec<ConstraintRow>,
    /// The first global coordinate of the mesh's (its part's, in a model of several).
    offset: usize,
    /// The number of global coordinates (the model's).
    n_full: usize,
}

impl Constraints {
    /// An empty builder for `mesh`; the rows added later refer to its global coordinates.
    pub fn new(mesh: Arc<Mesh>) -> Self {
        Self {
            n_full: mesh.n_dofs(),
            mesh,
            rows: Vec::new(),
            offset: 0,
        }
    }

    /// An empty builder for part `part` of `model`: the element, node and point arguments refer
    /// to that part's mesh, the rows to the model's global coordinates (a raw DOF, as in
    /// [`Constraints::fix_dofs`] and [`Constraints::linear`], is global). Builders of the parts
    /// of one model combine with [`Constraints::absorb`].
    pub fn for_model(model: &crate::Model, part: usize) -> Self {
        Self {
            mesh: model.part(part).mesh().clone(),
            rows: Vec::new(),
            offset: model.part_dofs(part).start,
            n_full: model.n_dofs(),
        }
    }

    /// Append the rows of `other`, a builder of the same model (another part's, or ties).
    pub fn absorb(&mut self, other: Constraints) -> Result<()> {
        if other.n_full != self.n_full {
            return Err(AncfError::input(format!(
                "the constraints are for {} coordinates, these for {}",
                other.n_full, self.n_full
            )));
        }
        self.rows.extend(other.rows);
        Ok(())
    }

    /// The first global coordinate of the builder's mesh (0 unless built by
    /// [`Constraints::for_model`] for a later part).
    pub fn offset(&self) -> usize {
        self.offset
    }
    /// The number of global coordinates the rows refer to.
    pub fn n_full(&self) -> usize {
        self.n_full
    }
    /// The mesh the rows are written for.
    pub fn mesh(&self) -> &Arc<Mesh> {
        &self.mesh
    }
    /// The scalar rows added so far, in insertion order (the order the elimination of
    /// [`crate::reduce`] processes them in).
    pub fn rows(&self) -> &[ConstraintRow] {
        &self.rows
    }
    /// Number of scalar rows (a vector condition adds three).
    pub fn len(&self) -> usize {
        self.rows.len()
    }
    /// True when no row was added.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Element parameters of a location.
    pub fn locate(&self, e: usize, at: At) -> Result<[f64; 3]> {
        self.mesh.check_element(e)?;
        match at {
            At::Node(n) => {
                let k = self
                    .mesh
                    .element_nodes(e)
                    .iter()
                    .position(|&m| m == n)
                    .ok_or_else(|| {
                        AncfError::input(format!("node {n} is not a node of element {e}"))
                    })?;
                Ok(self.mesh.element().node_param(k))
            }
            At::Point(x) => self.mesh.locate_in(e, x),
        }
    }

    fn row_of(&self, q: Quantity, e: usize, xi: [f64; 3]) -> Result<QuantityRow> {
        match q {
            Quantity::Position => position_row(&self.mesh, e, xi),
            Quantity::Gradient(b) => gradient_row(&self.mesh, e, xi, b),
            Quantity::Curvature(u, v) => curvature_row(&self.mesh, e, xi, u, v),
        }
    }

    /// `q(element a at at_a) - q(element b at at_b) = 0` for the spatial components `axes`
    /// (0, 1, 2). Returns the number of rows added.
    pub fn equate(
        &mut self,
        q: Quantity,
        ea: usize,
        at_a: At,
        eb: usize,
        at_b: At,
        axes: &[usize],
    ) -> Result<usize> {
        if q != Quantity::Position && self.mesh.dofs_per_node() != 12 {
            return Err(AncfError::input(format!(
                "{} continuity needs nodal gradients; a {} mesh has positions only",
                q.label(),
                self.mesh.kind().name()
            )));
        }
        let xa = self.locate(ea, at_a)?;
        let xb = self.locate(eb, at_b)?;
        let ra = self.row_of(q, ea, xa)?;
        let rb = self.row_of(q, eb, xb)?;
        let place = |at: At| match at {
            At::Node(n) => format!("node {n}"),
            At::Point(x) => format!("X = {x:?}"),
        };
        let mut added = 0;
        for &i in axes {
            if i > 2 {
                return Err(AncfError::input(format!("axis {i} is not 0, 1 or 2")));
            }
            let entries = difference_entries(
                ra.coef
                    .iter()
                    .enumerate()
                    .map(|(a, &c)| (self.offset + self.mesh.dof(ea, a, i), c)),
                rb.coef
                    .iter()
                    .enumerate()
                    .map(|(a, &c)| (self.offset + self.mesh.dof(eb, a, i), c)),
            );
            let name = if at_a == at_b && ea != eb {
                format!(
                    "{}[{}] continuity, elements {ea}/{eb} at {}",
                    q.label(),
                    i + 1,
                    place(at_a)
                )
            } else {
                format!(
                    "{}[{}] equal, element {ea} at {} / element {eb} at {}",
                    q.label(),
                    i + 1,
                    place(at_a),
                    place(at_b)
                )
            };
            if entries.is_empty() {
                // identically satisfied (e.g. a gradient tangent to a shared brick face): no row
                continue;
            }
            self.rows.push(ConstraintRow {
                name,
                entries,
                rhs: 0.0,
                rhs_fn: None,
            });
            added += 1;
        }
        Ok(added)
    }

    /// Curvature continuity `r_XiXj` (pairs 1-based as in the paper) at a node or point.
    pub fn curvature_continuity(
        &mut self,
        ea: usize,
        eb: usize,
        at: At,
        pairs: &[(usize, usize)],
        axes: &[usize],
    ) -> Result<usize> {
        let mut n = 0;
        for &(i, j) in pairs {
            if !(1..=3).contains(&i) || !(1..=3).contains(&j) {
                return Err(AncfError::input(format!(
                    "curvature component ({i}, {j}) must use indices 1..=3"
                )));
            }
            n += self.equate(
                Quantity::Curvature(Vector3::ith(i - 1, 1.0), Vector3::ith(j - 1, 1.0)),
                ea,
                at,
                eb,
                at,
                axes,
            )?;
        }
        Ok(n)
    }

    /// Fix single coordinates at given values.
    pub fn fix_dofs(&mut self, dofs: &[usize], values: &[f64]) -> Result<()> {
        if dofs.len() != values.len() {
            return Err(AncfError::input(
                "fix_dofs: dofs and values differ in length",
            ));
        }
        for (&d, &v) in dofs.iter().zip(values) {
            if d >= self.n_full {
                return Err(AncfError::input(format!(
                    "DOF {d} does not exist (the mesh has {} DOF)",
                    self.n_full
                )));
            }
            self.rows.push(ConstraintRow {
                name: format!("fixed DOF {d}"),
                entries: vec![(d, 1.0)],
                rhs: v,
                rhs_fn: None,
            });
        }
        Ok(())
    }

    /// Fix coordinates of a node at their reference values: `slots` 0 = position, 1..=3 = r_Xj.
    pub fn fix_node(&mut self, node: usize, slots: &[usize]) -> Result<()> {
        let dpn = self.mesh.dofs_per_node();
        if node >= self.mesh.n_nodes() {
            return Err(AncfError::input(format!(
                "node {node} does not exist (the mesh has {} nodes)",
                self.mesh.n_nodes()
            )));
        }
        for &s in slots {
            if 3 * s >= dpn {
                return Err(AncfError::input(format!(
                    "node slot {s} does not exist for a {} mesh",
                    self.mesh.kind().name()
                )));
            }
            for i in 0..3 {
                let local = node * dpn + 3 * s + i;
                let d = self.offset + local;
                let what = if s == 0 {
                    format!("r[{}]", i + 1)
                } else {
                    format!("r_X{}[{}]", s, i + 1)
                };
                self.rows.push(ConstraintRow {
                    name: format!("fixed {what} of node {node}"),
                    entries: vec![(d, 1.0)],
                    rhs: self.mesh.reference_state()[local],
                    rhs_fn: None,
                });
            }
        }
        Ok(())
    }

    /// The position of `node` prescribed: `r_i = f_i(t)` (a moving support, e.g. a shaken
    /// base; rheonomic rows, eliminated as `e = B q + e_p(t)`).
    pub fn prescribe_node(&mut self, node: usize, f: [TimeFunction; 3]) -> Result<()> {
        let dpn = self.mesh.dofs_per_node();
        if node >= self.mesh.n_nodes() {
            return Err(AncfError::input(format!(
                "node {node} does not exist (the mesh has {} nodes)",
                self.mesh.n_nodes()
            )));
        }
        for (i, f) in f.into_iter().enumerate() {
            f.validate()?;
            self.rows.push(ConstraintRow {
                name: format!("prescribed r[{}] of node {node}", i + 1),
                entries: vec![(self.offset + node * dpn + i, 1.0)],
                rhs: 0.0,
                rhs_fn: Some(f),
            });
        }
        Ok(())
    }

    /// Clamp nodes: every coordinate of each node (position and, for ANCF kinds, the three
    /// gradients) held at its reference value. Nodes are taken in ascending order, once each, so
    /// a node clamped twice (two clamp planes meeting at an edge) adds no redundant rows.
    pub fn fix_nodes(&mut self, nodes: &[usize]) -> Result<()> {
        let mut nodes = nodes.to_vec();
        nodes.sort_unstable();
        nodes.dedup();
        let slots: Vec<usize> = (0..self.mesh.dofs_per_node() / 3).collect();
        for n in nodes {
            self.fix_node(n, &slots)?;
        }
        Ok(())
    }

    /// Clamp the plane `X[axis] = value` of the reference configuration: every node on it (found
    /// by [`nodes_on_plane`](crate::loads::nodes_on_plane)) held by [`Constraints::fix_nodes`].
    /// Returns the clamped nodes (ascending); an `axis` above 2 is an error naming it.
    pub fn clamp_plane(&mut self, axis: usize, value: f64) -> Result<Vec<usize>> {
        let nodes = crate::loads::nodes_on_plane(&self.mesh, axis, value)?;
        self.fix_nodes(&nodes)?;
        Ok(nodes)
    }

    /// A slip plane for nodes: `n . r = offset(t)` and `n . (r_X t_k) = 0` for two tangents of the
    /// plane (the normal components of the in-plane gradients), so the nodes slide on the plane
    /// and the body's surface stays tangent to it.
    pub fn slip_plane(
        &mut self,
        nodes: &[usize],
        normal: [f64; 3],
        offset: TimeFunction,
    ) -> Result<()> {
        offset.validate()?;
        let n = Vector3::from(normal);
        if !(n.norm() > 0.0) || !n.iter().all(|v| v.is_finite()) {
            return Err(AncfError::input(format!(
                "slip plane normal {normal:?} must be a non-zero finite vector"
            )));
        }
        let n = n.normalize();
        let helper = if n[0].abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let t1 = n.cross(&helper).normalize();
        let t2 = n.cross(&t1);
        let dpn = self.mesh.dofs_per_node();
        for &node in nodes {
            if node >= self.mesh.n_nodes() {
                return Err(AncfError::input(format!(
                    "slip plane: node {node} does not exist"
                )));
            }
            let b = self.offset + node * dpn;
            self.rows.push(ConstraintRow {
                name: format!("slip plane: normal position of node {node}"),
                entries: (0..3)
                    .map(|i| (b + i, n[i]))
                    .filter(|(_, v)| *v != 0.0)
                    .collect(),
                rhs: 0.0,
                rhs_fn: Some(offset.clone()),
            });
            if dpn == 12 {
                for (k, t) in [t1, t2].iter().enumerate() {
                    // n . (sum_m t_m r_Xm)
                    let mut entries = Vec::new();
                    for m in 0..3 {
                        for i in 0..3 {
                            let c = t[m] * n[i];
                            if c.abs() > 1e-15 {
                                entries.push((b + 3 + 3 * m + i, c));
                            }
                        }
                    }
                    self.rows.push(ConstraintRow {
                        name: format!(
                            "slip plane: normal part of in-plane gradient {} of node {node}",
                            k + 1
                        ),
                        entries,
                        rhs: 0.0,
                        rhs_fn: None,
                    });
                }
            }
        }
        Ok(())
    }

    /// Prescribe a position component of a material point: `r_axis(element, at) = f(t)`
    /// (a prescribed linear motion; a spherical joint to a body whose motion is prescribed).
    pub fn prescribe_position(
        &mut self,
        e: usize,
        at: At,
        axis: usize,
        f: TimeFunction,
    ) -> Result<()> {
        f.validate()?;
        if axis > 2 {
            return Err(AncfError::input(format!("axis {axis} is not 0, 1 or 2")));
        }
        let xi = self.locate(e, at)?;
        let row = position_row(&self.mesh, e, xi)?;
        let entries: Vec<(usize, f64)> = row
            .coef
            .iter()
            .enumerate()
            .filter(|(_, c)| c.abs() > 1e-15)
            .map(|(a, &c)| (self.offset + self.mesh.dof(e, a, axis), c))
            .collect();
        self.rows.push(ConstraintRow {
            name: format!("prescribed r[{}] of element {e} at {at:?}", axis + 1),
            entries,
            rhs: 0.0,
            rhs_fn: Some(f),
        });
        Ok(())
    }

    /// The material point at reference position `x` follows a rotation: `r(x, t) = c +
    /// R(rate t) (x - c)`, three rows with harmonic right-hand sides (a spherical joint to a
    /// body driven about a fixed axis). Returns the element the point was located in.
    pub fn rotate_point(&mut self, x: [f64; 3], rot: &Rotation) -> Result<usize> {
        let a = rot.unit_axis()?;
        let (el, _) = self.mesh.locate(x)?;
        let c = Vector3::from(rot.point);
        let r = Vector3::from(x) - c;
        let along = a * a.dot(&r);
        let perp = r - along;
        let side = a.cross(&r);
        for i in 0..3 {
            // x_i(t) = c_i + along_i + perp_i cos(phi) + side_i sin(phi) = offset + amp sin(phi + phase)
            let f = TimeFunction::Harmonic {
                offset: c[i] + along[i],
                amplitude: (perp[i] * perp[i] + side[i] * side[i]).sqrt(),
                omega: rot.rate,
                phase: perp[i].atan2(side[i]),
            };
            self.prescribe_position(el, At::Point(x), i, f)?;
        }
        Ok(el)
    }

    /// Raw rows `C e = d`.
    pub fn linear(&mut self, rows: Vec<(Vec<(usize, f64)>, f64)>) -> Result<()> {
        let base = self.rows.len();
        for (k, (entries, d)) in rows.into_iter().enumerate() {
            for &(c, v) in &entries {
                if c >= self.n_full || !v.is_finite() {
                    return Err(AncfError::input(format!(
                        "linear row {k}: bad entry ({c}, {v})"
                    )));
                }
            }
            if !d.is_finite() {
                return Err(AncfError::input(format!(
                    "linear row {k}: right-hand side is not finite"
                )));
            }
            self.rows.push(ConstraintRow {
                name: format!("linear row {k} (#{})", base + k),
                entries,
                rhs: d,
                rhs_fn: None,
            });
        }
        Ok(())
    }

    /// Eliminate the constraints: `e = B q + e_p(t)` (relative rank tolerance 1e-10).
    pub fn reduce(&self) -> Result<crate::reduce::Reduction> {
        crate::reduce::Reduction::new(self.n_full, &self.rows, 1e-10)
    }

    /// Push a prepared row.
    pub fn push(&mut self, row: ConstraintRow) {
        self.rows.push(row);
    }

    /// On every face shared by two elements, at each of its nodes, make the mixed curvatures
    /// `n^T r_XX t1` and `n^T r_XX t2` equal (n the face normal, t1, t2 tangents, all in X): the
    /// derivatives of the normal gradient along the face. For the brick on an X1-face these are
    /// exactly the paper's r_X1X2 and r_X1X3 (24 rows per face); for the tetrahedra the same rule
    /// gives 18 rows per face. Returns the number of rows added.
    pub fn curvature_continuity_on_interfaces(&mut self) -> Result<usize> {
        let mesh = self.mesh.clone();
        if mesh.dofs_per_node() != 12 {
            return Err(AncfError::input(format!(
                "curvature continuity needs an ANCF mesh (nodal gradients); a {} mesh has \
                 positions only",
                mesh.kind().name()
            )));
        }
        let el = mesh.element();
        // faces keyed by their sorted node list
        let mut faces: BTreeMap<Vec<usize>, Vec<(usize, usize)>> = BTreeMap::new();
        for e in 0..mesh.n_elements() {
            let nodes = mesh.element_nodes(e);
            for (fi, f) in el.faces().iter().enumerate() {
                let mut key: Vec<usize> = f.nodes.iter().map(|&k| nodes[k]).collect();
                key.sort_unstable();
                faces.entry(key).or_default().push((e, fi));
            }
        }
        let mut added = 0;
        for (key, owners) in faces {
            if owners.len() != 2 {
                continue;
            }
            let (ea, fa) = owners[0];
            let eb = owners[1].0;
            // face normal and tangents from the reference geometry at the face's first node
            let face = &el.faces()[fa];
            let pts: Vec<Vector3<f64>> = face
                .nodes
                .iter()
                .map(|&k| {
                    let n = mesh.element_nodes(ea)[k];
                    Vector3::from_column_slice(&mesh.reference_state()[12 * n..12 * n + 3])
                })
                .collect();
            let t1 = (pts[1] - pts[0]).normalize();
            let nrm = t1.cross(&(pts[2] - pts[0])).normalize();
            let t2 = nrm.cross(&t1);
            for &node in &key {
                for t in [t1, t2] {
                    added += self.equate(
                        Quantity::Curvature(nrm, t),
                        ea,
                        At::Node(node),
                        eb,
                        At::Node(node),
                        &[0, 1, 2],
                    )?;
                }
            }
        }
        Ok(added)
    }
}

/// The entries of the row `sum c_a q_a - sum c_b q_b` (the `plus` and `minus` pairs of
/// coordinate and coefficient): coefficients on one coordinate summed, in ascending order,
/// those below 1e-14 of the largest dropped (empty when the difference vanishes identically,
/// e.g. a gradient tangent to a shared brick face).
pub(crate) fn difference_entries(
    plus: impl IntoIterator<Item = (usize, f64)>,
    minus: impl IntoIterator<Item = (usize, f64)>,
) -> Vec<(usize, f64)> {
    let mut acc: BTreeMap<usize, f64> = BTreeMap::new();
    for (d, c) in plus {
        *acc.entry(d).or_default() += c;
    }
    for (d, c) in minus {
        *acc.entry(d).or_default() -= c;
    }
    let scale = acc.values().fold(0.0f64, |m, v| m.max(v.abs()));
    acc.into_iter()
        .filter(|(_, v)| v.abs() > 1e-14 * scale)
        .collect()
}
