//! Ties between the parts of a model (docs/design.md §9): linear rows of the builder,
//! eliminated in preprocessing like every other linear condition.
//!
//! - [`Constraints::tie_parts`]: a material interface between conforming parts (coincident
//!   nodes on shared faces). The displacement and its derivatives along the interface are
//!   continuous there, its normal derivative is not (the strain jumps with the modulus): the
//!   default [`TieKind::Interface`] equates the positions and the gradients `r_X t` along the
//!   interface's tangent directions `t` at each shared node (every direction at a node where
//!   shared faces of different normals meet: there the tangents span space), and leaves
//!   `r_X n` free on each side. [`TieKind::Full`] equates every coordinate (wrong at a material
//!   interface: it forces one strain on both sides; tests/parts.rs measures by how much). Parts
//!   with positions only (tet4, hex8) tie positions.
//! - [`Constraints::equate_across`]: position, gradient or curvature continuity (Eqs. 9-13)
//!   between points of elements of two parts, per scalar component.
//! - [`Constraints::join_parts`]: a point joint at a material point (spherical: the positions;
//!   fixed: the positions and the three gradients).

use super::curvature::{curvature_row, gradient_row, position_row, QuantityRow};
use super::{difference_entries, At, ConstraintRow, Constraints, Quantity};
use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use crate::model::Model;
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// What a tie between two parts equates at their shared nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TieKind {
    /// Positions and the gradients along the interface (a material interface, the default).
    #[default]
    Interface,
    /// Every nodal coordinate (positions and all three gradients).
    Full,
    /// The normal components only (a fluid slipping on a wall that deforms): `n . r` and, on
    /// ANCF parts, `n . (r_X t)` along the face's tangents t equal on both sides, for the
    /// normal n of each shared face through the node; the tangential motion is free. The
    /// rigid-wall limit is the container's slip plane.
    Slip,
}

impl TieKind {
    /// The name a scene or Python uses (`interface`, `full`).
    pub fn name(self) -> &'static str {
        match self {
            TieKind::Interface => "interface",
            TieKind::Full => "full",
            TieKind::Slip => "slip",
        }
    }
    /// The kind of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "interface" => Some(TieKind::Interface),
            "full" => Some(TieKind::Full),
            "slip" => Some(TieKind::Slip),
            _ => None,
        }
    }
}

/// A point joint between two parts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointJoint {
    /// The positions equal (a ball joint).
    Spherical,
    /// The positions and the three gradients equal (a weld; ANCF parts only).
    Fixed,
}

/// What [`Constraints::tie_parts`] tied.
#[derive(Debug, Clone, PartialEq)]
pub struct Tie {
    /// The pairs `(node of part a, node of part b)` tied (part-local node numbers).
    pub nodes: Vec<(usize, usize)>,
    /// Number of scalar rows added.
    pub rows: usize,
}

/// The boundary faces of a mesh (faces of one element only) as their local-node lists.
fn boundary_faces(mesh: &Mesh) -> Vec<Vec<usize>> {
    let el = mesh.element();
    let mut count: BTreeMap<Vec<usize>, (usize, Vec<usize>)> = BTreeMap::new();
    for e in 0..mesh.n_elements() {
        let nodes = mesh.element_nodes(e);
        for f in el.faces() {
            let list: Vec<usize> = f.nodes.iter().map(|&k| nodes[k]).collect();
            let mut key = list.clone();
            key.sort_unstable();
            count.entry(key).or_insert((0, list)).0 += 1;
        }
    }
    count
        .into_values()
        .filter(|(n, _)| *n == 1)
        .map(|(_, l)| l)
        .collect()
}

/// The unit normal of a planar face through the points (the largest cross product of two
/// edges from the first point).
fn face_normal(p: &[Vector3<f64>]) -> Vector3<f64> {
    let mut best = Vector3::zeros();
    for i in 1..p.len() {
        for j in i + 1..p.len() {
            let c = (p[i] - p[0]).cross(&(p[j] - p[0]));
            if c.norm() > best.norm() {
                best = c;
            }
        }
    }
    best.normalize()
}

/// An orthonormal basis of the directions orthogonal to every normal in `normals` (two for
/// parallel normals, none when they span more than a line).
fn tangents(normals: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let n = normals[0];
    if normals.iter().any(|m| n.cross(m).norm() > 1e-6) {
        return Vec::new();
    }
    let helper = if n[0].abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let t1 = n.cross(&helper).normalize();
    vec![t1, n.cross(&t1)]
}

impl Constraints {
    fn check_part(model: &Model, p: usize, what: &str) -> Result<()> {
        if p >= model.n_parts() {
            return Err(AncfError::input(format!(
                "{what}: part {p} does not exist (the model has {} parts)",
                model.n_parts()
            )));
        }
        Ok(())
    }

    fn check_model(&self, model: &Model) -> Result<()> {
        if model.n_dofs() != self.n_full {
            return Err(AncfError::input(format!(
                "the constraints are for {} coordinates, the model has {}",
                self.n_full,
                model.n_dofs()
            )));
        }
        Ok(())
    }

    /// Tie parts `a` and `b` of `model` where they share faces: every boundary face of `a`
    /// whose nodes coincide (to `1e-9` of the parts' size) with nodes of `b` is shared, and
    /// each of its nodes is tied to its twin as `kind` says (module docs). An error when the
    /// parts share no face.
    pub fn tie_parts(&mut self, model: &Model, a: usize, b: usize, kind: TieKind) -> Result<Tie> {
        self.check_model(model)?;
        for p in [a, b] {
            Self::check_part(model, p, "tie")?;
        }
        if a == b {
            return Err(AncfError::input(format!("tie: part {a} tied to itself")));
        }
        let (ma, mb) = (model.part(a).mesh(), model.part(b).mesh());
        let (name_a, name_b) = (model.part(a).name(), model.part(b).name());
        let pos = |m: &Mesh, n: usize| Vector3::from(m.nodes()[n]);
        // the coincidence tolerance from the parts' extent
        let extent = ma
            .nodes()
            .iter()
            .chain(mb.nodes())
            .flat_map(|x| x.iter().map(|v| v.abs()))
            .fold(0.0f64, f64::max)
            .max(1.0);
        let tol = 1e-9 * extent;
        let key = |x: &Vector3<f64>| -> [i64; 3] {
            std::array::from_fn(|i| (x[i] / (4.0 * tol)).round() as i64)
        };
        let mut grid: BTreeMap<[i64; 3], Vec<usize>> = BTreeMap::new();
        for n in 0..mb.n_nodes() {
            grid.entry(key(&pos(mb, n))).or_default().push(n);
        }
        let twin = |x: &Vector3<f64>| -> Option<usize> {
            let k = key(x);
            for d in 0..27i64 {
                let c = [k[0] + d % 3 - 1, k[1] + (d / 3) % 3 - 1, k[2] + d / 9 - 1];
                if let Some(list) = grid.get(&c) {
                    if let Some(&n) = list.iter().find(|&&n| (pos(mb, n) - x).norm() <= tol) {
                        return Some(n);
                    }
                }
            }
            None
        };
        // b's boundary faces through each of its nodes: a face of a is shared when its twins
        // hold a boundary face of b or lie in one (a quad on two triangles, a triangle on a
        // quad), not merely when its nodes sit on b's nodes (a free surface level with the rim
        // of a tank's walls)
        let faces_b: Vec<Vec<usize>> = boundary_faces(mb)
            .into_iter()
            .map(|mut f| {
                f.sort_unstable();
                f
            })
            .collect();
        let mut through: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for (i, f) in faces_b.iter().enumerate() {
            for &n in f {
                through.entry(n).or_default().push(i);
            }
        }
        let on_face_of_b = |twins: &[usize]| {
            let has = |f: &[usize], n: &usize| f.binary_search(n).is_ok();
            twins
                .iter()
                .flat_map(|n| through.get(n).into_iter().flatten())
                .any(|&i| {
                    let f = &faces_b[i];
                    f.iter().all(|n| twins.contains(n)) || twins.iter().all(|n| has(f, n))
                })
        };
        // shared nodes with the normals of the shared faces through them
        let mut shared: BTreeMap<usize, (usize, Vec<Vector3<f64>>)> = BTreeMap::new();
        for face in boundary_faces(ma) {
            let pts: Vec<Vector3<f64>> = face.iter().map(|&n| pos(ma, n)).collect();
            let twins: Option<Vec<usize>> = pts.iter().map(&twin).collect();
            let Some(twins) = twins else { continue };
            if !on_face_of_b(&twins) {
                continue;
            }
            let nrm = face_normal(&pts);
            for (&na, nb) in face.iter().zip(twins) {
                shared.entry(na).or_insert((nb, Vec::new())).1.push(nrm);
            }
        }
        if shared.is_empty() {
            return Err(AncfError::input(format!(
                "tie: parts {name_a:?} and {name_b:?} share no face (no boundary face of \
                 {name_a:?} has all its nodes on nodes of {name_b:?})"
            )));
        }
        let gradients = ma.dofs_per_node() == 12 && mb.dofs_per_node() == 12;
        let (oa, ob) = (model.part_dofs(a).start, model.part_dofs(b).start);
        let (da, db) = (ma.dofs_per_node(), mb.dofs_per_node());
        let before = self.rows.len();
        let mut nodes = Vec::with_capacity(shared.len());
        for (&na, (nb, normals)) in &shared {
            let (ba, bb) = (oa + na * da, ob + nb * db);
            let label = format!("tie {name_a}/{name_b}, nodes {na}/{nb}");
            if kind == TieKind::Slip {
                self.slip_rows(&label, (ba, bb), normals, gradients);
                nodes.push((na, *nb));
                continue;
            }
            for i in 0..3 {
                self.rows.push(ConstraintRow {
                    name: format!("{label}: r[{}]", i + 1),
                    entries: vec![(ba + i, 1.0), (bb + i, -1.0)],
                    rhs: 0.0,
                    rhs_fn: None,
                });
            }
            if gradients {
                let dirs = match kind {
                    TieKind::Full | TieKind::Slip => Vec::new(),
                    TieKind::Interface => tangents(normals),
                };
                // no tangent plane (a crease, or the full tie): all three gradients
                let dirs = if dirs.is_empty() {
                    vec![Vector3::x(), Vector3::y(), Vector3::z()]
                } else {
                    dirs
                };
                for (k, t) in dirs.iter().enumerate() {
                    for i in 0..3 {
                        let mut entries = Vec::new();
                        for j in 0..3 {
                            if t[j].abs() > 1e-14 {
                                entries.push((ba + 3 + 3 * j + i, t[j]));
                                entries.push((bb + 3 + 3 * j + i, -t[j]));
                            }
                        }
                        entries.sort_unstable_by_key(|&(c, _)| c);
                        self.rows.push(ConstraintRow {
                            name: format!("{label}: (r_X t{})[{}]", k + 1, i + 1),
                            entries,
                            rhs: 0.0,
                            rhs_fn: None,
                        });
                    }
                }
            }
            nodes.push((na, *nb));
        }
        Ok(Tie {
            nodes,
            rows: self.rows.len() - before,
        })
    }

    /// The slip tie's rows at one shared node (coordinates from `ba` and `bb`): for each
    /// distinct normal n of the faces through it, `n . (r_a - r_b) = 0` and, with gradients,
    /// `n . ((r_a,X - r_b,X) t) = 0` along the face's two tangents t.
    fn slip_rows(
        &mut self,
        label: &str,
        (ba, bb): (usize, usize),
        normals: &[Vector3<f64>],
        gradients: bool,
    ) {
        let mut distinct: Vec<Vector3<f64>> = Vec::new();
        for n in normals {
            if distinct.iter().all(|m| m.cross(n).norm() > 1e-6) {
                distinct.push(*n);
            }
        }
        let mut push = |name: String, pairs: Vec<(usize, f64)>| {
            let mut entries: Vec<(usize, f64)> = Vec::with_capacity(2 * pairs.len());
            for (c, w) in pairs.into_iter().filter(|&(_, w)| w.abs() > 1e-14) {
                entries.push((ba + c, w));
                entries.push((bb + c, -w));
            }
            entries.sort_unstable_by_key(|&(c, _)| c);
            self.rows.push(ConstraintRow {
                name,
                entries,
                rhs: 0.0,
                rhs_fn: None,
            });
        };
        for (k, n) in distinct.iter().enumerate() {
            push(
                format!("{label}: n{} . r", k + 1),
                (0..3).map(|i| (i, n[i])).collect(),
            );
            if gradients {
                for (l, t) in tangents(std::slice::from_ref(n)).iter().enumerate() {
                    let pairs = (0..3)
                        .flat_map(|j| (0..3).map(move |i| (3 + 3 * j + i, n[i] * t[j])))
                        .collect();
                    push(format!("{label}: n{} . (r_X t{})", k + 1, l + 1), pairs);
                }
            }
        }
    }

    /// `q(part a, element ea at at_a) - q(part b, element eb at at_b) = 0` for the spatial
    /// components `axes`: continuity between elements of two parts (Eqs. 9-13). Returns the
    /// number of rows added.
    pub fn equate_across(
        &mut self,
        model: &Model,
        q: Quantity,
        (a, ea, at_a): (usize, usize, At),
        (b, eb, at_b): (usize, usize, At),
        axes: &[usize],
    ) -> Result<usize> {
        self.check_model(model)?;
        let side = |p: usize, e: usize, at: At| -> Result<(QuantityRow, &Mesh, usize)> {
            Self::check_part(model, p, "equate_across")?;
            let mesh = model.part(p).mesh();
            if q != Quantity::Position && mesh.dofs_per_node() != 12 {
                return Err(AncfError::input(format!(
                    "{} continuity needs nodal gradients; part {:?} ({}) has positions only",
                    q.label(),
                    model.part(p).name(),
                    mesh.kind().name()
                )));
            }
            mesh.check_element(e)?;
            let xi = match at {
                At::Node(n) => {
                    let k = mesh
                        .element_nodes(e)
                        .iter()
                        .position(|&m| m == n)
                        .ok_or_else(|| {
                            AncfError::input(format!("node {n} is not a node of element {e}"))
                        })?;
                    mesh.element().node_param(k)
                }
                At::Point(x) => mesh.locate_in(e, x)?,
            };
            let row = match q {
                Quantity::Position => position_row(mesh, e, xi)?,
                Quantity::Gradient(v) => gradient_row(mesh, e, xi, v)?,
                Quantity::Curvature(u, v) => curvature_row(mesh, e, xi, u, v)?,
            };
            Ok((row, mesh, model.part_dofs(p).start))
        };
        let (ra, ma, oa) = side(a, ea, at_a)?;
        let (rb, mb, ob) = side(b, eb, at_b)?;
        let mut added = 0;
        for &i in axes {
            if i > 2 {
                return Err(AncfError::input(format!("axis {i} is not 0, 1 or 2")));
            }
            let entries = difference_entries(
                ra.coef
                    .iter()
                    .enumerate()
                    .map(|(k, &c)| (oa + ma.dof(ea, k, i), c)),
                rb.coef
                    .iter()
                    .enumerate()
                    .map(|(k, &c)| (ob + mb.dof(eb, k, i), c)),
            );
            if entries.is_empty() {
                continue;
            }
            self.rows.push(ConstraintRow {
                name: format!(
                    "{}[{}] equal, part {:?} element {ea} at {at_a:?} / part {:?} element {eb} \
                     at {at_b:?}",
                    q.label(),
                    i + 1,
                    model.part(a).name(),
                    model.part(b).name()
                ),
                entries,
                rhs: 0.0,
                rhs_fn: None,
            });
            added += 1;
        }
        Ok(added)
    }

    /// A point joint between parts `a` and `b` at the reference point `x` (located in each
    /// part): the positions equal ([`PointJoint::Spherical`]), and the gradients too
    /// ([`PointJoint::Fixed`]). Returns the number of rows added.
    pub fn join_parts(
        &mut self,
        model: &Model,
        a: usize,
        b: usize,
        x: [f64; 3],
        joint: PointJoint,
    ) -> Result<usize> {
        for p in [a, b] {
            Self::check_part(model, p, "join_parts")?;
        }
        let (ea, _) = model.part(a).mesh().locate(x)?;
        let (eb, _) = model.part(b).mesh().locate(x)?;
        let (sa, sb) = ((a, ea, At::Point(x)), (b, eb, At::Point(x)));
        let mut n = self.equate_across(model, Quantity::Position, sa, sb, &[0, 1, 2])?;
        if joint == PointJoint::Fixed {
            for j in 0..3 {
                let q = Quantity::Gradient(Vector3::ith(j, 1.0));
                n += self.equate_across(model, q, sa, sb, &[0, 1, 2])?;
            }
        }
        Ok(n)
    }
}
