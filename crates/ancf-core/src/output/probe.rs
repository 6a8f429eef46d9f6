//! Probes: quantities reported along a run at points located once, before it starts.
//!
//! A probe is located on the reference configuration (element and parameters `xi` of a material
//! point, or a body and a point in its axes) and evaluated on full states: the mesh's
//! coordinates, then 12 natural coordinates per rigid body (`[r, u, v, w]`, see
//! [`crate::multibody`]). The values:
//! - position `r(xi)` and velocity `v(xi) = sum_a N_a(xi) e'_a` (3 values each);
//! - Green-Lagrange normal strains `E_ii = (C_ii - 1) / 2`, `C = F^T F` (3 values);
//! - the jump of the deformation gradient across two elements at a shared point, `F_a - F_b`
//!   row-major (9 values: zero where the curvature conditions hold the gradient continuous);
//!   the two elements are found from the point (and optionally a direction across the
//!   interface, from `a` into `b`) on the mesh at hand ([`interface_pair`]);
//! - a body point `r_b + sum_k s_k u_k` (3 values);
//! - the mass centre of the mesh, position and velocity (6 values), exact for the consistent
//!   mass: `x_c = (1/m) int rho r dV = w_d . e` with the row vector `w_d = M u_d / m`, `u_d` the
//!   unit translation along axis d (the position shape functions sum to one, so `S u_d = e_d`
//!   and `M u_d = int rho S^T e_d dV`, the generalized gravity of a unit field along d);
//!   `v_c = w_d . e'` likewise (Figs. 18-21 of the paper plot its X3 component);
//! - the volume ratio `J = det F` and the fluid pressure at a material point (2 values): the
//!   penalty's `p = -k (J - 1)`, or under `incompressibility = "mixed"` the law's projected
//!   pressure ([`crate::kernel_mixed::MixedPointPressure`]).

use crate::error::field;
use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use crate::model::Model;
use crate::scene::spec::{body_index, BodySpec, ProbeKind, ProbeSpec};

/// The world position of the point `s` (body axes) of a body with natural coordinates
/// `q = [r, u, v, w]` (12 values): `r + s_1 u + s_2 v + s_3 w`.
pub fn body_point(q: &[f64], s: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| q[i] + (0..3).map(|k| s[k] * q[3 + 3 * k + i]).sum::<f64>())
}

/// The elements whose reference bounding box (enlarged by a quarter of its diagonal, for
/// curved elements) holds `x`, and of those the ones that contain it, with its parameters.
fn elements_at(mesh: &Mesh, x: [f64; 3]) -> Vec<(usize, [f64; 3])> {
    let dpn = mesh.dofs_per_node();
    let reference = mesh.reference_state();
    (0..mesh.n_elements())
        .filter(|&e| {
            let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            for &n in mesh.element_nodes(e) {
                for d in 0..3 {
                    lo[d] = lo[d].min(reference[n * dpn + d]);
                    hi[d] = hi[d].max(reference[n * dpn + d]);
                }
            }
            let diag = (0..3).map(|d| (hi[d] - lo[d]).powi(2)).sum::<f64>().sqrt();
            (0..3).all(|d| x[d] >= lo[d] - 0.25 * diag && x[d] <= hi[d] + 0.25 * diag)
        })
        .filter_map(|e| mesh.locate_in(e, x).ok().map(|xi| (e, xi)))
        .collect()
}

/// The two elements of a gradient jump at the interface point `x`, with its parameters in each:
/// `elements = [a, b]` as given (both must hold `x`); else with a `direction` the element on its
/// negative side (`x - h d`) first (on an edge or corner where several elements meet on each
/// side, the lowest-numbered on the negative side and its neighbour across the interface); else the two elements holding `x`, lower index first (a point
/// on exactly one interface). Located on the mesh at hand, so the probe means the same on every
/// mesh of a ladder.
#[allow(clippy::type_complexity)]
pub fn interface_pair(
    mesh: &Mesh,
    x: [f64; 3],
    elements: Option<[usize; 2]>,
    direction: Option<[f64; 3]>,
) -> Result<((usize, [f64; 3]), (usize, [f64; 3]))> {
    if let Some([ea, eb]) = elements {
        let xa = mesh.locate_in(ea, x)?;
        let xb = mesh.locate_in(eb, x)?;
        return Ok(((ea, xa), (eb, xb)));
    }
    let found = elements_at(mesh, x);
    let list = || {
        found
            .iter()
            .map(|(e, _)| e.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Some(d) = direction {
        let n = d.iter().map(|c| c * c).sum::<f64>().sqrt();
        if !(n > 0.0 && n.is_finite()) {
            return Err(AncfError::Scene(format!(
                "direction: must be a nonzero finite vector, got {d:?}"
            )));
        }
        if found.len() < 2 {
            return Err(AncfError::Scene(format!(
                "point: {x:?} is on no interface (it lies in element(s) [{}])",
                list()
            )));
        }
        // a step of 1e-6 of the box: off the interface, well inside both neighbours
        let h = 1e-6 * mesh_scale(mesh) / n;
        let side = |sign: f64| -> Vec<usize> {
            let y: [f64; 3] = std::array::from_fn(|i| x[i] + sign * h * d[i]);
            found
                .iter()
                .filter(|(e, _)| mesh.locate_in(*e, y).is_ok())
                .map(|(e, _)| *e)
                .collect()
        };
        let (mut neg, mut pos) = (side(-1.0), side(1.0));
        if neg.len() > 1 && !pos.is_empty() {
            // the point lies on an edge (a corner) where several elements meet on each side of
            // the interface (point C of a 6^3 mesh): take the lowest on the negative side, and
            // its neighbour across, seen from a point moved slightly into it along the interface
            let a = neg[0];
            let c = element_centre(mesh, a);
            let dn: [f64; 3] = std::array::from_fn(|i| d[i] / n);
            let to_c: [f64; 3] = std::array::from_fn(|i| c[i] - x[i]);
            let along: f64 = (0..3).map(|i| to_c[i] * dn[i]).sum();
            let y: [f64; 3] =
                std::array::from_fn(|i| x[i] + 1e-4 * (to_c[i] - along * dn[i]) + h * d[i]);
            pos.retain(|&e| mesh.locate_in(e, y).is_ok());
            neg.truncate(1);
        }
        return match (&neg[..], &pos[..]) {
            ([a], [b]) if a != b => {
                let pick = |e: usize| found.iter().find(|f| f.0 == e).copied();
                match (pick(*a), pick(*b)) {
                    (Some(pa), Some(pb)) => Ok((pa, pb)),
                    _ => unreachable!("both sides are among the elements found"),
                }
            }
            _ => Err(AncfError::Scene(format!(
                "direction: {d:?} does not cross one interface at {x:?} (elements [{}] hold the point; the direction must point from one of them into another)",
                list()
            ))),
        };
    }
    match found[..] {
        [a, b] => Ok((a, b)),
        [] => Err(AncfError::Scene(format!(
            "point: {x:?} lies in no element of the mesh"
        ))),
        [(e, _)] => Err(AncfError::Scene(format!(
            "point: {x:?} is inside element {e}, not on an interface between two elements"
        ))),
        _ => Err(AncfError::Scene(format!(
            "point: {x:?} is shared by elements [{}] (an edge or a corner): give a `direction` across the interface meant, or `elements = [a, b]`",
            list()
        ))),
    }
}

/// The mean of an element's nodes (reference configuration).
fn element_centre(mesh: &Mesh, e: usize) -> [f64; 3] {
    let nodes = mesh.element_nodes(e);
    let k = nodes.len() as f64;
    std::array::from_fn(|i| nodes.iter().map(|&a| mesh.nodes()[a][i]).sum::<f64>() / k)
}

/// The largest edge of the mesh's reference bounding box.
fn mesh_scale(mesh: &Mesh) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in mesh.nodes() {
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    (0..3).map(|d| hi[d] - lo[d]).fold(0.0, f64::max)
}

/// A located probe.
#[derive(Debug, Clone, PartialEq)]
pub enum Probe {
    /// Position `r(xi)` of a material point (3 values, m).
    Position {
        /// Element holding the point.
        element: usize,
        /// Parameters of the point in that element.
        xi: [f64; 3],
    },
    /// Velocity `sum_a N_a(xi) e'_a` of a material point (3 values, m/s).
    Velocity {
        /// Element holding the point.
        element: usize,
        /// Parameters of the point in that element.
        xi: [f64; 3],
    },
    /// Green-Lagrange normal strains `E_ii = (C_ii - 1) / 2` at a material point (3 values).
    Strain {
        /// Element holding the point.
        element: usize,
        /// Parameters of the point in that element.
        xi: [f64; 3],
    },
    /// The jump `F_a - F_b` of the deformation gradient at one point seen from two elements
    /// (9 values, row-major).
    GradientJump {
        /// The element `a` and the point's parameters in it.
        a: (usize, [f64; 3]),
        /// The element `b` and the point's parameters in it.
        b: (usize, [f64; 3]),
    },
    /// Body `body` (index among the bodies), point `local` in its axes.
    Body {
        /// Index of the body among the system's bodies.
        body: usize,
        /// The point in the body's local axes (m).
        local: [f64; 3],
    },
    /// The mesh's mass centre: `w` holds the three row vectors `w_d = M u_d / m` one after the
    /// other (3 x n_dofs of the mesh).
    MassCentre {
        /// The three weight rows `w_1, w_2, w_3` (`3 * n_dofs` values).
        w: Vec<f64>,
    },
    /// J and the fluid pressure at a material point of a fluid with bulk modulus k: `p = -k (J -
    /// 1)` for the penalty, the projected pressure of the mixed form (`mixed`).
    Pressure {
        /// Element holding the point.
        element: usize,
        /// Parameters of the point in that element.
        xi: [f64; 3],
        /// The penalty bulk modulus k (Pa) of the fluid.
        bulk_modulus: f64,
        /// The mixed form's pressure interpolation at the point; `None` for the penalty form.
        mixed: Option<Box<crate::kernel_mixed::MixedPointPressure>>,
    },
}

impl Probe {
    /// A position probe at the reference point `x` (the first element holding it).
    pub fn at_point(mesh: &Mesh, x: [f64; 3]) -> Result<Self> {
        let (element, xi) = mesh.locate(x)?;
        Ok(Probe::Position { element, xi })
    }

    /// A position probe at the reference point `x` of `model`: in its one mesh, or in the
    /// first part holding the point, with that part's index (what [`Probe::evaluate_in_model`]
    /// takes).
    pub fn at_point_in_model(model: &Model, x: [f64; 3]) -> Result<(usize, Self)> {
        if model.n_parts() == 1 {
            return Ok((0, Self::at_point(model.mesh(), x)?));
        }
        let mut first = None;
        for p in 0..model.n_parts() {
            match Self::at_point(model.part(p).mesh(), x) {
                Ok(probe) => return Ok((p, probe)),
                Err(e) => {
                    first.get_or_insert(e);
                }
            }
        }
        Err(AncfError::input(format!(
            "the point {x:?} lies in no part ({})",
            first.map_or_else(String::new, |e| e.to_string())
        )))
    }

    /// The mass-centre probe of `model` (its consistent mass, see the module doc).
    pub fn mass_centre(model: &Model) -> Result<Self> {
        Self::mass_centre_of(model, None)
    }

    /// The mass-centre probe of part `part` of `model` (None: the whole model): the weights
    /// of the other parts' coordinates are zero.
    pub fn mass_centre_of(model: &Model, part: Option<usize>) -> Result<Self> {
        let n = model.n_dofs();
        let range = part.map_or(0..n, |p| model.part_dofs(p));
        let firsts = (0..model.n_nodes())
            .map(|a| model.node_coordinates(a).map(|r| r.start))
            .filter(|a| a.as_ref().map_or(true, |a| range.contains(a)))
            .collect::<Result<Vec<_>>>()?;
        let mut w = Vec::with_capacity(3 * n);
        for d in 0..3 {
            let mut g = [0.0; 3];
            g[d] = 1.0;
            let mut q = model.gravity_forces(g);
            for (i, x) in q.iter_mut().enumerate() {
                if !range.contains(&i) {
                    *x = 0.0;
                }
            }
            // the mass: the unit translation along d moves the nodes' position coordinates
            let m: f64 = firsts.iter().map(|&a| q[a + d]).sum();
            if !(m > 0.0 && m.is_finite()) {
                return Err(AncfError::input(format!(
                    "mass_centre probe: the mesh's mass is {m}, not positive"
                )));
            }
            w.extend(q.iter().map(|x| x / m));
        }
        Ok(Probe::MassCentre { w })
    }

    /// [`Probe::locate`] with the model at hand: also the kinds that need it (`mass_centre`
    /// reads the mass matrix; `pressure` the fluid's bulk modulus, `None` for a solid).
    pub fn locate_in_model(
        index: usize,
        spec: &ProbeSpec,
        model: &Model,
        bodies: &[BodySpec],
        bulk_modulus: Option<f64>,
    ) -> Result<Self> {
        Self::locate_in_part(index, spec, model, 0, bodies, bulk_modulus)
    }

    /// [`Probe::locate_in_model`] in part `part` of the model: the kinds at a point in that
    /// part's mesh (read by [`Probe::evaluate_in_model`] with the same part), the mass centre
    /// of that part when the spec names one (`part = "water"`), else of the whole model.
    pub fn locate_in_part(
        index: usize,
        spec: &ProbeSpec,
        model: &Model,
        part: usize,
        bodies: &[BodySpec],
        bulk_modulus: Option<f64>,
    ) -> Result<Self> {
        let pm = model.part(part);
        let name = format!("probe[{index}] ({})", spec.name);
        match spec.kind {
            ProbeKind::MassCentre => {
                if spec.point.is_some() || spec.elements.is_some() || spec.body.is_some() {
                    return Err(AncfError::Scene(format!(
                        "{name}: a mass_centre probe takes no point, elements or body"
                    )));
                }
                let of = spec.part.is_some().then_some(part);
                Probe::mass_centre_of(model, of).map_err(|e| field(&name, e))
            }
            ProbeKind::Pressure => {
                let k = bulk_modulus.ok_or_else(|| {
                    AncfError::Scene(format!(
                        "{name}.kind: a pressure probe needs a fluid (material.model = \"newtonian_fluid\")"
                    ))
                })?;
                let x = spec.point.ok_or_else(|| {
                    AncfError::Scene(format!("{name}.point: required for a \"pressure\" probe"))
                })?;
                let (element, xi) = pm
                    .mesh()
                    .locate(x)
                    .map_err(|e| field(&format!("{name}.point"), e))?;
                let mixed = pm
                    .mixed_point_pressure(element, xi)
                    .map_err(|e| field(&name, e))?
                    .map(Box::new);
                Ok(Probe::Pressure {
                    element,
                    xi,
                    bulk_modulus: k,
                    mixed,
                })
            }
            _ => Probe::locate(index, spec, pm.mesh(), bodies),
        }
    }

    /// Locate the probe `spec` (number `index` in the scene, for error messages) on `mesh`, with
    /// the scene's `bodies` for body probes. Errors name the probe: `probe[0] (B).point: ...`.
    /// The kinds that need the model (`mass_centre`, `pressure`) are located by
    /// [`Probe::locate_in_model`].
    pub fn locate(
        index: usize,
        spec: &ProbeSpec,
        mesh: &Mesh,
        bodies: &[BodySpec],
    ) -> Result<Self> {
        let name = format!("probe[{index}] ({})", spec.name);
        let point = || {
            spec.point.ok_or_else(|| {
                AncfError::Scene(format!(
                    "{name}.point: required for a {:?} probe",
                    spec.kind.name()
                ))
            })
        };
        let here = || {
            mesh.locate(point()?)
                .map_err(|e| field(&format!("{name}.point"), e))
        };
        Ok(match spec.kind {
            ProbeKind::Position => {
                let (element, xi) = here()?;
                Probe::Position { element, xi }
            }
            ProbeKind::Velocity => {
                let (element, xi) = here()?;
                Probe::Velocity { element, xi }
            }
            ProbeKind::Strain => {
                let (element, xi) = here()?;
                Probe::Strain { element, xi }
            }
            ProbeKind::GradientJump => {
                let (a, b) = interface_pair(mesh, point()?, spec.elements, spec.direction)
                    .map_err(|e| field(&name, e))?;
                Probe::GradientJump { a, b }
            }
            ProbeKind::Body => {
                let bname = spec.body.as_deref().ok_or_else(|| {
                    AncfError::Scene(format!("{name}.body: required for a body probe"))
                })?;
                let body =
                    body_index(bodies, bname).map_err(|e| field(&format!("{name}.body"), e))?;
                let local = match spec.point {
                    Some(x) => bodies[body].to_local(x),
                    None => [0.0; 3],
                };
                Probe::Body { body, local }
            }
            ProbeKind::MassCentre | ProbeKind::Pressure => {
                return Err(AncfError::Scene(format!(
                    "{name}.kind: a {:?} probe is located on the model (Probe::locate_in_model)",
                    spec.kind.name()
                )))
            }
        })
    }

    /// The kind of probe.
    pub fn kind(&self) -> ProbeKind {
        match self {
            Probe::Position { .. } => ProbeKind::Position,
            Probe::Velocity { .. } => ProbeKind::Velocity,
            Probe::Strain { .. } => ProbeKind::Strain,
            Probe::GradientJump { .. } => ProbeKind::GradientJump,
            Probe::Body { .. } => ProbeKind::Body,
            Probe::MassCentre { .. } => ProbeKind::MassCentre,
            Probe::Pressure { .. } => ProbeKind::Pressure,
        }
    }

    /// Output column names for a probe called `name` (`A_x`, `B_dF11`, `C_E22`, ...).
    pub fn columns(&self, name: &str) -> Vec<String> {
        self.kind().columns(name)
    }

    /// How many values [`Probe::evaluate`] appends.
    pub fn n_values(&self) -> usize {
        match self {
            Probe::GradientJump { .. } => 9,
            Probe::MassCentre { .. } => 6,
            Probe::Pressure { .. } => 2,
            _ => 3,
        }
    }

    /// [`Probe::evaluate`] for a probe located in part `part` of `model`
    /// ([`Probe::locate_in_part`]): `e` and `ev` hold the model's coordinates, then 12 per body.
    pub fn evaluate_in_model(
        &self,
        model: &Model,
        part: usize,
        e: &[f64],
        ev: &[f64],
        out: &mut Vec<f64>,
    ) -> Result<()> {
        if model.n_parts() == 1 {
            return self.evaluate(model.mesh(), e, ev, out);
        }
        let n = model.n_dofs();
        let short = |s: &[f64], what: &str| {
            AncfError::input(format!(
                "probe: the {what} has {} values, the model alone has {n}",
                s.len()
            ))
        };
        match *self {
            Probe::Body { body, local } => {
                let o = n + 12 * body;
                let b = e.get(o..o + 12).ok_or_else(|| {
                    AncfError::input(format!(
                        "probe: the state has no body {body} ({} values, {n} for the model)",
                        e.len()
                    ))
                })?;
                out.extend_from_slice(&body_point(b, local));
            }
            Probe::MassCentre { ref w } => {
                let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
                for (s, what) in [(e, "state"), (ev, "velocity")] {
                    let s = s.get(..n).ok_or_else(|| short(s, what))?;
                    out.extend(w.chunks(n).map(|wd| dot(wd, s)));
                }
            }
            _ => {
                let r = model.part_dofs(part);
                let ep = e.get(r.clone()).ok_or_else(|| short(e, "state"))?;
                let vp = ev.get(r).unwrap_or(&[]);
                self.evaluate(model.part(part).mesh(), ep, vp, out)?;
            }
        }
        Ok(())
    }

    /// Append the probe's values at the full state `e` with velocities `ev` (mesh coordinates,
    /// then 12 per body; `ev` is read by velocity probes only) to `out`.
    pub fn evaluate(&self, mesh: &Mesh, e: &[f64], ev: &[f64], out: &mut Vec<f64>) -> Result<()> {
        let nm = mesh.n_dofs();
        let mesh_part = |s: &[f64], what: &str| -> Result<usize> {
            if s.len() < nm {
                return Err(AncfError::input(format!(
                    "probe: the {what} has {} values, the mesh alone has {nm}",
                    s.len()
                )));
            }
            Ok(nm)
        };
        match *self {
            Probe::Position { element, xi } => {
                let n = mesh_part(e, "state")?;
                let (r, _) = mesh.evaluate(element, xi, &e[..n])?;
                out.extend_from_slice(r.as_slice());
            }
            Probe::Velocity { element, xi } => {
                mesh.check_element(element)?;
                let n = mesh_part(ev, "velocity")?;
                let sh = mesh.effective_shape(element, xi, false);
                out.extend_from_slice(mesh.interpolate(element, &sh, &ev[..n]).as_slice());
            }
            Probe::Strain { element, xi } => {
                let n = mesh_part(e, "state")?;
                let (_, f) = mesh.evaluate(element, xi, &e[..n])?;
                let c = f.transpose() * f;
                out.extend((0..3).map(|i| 0.5 * (c[(i, i)] - 1.0)));
            }
            Probe::GradientJump { a, b } => {
                let n = mesh_part(e, "state")?;
                let (_, fa) = mesh.evaluate(a.0, a.1, &e[..n])?;
                let (_, fb) = mesh.evaluate(b.0, b.1, &e[..n])?;
                let d = fa - fb;
                out.extend((0..3).flat_map(|i| (0..3).map(move |j| d[(i, j)])));
            }
            Probe::Body { body, local: s } => {
                let o = nm + 12 * body;
                if e.len() < o + 12 {
                    return Err(AncfError::input(format!(
                        "probe: the state has no body {body} ({} values, {nm} for the mesh)",
                        e.len()
                    )));
                }
                out.extend_from_slice(&body_point(&e[o..o + 12], s));
            }
            Probe::MassCentre { ref w } => {
                let n = mesh_part(e, "state")?;
                mesh_part(ev, "velocity")?;
                let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
                for s in [e, ev] {
                    out.extend(w.chunks(n).map(|wd| dot(wd, &s[..n])));
                }
            }
            Probe::Pressure {
                element,
                xi,
                bulk_modulus,
                ref mixed,
            } => {
                let n = mesh_part(e, "state")?;
                let (_, f) = mesh.evaluate(element, xi, &e[..n])?;
                let j = f.determinant();
                let p = match mixed {
                    Some(mp) => mp.pressure(mesh, element, &e[..n], j)?,
                    None => -bulk_modulus * (j - 1.0),
                };
                out.extend_from_slice(&[j, p]);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ElementKind;
    use std::sync::Arc;

    /// Under the homogeneous stretch `x = diag(l) X + t` (exact for every element kind: the
    /// interpolation holds linear fields), a probe reads `r = diag(l) X + t`, the strains
    /// `(l_i^2 - 1) / 2`, a zero gradient jump, and with the nodal velocity field of a
    /// translation `u` the velocity `u`; a body probe reads `r_b + sum_k s_k u_k`.
    #[test]
    fn probes_read_a_homogeneous_stretch_exactly() {
        let mesh =
            Mesh::box_mesh([2.0, 1.0, 1.0], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap();
        let (l, t, u) = ([1.1, 0.9, 1.2], [0.3, -0.2, 0.1], [1.0, 2.0, -3.0]);
        let mut e = mesh.reference_state().to_vec();
        let mut v = vec![0.0; e.len()];
        for node in e.chunks_mut(12).zip(v.chunks_mut(12)) {
            let (x, dx) = node;
            for i in 0..3 {
                x[i] = l[i] * x[i] + t[i];
                x[3 * (i + 1) + i] = l[i];
                dx[i] = u[i];
            }
        }
        // one body after the mesh: origin (1, 2, 3), axes 2 I
        e.extend([1.0, 2.0, 3.0, 2.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 2.0]);
        v.extend([0.0; 12]);
        let x = [1.0, 0.5, 0.25]; // on the face shared by the two elements
        let read = |p: &Probe| {
            let mut out = Vec::new();
            p.evaluate(&mesh, &e, &v, &mut out).unwrap();
            assert_eq!(out.len(), p.n_values());
            out
        };
        let Probe::Position { element, xi } = Probe::at_point(&mesh, x).unwrap() else {
            panic!("at_point gives a position probe")
        };
        let r = read(&Probe::Position { element, xi });
        let s = read(&Probe::Strain { element, xi });
        let w = read(&Probe::Velocity { element, xi });
        for i in 0..3 {
            assert!((r[i] - (l[i] * x[i] + t[i])).abs() < 1e-13, "{r:?}");
            assert!((s[i] - 0.5 * (l[i] * l[i] - 1.0)).abs() < 1e-13, "{s:?}");
            assert!((w[i] - u[i]).abs() < 1e-13, "{w:?}");
        }
        let a = (0, mesh.locate_in(0, x).unwrap());
        let b = (1, mesh.locate_in(1, x).unwrap());
        let jump = read(&Probe::GradientJump { a, b });
        assert!(jump.iter().all(|d| d.abs() < 1e-13), "{jump:?}");
        let body = read(&Probe::Body {
            body: 0,
            local: [0.5, 0.0, -1.0],
        });
        assert_eq!(body, vec![2.0, 2.0, 1.0]);
        assert_eq!(
            Probe::GradientJump { a, b }.columns("B")[..2],
            ["B_dF11", "B_dF12"]
        );
        // a body the state does not hold is an error, not a panic
        let mut out = Vec::new();
        let far = Probe::Body {
            body: 1,
            local: [0.0; 3],
        };
        assert!(far.evaluate(&mesh, &e, &v, &mut out).is_err());
    }

    /// On 6^3 bricks the paper's point C = (0.5, 0.25, 0.5) lies on an edge (X1 = 0.5 and
    /// X3 = 0.5 are interfaces): with the direction X1 the pair is the lowest element on the
    /// negative side and its neighbour across X1 = 0.5 (centres one cell apart along X1 only).
    /// The mass centre of the reference cube is its centre, of a translated state the centre
    /// translated, exactly.
    #[test]
    fn edge_points_and_the_mass_centre() {
        let mesh = Mesh::box_mesh([1.0; 3], [6, 6, 6], ElementKind::Brick3843, [0.0; 3]).unwrap();
        let x = [0.5, 0.25, 0.5];
        assert!(interface_pair(&mesh, x, None, None).is_err());
        let (a, b) = interface_pair(&mesh, x, None, Some([1.0, 0.0, 0.0])).unwrap();
        let (ca, cb) = (element_centre(&mesh, a.0), element_centre(&mesh, b.0));
        assert!((cb[0] - ca[0] - 1.0 / 6.0).abs() < 1e-12, "{ca:?} {cb:?}");
        assert!((cb[1] - ca[1]).abs() < 1e-12 && (cb[2] - ca[2]).abs() < 1e-12);
        let mesh = Arc::new(
            Mesh::box_mesh([1.0, 2.0, 0.5], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap(),
        );
        let law = Arc::new(crate::NewtonianFluid::new(1000.0, 1e-3, 1e6, 0.0).unwrap());
        let model = Model::new(mesh.clone(), law).unwrap();
        let p = Probe::mass_centre(&model).unwrap();
        let mut e = mesh.reference_state().to_vec();
        let mut v = vec![0.0; e.len()];
        for n in 0..mesh.n_nodes() {
            e[n * 12 + 2] += 0.3;
            v[n * 12] = 2.0;
        }
        let mut out = Vec::new();
        p.evaluate(&mesh, &e, &v, &mut out).unwrap();
        let want = [0.5, 1.0, 0.55, 2.0, 0.0, 0.0];
        for (o, w) in out.iter().zip(want) {
            assert!((o - w).abs() < 1e-14, "{out:?}");
        }
    }
}
