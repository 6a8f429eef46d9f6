//! Meshes: nodes (structure coordinates X), connectivity, the reference state `e_o` and the
//! per-node maps `T_k = dX/dxi` from global Cartesian gradients to element parameter gradients.
//!
//! The reference state defaults to `[X_k, I, I, I]` per node (straight geometry: position equals
//! structure coordinates, gradients are the identity). A curved stress-free reference is a state
//! `e_o` with other positions and gradients; `F = J_e J_o^-1` with `J_o` interpolated from `e_o`
//! (Eq. 3), so `e = e_o` is stress-free whatever its shape.
//!
//! Bricks may be any hexahedron with positive Jacobian: the map at node k is the Jacobian of the
//! trilinear map through the eight nodes there (the three edges leaving the node), which the
//! brick interpolates exactly; tetrahedra use their edge vectors (see [`crate::element`]).

use crate::element::{Element, ElementKind, MAX_FUNCS};
use crate::error::{AncfError, Result};
use crate::kinematics;
use nalgebra::{Matrix3, Vector3};

mod grid;

/// A mesh of one element kind.
#[derive(Debug, Clone)]
pub struct Mesh {
    kind: ElementKind,
    nodes: Vec<[f64; 3]>,
    elements: Vec<usize>,
    node_maps: Vec<Matrix3<f64>>,
    reference: Vec<f64>,
}

/// Effective shape functions of one element at one point: values and parameter derivatives of the
/// functions multiplying the *global* nodal vectors (see [`crate::element`]).
#[derive(Debug, Clone, Copy)]
pub struct EffectiveShape {
    /// Number of effective shape functions in use (`n_funcs` of the element; entries past it are
    /// unused).
    pub nf: usize,
    /// Values `N_a` at the point.
    pub n: [f64; MAX_FUNCS],
    /// Parameter gradients `dN_a/dxi_j`.
    pub d1: [[f64; 3]; MAX_FUNCS],
    /// Second parameter derivatives in Voigt order ([`crate::element::D2_PAIRS`]); zero unless
    /// asked for.
    pub d2: [[f64; 6]; MAX_FUNCS],
}

impl Mesh {
    /// A mesh from nodes (structure coordinates) and flat or nested connectivity.
    /// `reference` is the stress-free state `e_o` (`n_dofs`); `None` gives the straight one.
    pub fn new(
        kind: ElementKind,
        nodes: Vec<[f64; 3]>,
        elements: Vec<Vec<usize>>,
        reference: Option<Vec<f64>>,
    ) -> Result<Self> {
        let el = kind.element();
        let npe = el.n_nodes();
        check_dofs(
            "nodes",
            nodes.len().checked_mul(kind.dofs_per_node()),
            nodes.len(),
        )?;
        if nodes.is_empty() {
            return Err(AncfError::mesh("the mesh has no nodes"));
        }
        if elements.is_empty() {
            return Err(AncfError::mesh("the mesh has no elements"));
        }
        for (i, x) in nodes.iter().enumerate() {
            if x.iter().any(|v| !v.is_finite()) {
                return Err(AncfError::mesh(format!(
                    "node {i} has a non-finite coordinate {x:?}"
                )));
            }
        }
        let mut flat = Vec::with_capacity(elements.len() * npe);
        let mut used = vec![false; nodes.len()];
        for (e, conn) in elements.iter().enumerate() {
            if conn.len() != npe {
                return Err(AncfError::mesh(format!(
                    "element {e} has {} nodes, a {} needs {npe}",
                    conn.len(),
                    kind.name()
                )));
            }
            for (a, &n) in conn.iter().enumerate() {
                if n >= nodes.len() {
                    return Err(AncfError::mesh(format!(
                        "element {e} refers to node {n} (local {a}), but the mesh has {} nodes",
                        nodes.len()
                    )));
                }
                if conn[..a].contains(&n) {
                    return Err(AncfError::mesh(format!("element {e} lists node {n} twice")));
                }
                used[n] = true;
            }
            flat.extend_from_slice(conn);
        }
        if let Some(n) = used.iter().position(|u| !u) {
            return Err(AncfError::mesh(format!(
                "node {n} is not used by any element"
            )));
        }
        check_duplicate_nodes(&nodes)?;
        let mut node_maps = Vec::with_capacity(flat.len());
        for (e, conn) in flat.chunks(npe).enumerate() {
            node_maps.extend(straight_maps(kind, e, conn, &nodes)?);
        }
        let dpn = kind.dofs_per_node();
        let reference = match reference {
            Some(r) => {
                if r.len() != nodes.len() * dpn {
                    return Err(AncfError::input(format!(
                        "reference_state has {} entries, the mesh has {} DOF",
                        r.len(),
                        nodes.len() * dpn
                    )));
                }
                if let Some(i) = r.iter().position(|v| !v.is_finite()) {
                    return Err(AncfError::input(format!(
                        "reference_state[{i}] is not finite"
                    )));
                }
                r
            }
            None => straight_reference(kind, &nodes),
        };
        Ok(Self {
            kind,
            nodes,
            elements: flat,
            node_maps,
            reference,
        })
    }

    /// The same mesh with a curved stress-free reference from a map of the structure coordinates:
    /// `map(k, X_k) = (x(X_k), dx/dX(X_k))`, the mapped position and its Jacobian at node k.
    /// E.g. a straight bar in X bent into an arc: `e = e_o` is then stress-free, and the
    /// gradients of `e_o` are the map's Jacobian.
    pub fn with_mapped_reference(
        self,
        map: &dyn Fn(usize, [f64; 3]) -> ([f64; 3], Matrix3<f64>),
    ) -> Result<Self> {
        let dpn = self.dofs_per_node();
        let mut r = vec![0.0; self.n_dofs()];
        for (n, x) in self.nodes.iter().enumerate() {
            let (p, j) = map(n, *x);
            r[n * dpn..n * dpn + 3].copy_from_slice(&p);
            if dpn == 12 {
                for m in 0..3 {
                    for i in 0..3 {
                        r[n * dpn + 3 + 3 * m + i] = j[(i, m)];
                    }
                }
            }
        }
        if let Some(i) = r.iter().position(|v| !v.is_finite()) {
            return Err(AncfError::input(format!(
                "the reference map gives a non-finite value at node {}",
                i / dpn
            )));
        }
        self.with_reference(r)
    }

    /// The same mesh with another stress-free reference state.
    pub fn with_reference(mut self, reference: Vec<f64>) -> Result<Self> {
        if reference.len() != self.n_dofs() {
            return Err(AncfError::input(format!(
                "reference_state has {} entries, the mesh has {} DOF",
                reference.len(),
                self.n_dofs()
            )));
        }
        self.reference = reference;
        Ok(self)
    }

    /// The element kind of every cell.
    pub fn kind(&self) -> ElementKind {
        self.kind
    }
    /// The interpolation of the mesh's element kind.
    pub fn element(&self) -> &'static dyn Element {
        self.kind.element()
    }
    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }
    /// Number of elements (cells).
    pub fn n_elements(&self) -> usize {
        self.elements.len() / self.element().n_nodes()
    }
    /// Global coordinates per node: 12 for the ANCF kinds (`[r, r_X1, r_X2, r_X3]`), 3 for the
    /// position-only ones.
    pub fn dofs_per_node(&self) -> usize {
        self.kind.dofs_per_node()
    }
    /// Length of the global coordinate vector `e`: `n_nodes * dofs_per_node`.
    pub fn n_dofs(&self) -> usize {
        self.nodes.len() * self.dofs_per_node()
    }
    /// Structure coordinates of the nodes.
    pub fn nodes(&self) -> &[[f64; 3]] {
        &self.nodes
    }
    /// Flat connectivity, `n_elements * nodes_per_element`.
    pub fn connectivity(&self) -> &[usize] {
        &self.elements
    }
    /// Node indices of element `e`.
    pub fn element_nodes(&self, e: usize) -> &[usize] {
        let npe = self.element().n_nodes();
        &self.elements[e * npe..(e + 1) * npe]
    }
    /// The stress-free reference state `e_o`.
    pub fn reference_state(&self) -> &[f64] {
        &self.reference
    }
    /// Map `T = dX/dxi` of local node `k` of element `e`.
    pub fn node_map(&self, e: usize, k: usize) -> &Matrix3<f64> {
        &self.node_maps[e * self.element().n_nodes() + k]
    }
    /// Global DOF of component `i` of effective function `a` of element `e`.
    #[inline]
    pub fn dof(&self, e: usize, a: usize, i: usize) -> usize {
        let el = self.element();
        let s = el.slots();
        self.element_nodes(e)[a / s] * self.dofs_per_node() + 3 * (a % s) + i
    }

    /// Check an element index, naming it in the error.
    pub fn check_element(&self, e: usize) -> Result<()> {
        if e >= self.n_elements() {
            return Err(AncfError::input(format!(
                "element {e} does not exist (the mesh has {} elements)",
                self.n_elements()
            )));
        }
        Ok(())
    }

    /// Check a state vector's length and values.
    pub fn check_state(&self, name: &str, e: &[f64]) -> Result<()> {
        check_vector(name, e, self.n_dofs(), "mesh")
    }

    /// Effective shape functions of element `e` at parameters `xi` (second derivatives if asked).
    pub fn effective_shape(&self, e: usize, xi: [f64; 3], second: bool) -> EffectiveShape {
        let el = self.element();
        let nf = el.n_funcs();
        let s = el.slots();
        let mut n = [0.0; MAX_FUNCS];
        let mut d1 = [[0.0; 3]; MAX_FUNCS];
        let mut d2 = [[0.0; 6]; MAX_FUNCS];
        el.eval(
            xi,
            &mut n[..nf],
            &mut d1[..nf],
            if second { Some(&mut d2[..nf]) } else { None },
        );
        let mut out = EffectiveShape { nf, n, d1, d2 };
        if s > 1 {
            for k in 0..el.n_nodes() {
                let t = self.node_map(e, k);
                let base = s * k;
                for m in 0..3 {
                    let a = base + 1 + m;
                    let mut nv = 0.0;
                    let mut g1 = [0.0; 3];
                    let mut g2 = [0.0; 6];
                    for j in 0..3 {
                        let c = t[(m, j)];
                        if c == 0.0 {
                            continue;
                        }
                        let src = base + 1 + j;
                        nv += c * n[src];
                        for p in 0..3 {
                            g1[p] += c * d1[src][p];
                        }
                        for p in 0..6 {
                            g2[p] += c * d2[src][p];
                        }
                    }
                    out.n[a] = nv;
                    out.d1[a] = g1;
                    out.d2[a] = g2;
                }
            }
        }
        out
    }

    /// Gather the nodal vectors of element `e` from a global state: `x[i][a]`.
    #[inline]
    pub fn gather<const NF: usize>(&self, e: usize, state: &[f64]) -> [[f64; NF]; 3] {
        let el = self.element();
        let s = el.slots();
        let dpn = self.dofs_per_node();
        let mut x = [[0.0; NF]; 3];
        for (k, &node) in self.element_nodes(e).iter().enumerate() {
            for slot in 0..s {
                let a = s * k + slot;
                let base = node * dpn + 3 * slot;
                for i in 0..3 {
                    x[i][a] = state[base + i];
                }
            }
        }
        x
    }

    /// `sum_a state_a (x) dN_a/dxi`: the parameter gradient matrix of a state at a point.
    pub fn parameter_gradient(&self, e: usize, sh: &EffectiveShape, state: &[f64]) -> Matrix3<f64> {
        let mut j = Matrix3::zeros();
        for a in 0..sh.nf {
            let dof = self.dof(e, a, 0);
            let v = Vector3::new(state[dof], state[dof + 1], state[dof + 2]);
            j += v * Vector3::from(sh.d1[a]).transpose();
        }
        j
    }

    /// `sum_a state_a N_a`: the interpolated position.
    pub fn interpolate(&self, e: usize, sh: &EffectiveShape, state: &[f64]) -> Vector3<f64> {
        let mut r = Vector3::zeros();
        for a in 0..sh.nf {
            let dof = self.dof(e, a, 0);
            r += Vector3::new(state[dof], state[dof + 1], state[dof + 2]) * sh.n[a];
        }
        r
    }

    /// Position `r` and gradient matrix `F = J_e J_o^-1` (columns `r_X1, r_X2, r_X3`) of state
    /// `state` at parameters `xi` of element `e`.
    pub fn evaluate(
        &self,
        e: usize,
        xi: [f64; 3],
        state: &[f64],
    ) -> Result<(Vector3<f64>, Matrix3<f64>)> {
        self.check_element(e)?;
        self.check_state("e", state)?;
        if xi.iter().any(|v| !v.is_finite()) {
            return Err(AncfError::input(format!("xi {xi:?} is not finite")));
        }
        let sh = self.effective_shape(e, xi, false);
        let jo = self.parameter_gradient(e, &sh, &self.reference);
        let je = self.parameter_gradient(e, &sh, state);
        let joi = kinematics::reference_inverse(&jo, || format!("element {e} at xi = {xi:?}"))?;
        Ok((
            self.interpolate(e, &sh, state),
            kinematics::deformation_gradient(&je, &joi),
        ))
    }

    /// Parameters of the reference point `x` in element `e` (Newton on the reference map); an
    /// error if the point is not inside that element.
    pub fn locate_in(&self, e: usize, x: [f64; 3]) -> Result<[f64; 3]> {
        self.check_element(e)?;
        let el = self.element();
        let target = Vector3::from(x);
        let mut xi = if el.n_nodes() == 4 {
            [0.25; 3]
        } else {
            [0.5; 3]
        };
        let mut ok = false;
        for _ in 0..50 {
            let sh = self.effective_shape(e, xi, false);
            let r = self.interpolate(e, &sh, &self.reference);
            let jo = self.parameter_gradient(e, &sh, &self.reference);
            let Some(joi) = jo.try_inverse() else { break };
            let d = joi * (target - r);
            for k in 0..3 {
                xi[k] += d[k];
            }
            if d.norm() < 1e-13 {
                ok = true;
                break;
            }
        }
        if ok && el.contains(xi, 1e-9) {
            for v in xi.iter_mut() {
                if v.abs() < 1e-14 {
                    *v = 0.0;
                }
                if (*v - 1.0).abs() < 1e-14 {
                    *v = 1.0;
                }
            }
            return Ok(xi);
        }
        Err(AncfError::input(format!(
            "point {x:?} is not inside element {e}"
        )))
    }

    /// Find the element and parameters of the reference point `x` (reference configuration).
    /// Returns the first element (lowest index) containing it.
    pub fn locate(&self, x: [f64; 3]) -> Result<(usize, [f64; 3])> {
        if x.iter().any(|v| !v.is_finite()) {
            return Err(AncfError::input(format!("point {x:?} is not finite")));
        }
        for e in 0..self.n_elements() {
            // Bounding box of the nodes' reference positions, enlarged by 25% (curved elements).
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for &n in self.element_nodes(e) {
                let p = &self.reference[n * self.dofs_per_node()..];
                for d in 0..3 {
                    lo[d] = lo[d].min(p[d]);
                    hi[d] = hi[d].max(p[d]);
                }
            }
            let diag = (0..3).map(|d| (hi[d] - lo[d]).powi(2)).sum::<f64>().sqrt();
            if (0..3).any(|d| x[d] < lo[d] - 0.25 * diag || x[d] > hi[d] + 0.25 * diag) {
                continue;
            }
            if let Ok(xi) = self.locate_in(e, x) {
                return Ok((e, xi));
            }
        }
        Err(AncfError::input(format!(
            "point {x:?} lies in no element of the mesh"
        )))
    }
}

/// The largest mesh the library builds, in nodal coordinates (DOF): 2e7 DOF take about 1.6 GB
/// for the nodal data alone (reference state, node maps) and far more for a mass matrix or a
/// tangent, so a larger request is almost certainly a typo (`cells = (100000, 100000, 1000)`)
/// that would otherwise abort the process with a failed allocation.
pub const MAX_DOFS: usize = 20_000_000;

/// Bytes per DOF of a mesh's own arrays (nodes, reference state, node maps), for the message.
const BYTES_PER_DOF: usize = 80;

/// `dofs` (None: it overflowed `usize`) within [`MAX_DOFS`], else an error naming `what`.
fn check_dofs(what: &str, dofs: Option<usize>, nodes: usize) -> Result<()> {
    match dofs {
        Some(d) if d <= MAX_DOFS => Ok(()),
        Some(d) => Err(AncfError::input(format!(
            "{what}: {nodes} nodes make {d} DOF (about {:.1} GB), above the limit of {MAX_DOFS} DOF",
            (d as f64) * BYTES_PER_DOF as f64 / 1e9
        ))),
        None => Err(AncfError::input(format!(
            "{what}: the mesh would have more DOF than fit in memory (limit {MAX_DOFS} DOF)"
        ))),
    }
}

/// `e` has `n` entries (else an error naming `name` and the `owner`'s DOF) and every one is
/// finite (else an error naming the entry).
pub(crate) fn check_vector(name: &str, e: &[f64], n: usize, owner: &str) -> Result<()> {
    if e.len() != n {
        return Err(AncfError::input(format!(
            "{name} has {} entries, the {owner} has {n} DOF",
            e.len()
        )));
    }
    if let Some(i) = e.iter().position(|v| !v.is_finite()) {
        return Err(AncfError::input(format!(
            "{name}[{i}] is not finite ({})",
            e[i]
        )));
    }
    Ok(())
}

/// The straight reference state `[X_k, I, I, I]` (or `[X_k]` for position-only kinds).
fn straight_reference(kind: ElementKind, nodes: &[[f64; 3]]) -> Vec<f64> {
    let dpn = kind.dofs_per_node();
    let mut e = vec![0.0; nodes.len() * dpn];
    for (k, x) in nodes.iter().enumerate() {
        e[k * dpn..k * dpn + 3].copy_from_slice(x);
        if dpn == 12 {
            e[k * dpn + 3] = 1.0;
            e[k * dpn + 7] = 1.0;
            e[k * dpn + 11] = 1.0;
        }
    }
    e
}

/// The per-node maps `T_k` of an element of a straight mesh, with the shape checks.
fn straight_maps(
    kind: ElementKind,
    e: usize,
    conn: &[usize],
    nodes: &[[f64; 3]],
) -> Result<Vec<Matrix3<f64>>> {
    let x = |k: usize| Vector3::from(nodes[conn[k]]);
    let check = |t: &Matrix3<f64>| -> Result<()> {
        let scale = (t.column(0).norm() + t.column(1).norm() + t.column(2).norm()) / 3.0;
        let det = t.determinant();
        if !(det > 1e-12 * scale.powi(3)) {
            return Err(AncfError::mesh(format!(
                "element {e} is inverted or degenerate (det dX/dxi = {det:.3e}); \
                 nodes must follow the documented order with a right-handed frame"
            )));
        }
        Ok(())
    };
    match kind {
        ElementKind::Brick3843 | ElementKind::Hex8 => {
            // Trilinear map X(xi) through the eight nodes; at corner k its Jacobian has the three
            // edges leaving k (oriented along +xi_j). The brick's span contains every trilinear
            // field, so any hexahedron with positive Jacobian is represented exactly; for a
            // parallelepiped all eight maps coincide. The trilinear Hex8 has no gradient slots:
            // the corner Jacobians only check the shape, its maps are the identity (unused).
            let el = kind.element();
            let corner = |p: [f64; 3]| -> usize {
                (0..8)
                    .find(|&k| el.node_param(k) == p)
                    .expect("corner exists")
            };
            let mut maps = Vec::with_capacity(8);
            for k in 0..8 {
                let p = el.node_param(k);
                let mut cols = [Vector3::zeros(); 3];
                for (j, col) in cols.iter_mut().enumerate() {
                    let mut lo = p;
                    let mut hi = p;
                    lo[j] = 0.0;
                    hi[j] = 1.0;
                    *col = x(corner(hi)) - x(corner(lo));
                }
                let t = Matrix3::from_columns(&cols);
                check(&t).map_err(|err| match err {
                    AncfError::Mesh(m) => {
                        AncfError::Mesh(format!("{m} (at local node {k}, node {})", conn[k]))
                    }
                    other => other,
                })?;
                maps.push(t);
            }
            if kind == ElementKind::Hex8 {
                return Ok(vec![Matrix3::identity(); 8]);
            }
            Ok(maps)
        }
        ElementKind::TetAncf | ElementKind::TetAncfQp | ElementKind::Tet4 => {
            let t0 = Matrix3::from_columns(&[x(1) - x(0), x(2) - x(0), x(3) - x(0)]);
            check(&t0)?;
            if kind == ElementKind::Tet4 {
                return Ok(vec![Matrix3::identity(); 4]);
            }
            // slot j of node k: the edge k -> (k + j) mod 4 (see element::tet_ancf)
            Ok((0..4)
                .map(|k| {
                    Matrix3::from_columns(&[
                        x((k + 1) % 4) - x(k),
                        x((k + 2) % 4) - x(k),
                        x((k + 3) % 4) - x(k),
                    ])
                })
                .collect())
        }
    }
}

/// Two nodes at the same structure coordinates are almost always a meshing error (an unmerged
/// seam): reject them by name.
fn check_duplicate_nodes(nodes: &[[f64; 3]]) -> Result<()> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for x in nodes {
        for d in 0..3 {
            lo[d] = lo[d].min(x[d]);
            hi[d] = hi[d].max(x[d]);
        }
    }
    let diag = (0..3)
        .map(|d| (hi[d] - lo[d]).powi(2))
        .sum::<f64>()
        .sqrt()
        .max(1e-300);
    let tol = 1e-10 * diag;
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by(|&a, &b| nodes[a][0].total_cmp(&nodes[b][0]));
    for (i, &a) in order.iter().enumerate() {
        for &b in &order[i + 1..] {
            if nodes[b][0] - nodes[a][0] > tol {
                break;
            }
            let d2: f64 = (0..3).map(|d| (nodes[a][d] - nodes[b][d]).powi(2)).sum();
            if d2.sqrt() <= tol {
                return Err(AncfError::mesh(format!(
                    "nodes {} and {} are duplicates (same position {:?})",
                    a.min(b),
                    a.max(b),
                    nodes[a]
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sizes that overflow `usize` or exceed the limit are errors naming `cells` before any
    /// allocation (they used to panic with "capacity overflow" or abort the process).
    #[test]
    fn huge_boxes_are_refused_before_allocating() {
        for cells in [
            [1_000_000_000_000, 1_000_000_000_000, 1],
            [100_000, 100_000, 1000],
            [usize::MAX, 1, 1],
        ] {
            let err = Mesh::box_mesh([1.0, 0.1, 0.1], cells, ElementKind::Brick3843, [0.0; 3])
                .expect_err("a huge box must be refused");
            let msg = err.to_string();
            assert!(msg.contains("cells") && msg.contains("limit"), "{msg}");
        }
    }
}
