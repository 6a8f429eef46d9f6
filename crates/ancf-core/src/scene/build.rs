//! The one path from a scene spec to what a run needs: the model, the mesh's constraints (the
//! supports ALWAYS as constraint rows, eliminated with every other linear condition, docs/design.md §4),
//! the rigid bodies and their joints (the augmented system, Eq. 17), the reduction
//! `e = B q + e_p(t)`, the initial state and velocity, the located probes and the solver
//! options. The CLI and the Python bindings run scenes through [`super::Scene`], which calls
//! only this; every error names the scene field it comes from.

use super::spec::{
    body_index, DynamicSpec, InertiaSpec, IntegratorKind, JointKind, JointSpec, PartView, Scene,
};
use crate::constraint::{ConstraintRow, Constraints, Rotation, TimeFunction};
use crate::dynamics::DynamicOptions;

use crate::error::{AncfError, Result};
use crate::loads::nodes_on_plane;
use crate::mesh::Mesh;
use crate::model::Model;
use crate::multibody::{Driver, MultibodySystem, RigidBody};
use crate::output::probe::Probe;
use crate::reduce::Reduction;
use crate::statics::{StaticOptions, StaticProblem};
use nalgebra::{Matrix3, Vector3};
use std::sync::Arc;

mod materials;
mod parts;
/// The scene's material law (with the hex8 fluid's defaults), checked: needs no mesh, so
/// [`super::validate`] calls it when the scene is parsed.
pub(crate) use materials::material as material_law;
pub use materials::HEX8_HOURGLASS;
pub(crate) use parts::ties;
use parts::{
    carried_walls, clamp_slots, clamped_nodes, container_part, curvature_conditions,
    fix_model_nodes, loads, located_probes, model, on_parts,
};

/// Relative rank tolerance of the elimination (as [`Constraints::reduce`]).
const RANK_TOL: f64 = 1e-10;

// (`field` lives in error.rs, so output/probe.rs can use it without importing this module:
// the two formed an import circle, issue 19)
pub(crate) use crate::error::field;

/// The model and the loads: what static and dynamic runs share.
pub struct Parts {
    /// The flexible model (mesh, material, quadrature, geometry cache).
    pub model: Arc<Model>,
    /// The loads; `fixed_dofs` is empty: the supports are rows of `constraints`.
    pub problem: StaticProblem,
    /// The supports (all coordinates of the clamped nodes at their reference values).
    pub constraints: Constraints,
    /// The clamped nodes, ascending.
    pub clamped: Vec<usize>,
    /// The container's walls (empty without a `[container]`).
    pub walls: Vec<Wall>,
    /// The `[static]` settings (load steps, iterations, tolerance).
    pub static_options: StaticOptions,
}

/// Everything a dynamic run needs (`'m`: the model the bodies' system refers to).
pub struct DynamicRun<'m> {
    /// The rigid bodies and joints; None without bodies (the mesh alone).
    pub system: Option<MultibodySystem<'m>>,
    /// The elimination of every linear constraint row, `e = B q + e_p(t)`.
    pub reduction: Reduction,
    /// Initial state and velocity: the mesh's coordinates, then 12 per body.
    pub e0: Vec<f64>,
    /// The initial velocities, laid out like `e0`.
    pub v0: Vec<f64>,
    /// The `[[probe]]`s, located on the reference configuration, in the order of their columns.
    pub probes: Vec<Probe>,
    /// The part each probe is located in (0 for a scene of one mesh).
    pub probe_parts: Vec<usize>,
    /// The `[dynamics]` settings (step, end time, Newton, loads, linear solver).
    pub options: DynamicOptions,
    /// Implicit generalized-alpha or explicit central differences.
    pub integrator: IntegratorKind,
    /// A row (probes, energies) every `output_every` accepted steps (at least 1).
    pub output_every: usize,
}

/// The scene's mesh (cheap: no model, geometry cache or sparsity pattern); a scene of
/// several parts: the first part's (see [`part_meshes`]).
pub fn mesh(s: &Scene) -> Result<Mesh> {
    Ok(part_meshes(s)?.swap_remove(0))
}

/// The parts' meshes, in the parts' order (one for a `[mesh]` scene).
pub fn part_meshes(s: &Scene) -> Result<Vec<Mesh>> {
    // a scene changed after parsing (the sweep's dt and cells, Python's edits) is checked again
    super::validate::validate(s)?;
    s.part_views()?.iter().map(part_mesh).collect()
}

fn part_mesh(v: &PartView<'_>) -> Result<Mesh> {
    let m = v.mesh;
    let built = match &m.grid {
        None if m.voids.is_empty() => {
            Mesh::box_mesh_tets(m.size, m.cells, m.element, m.origin, m.tets_per_cell)
        }
        None => {
            let lines = Mesh::uniform_lines(m.size, m.cells, m.origin);
            let l = [&lines[0][..], &lines[1][..], &lines[2][..]];
            Mesh::grid_mesh(l, m.element, m.tets_per_cell, &m.void_boxes())
        }
        Some(g) => Mesh::grid_mesh(
            [&g[0], &g[1], &g[2]],
            m.element,
            m.tets_per_cell,
            &m.void_boxes(),
        ),
    };
    built.map_err(|e| field(&format!("{}mesh", v.prefix), e))
}

/// One wall of the container: the plane `X[axis] = position + x_c[axis](t)`.
#[derive(Debug, Clone)]
pub struct Wall {
    /// "x-", "x+", "y-", "y+", "bottom" or "lid".
    pub name: String,
    /// The normal axis of the wall (0, 1, 2 for x, y, z).
    pub axis: usize,
    /// Outward normal sign of the wall (from the fluid into the wall): -1 or +1.
    pub outward: f64,
    /// The nodes on the wall (ascending), numbered in the container's part.
    pub nodes: Vec<usize>,
    /// The container's part (0 for a scene of one mesh).
    pub part: usize,
}

/// The container's walls as moving slip planes (Eq.: `n . r = offset0 + x_c(t) . n`, with
/// `n` the axis' unit vector, and the normal components of the in-plane gradients zero, see
/// [`Constraints::slip_plane`]). A node on two walls (an edge of the tank) gets both.
fn container_walls(
    c: &super::spec::ContainerSpec,
    (ms, part): (&super::spec::MeshSpec, usize),
    mesh: &Mesh,
    constraints: &mut Constraints,
) -> Result<Vec<Wall>> {
    let origin = c.origin.unwrap_or(ms.origin);
    let motion = c.motion.functions();
    let mut out: Vec<Wall> = Vec::new();
    for (i, name) in c.walls.iter().enumerate() {
        let (axis, outward, upper) = match name.as_str() {
            "x-" => (0, -1.0, false),
            "x+" => (0, 1.0, true),
            "y-" => (1, -1.0, false),
            "y+" => (1, 1.0, true),
            "bottom" => (2, -1.0, false),
            "lid" => (2, 1.0, true),
            other => {
                return Err(AncfError::Scene(format!(
                    "container.walls[{i}]: unknown wall {other:?}; known: \"x-\", \"x+\", \
                     \"y-\", \"y+\", \"bottom\", \"lid\""
                )))
            }
        };
        if out.iter().any(|w| &w.name == name) {
            return Err(AncfError::Scene(format!(
                "container.walls[{i}]: wall {name:?} given twice"
            )));
        }
        let position = origin[axis] + if upper { c.size[axis] } else { 0.0 };
        // a wall no node touches holds nothing (a tank larger than the fluid)
        let nodes = nodes_on_plane(mesh, axis, position).unwrap_or_default();
        let mut normal = [0.0; 3];
        normal[axis] = 1.0;
        constraints
            .slip_plane(&nodes, normal, shifted(&motion[axis], position))
            .map_err(|e| field(&format!("container.walls[{i}]"), e))?;
        out.push(Wall {
            name: name.clone(),
            axis,
            outward,
            nodes,
            part,
        });
    }
    Ok(out)
}

/// `f(t) + c`.
pub(super) fn shifted(f: &TimeFunction, c: f64) -> TimeFunction {
    match f.clone() {
        TimeFunction::Constant(v) => TimeFunction::Constant(v + c),
        TimeFunction::Harmonic {
            offset,
            amplitude,
            omega,
            phase,
        } => TimeFunction::Harmonic {
            offset: offset + c,
            amplitude,
            omega,
            phase,
        },
        TimeFunction::Polynomial(mut p) => {
            if p.is_empty() {
                p.push(0.0);
            }
            p[0] += c;
            TimeFunction::Polynomial(p)
        }
        TimeFunction::Table { t, v } => TimeFunction::Table {
            t,
            v: v.into_iter().map(|x| x + c).collect(),
        },
    }
}

/// The model, loads, supports and static settings (checked).
pub fn parts(s: &Scene) -> Result<Parts> {
    let model = model(s)?;
    let clamped = clamped_nodes(s, &model)?;
    let mut constraints = Constraints::for_model(&model, 0);
    if s.clamp
        .iter()
        .any(|c| c.free_normal_gradient || c.motion.is_some())
    {
        clamp_slots(s, &model, &mut constraints)?;
    } else {
        fix_model_nodes(&model, &mut constraints, &clamped).map_err(|e| field("clamp", e))?;
    }
    ties(s, &model, &mut constraints)?;
    let walls = match &s.container {
        Some(c) => {
            let p = container_part(s, &model);
            let views = s.part_views()?;
            let mut cw = Constraints::for_model(&model, p);
            let w = container_walls(c, (views[p].mesh, p), model.part(p).mesh(), &mut cw)?;
            // a container carried by a body: its walls are bilinear rows of the system
            // (`carried_walls`), not linear slip planes
            if c.body.is_none() {
                constraints.absorb(cw)?;
            }
            w
        }
        None => Vec::new(),
    };
    let problem = loads(s, &model)?;
    for (i, p) in s.output.probes.iter().enumerate() {
        on_parts(&model, |m| m.locate(*p)).map_err(|e| field(&format!("output.probes[{i}]"), e))?;
    }
    let static_options = StaticOptions {
        load_steps: s.statics.load_steps,
        max_iterations: s.statics.max_iterations,
        tolerance: s.statics.tolerance,
        initial: None,
        cancel: None,
    };
    Ok(Parts {
        model: Arc::new(model),
        problem,
        constraints,
        clamped,
        walls,
        static_options,
    })
}

/// The `[dynamics]` section, checked.
pub fn dynamics(s: &Scene) -> Result<&DynamicSpec> {
    let dy = s
        .dynamics
        .as_ref()
        .ok_or_else(|| AncfError::Scene("the scene has no [dynamics] section".into()))?;
    // the ranges (the rules of DynamicOptions::validate) and the fields the integrator does
    // not take, for a scene changed after parsing
    super::validate::validate(s)?;
    Ok(dy)
}

/// The mesh's rheonomic conditions of the scene (the `[driver]`'s prescribed joints, the
/// curvature conditions) added to `c`; returns the mesh's initial velocity.
fn mesh_conditions(s: &Scene, model: &Model, c: &mut Constraints) -> Result<Vec<f64>> {
    if model.n_parts() > 1 {
        if s.driver.is_some() {
            return Err(AncfError::Scene(
                "driver: is for a scene of one [mesh]; drive a [[body]] on a revolute joint \
                 and join it to the parts"
                    .into(),
            ));
        }
        curvature_conditions(s, model, c)?;
        return Ok(vec![0.0; model.n_dofs()]);
    }
    let mesh = c.mesh().clone();
    let mut v0 = vec![0.0; mesh.n_dofs()];
    if let Some(d) = &s.driver {
        let rot = Rotation {
            axis: d.axis,
            point: d.point,
            rate: d.rate,
        };
        for (k, j) in d.joints.iter().enumerate() {
            c.rotate_point(*j, &rot)
                .map_err(|e| field(&format!("driver.joints[{k}]"), e))?;
        }
        if d.initial_rotation {
            v0 = rot.rigid_velocity(&mesh).map_err(|e| field("driver", e))?;
        }
    }
    curvature_conditions(s, model, c)?;
    Ok(v0)
}

/// The constraints of a static run: the supports and walls of `parts`, and the curvature
/// conditions when `[constraints] curvature_on_interfaces` asks for them (a static run takes
/// no `[driver]`, see [`super::validate`]).
pub fn static_constraints(s: &Scene, parts: &Parts) -> Result<Constraints> {
    let mut c = parts.constraints.clone();
    curvature_conditions(s, &parts.model, &mut c)?;
    Ok(c)
}

/// Build a dynamic run on `parts` (from [`parts`]).
pub fn dynamic_run<'m>(s: &Scene, parts: &'m Parts) -> Result<DynamicRun<'m>> {
    let dy = dynamics(s)?;
    let model = &parts.model;
    if !dy.symmetric_iteration_matrix && model.has_symmetric_tangent() {
        return Err(AncfError::Scene(
            "dynamics.symmetric_iteration_matrix = false is not used: this model's iteration \
             matrix is symmetric (the setting is for a fluid's)"
                .into(),
        ));
    }
    let mut c = parts.constraints.clone();
    let mut v0 = mesh_conditions(s, model, &mut c)?;
    if let Some(ct) = &s.container {
        // the fluid starts at rest relative to the tank: every node of its part moves with
        // x_c'(0)
        // (a container carried by a driven body: the body's motion)
        let carrier = ct
            .body
            .as_ref()
            .and_then(|n| s.body.iter().find(|b| &b.name == n));
        let motion = carrier
            .and_then(|b| b.motion.as_ref())
            .unwrap_or(&ct.motion);
        let vc = motion.functions().map(|f| f.eval(0.0)[1]);
        add_part_velocity(&mut v0, model, container_part(s, model), vc);
    }
    if let Some(m) = s.clamp.iter().find_map(|c| c.motion.as_ref()) {
        // the model starts at rest relative to its (first) moving clamp, as a container's
        // fluid does: every node of the other parts moves with d'(0) (a harmonic shake would
        // otherwise start with a velocity jump at the clamp)
        let vc = m.functions().map(|f| f.eval(0.0)[1]);
        let skip = s.container.as_ref().map(|_| container_part(s, model));
        for p in (0..model.n_parts()).filter(|&p| Some(p) != skip) {
            add_part_velocity(&mut v0, model, p, vc);
        }
    }
    let bodies = bodies(s, model, &parts.walls)?;
    let (system, reduction, e0) = match bodies {
        None => (None, c.reduce()?, model.reference_state().to_vec()),
        Some((sys, rows, vb)) => {
            let mut all = c.rows().to_vec();
            all.extend(rows);
            let red = Reduction::new(sys.n_full(), &all, RANK_TOL)?;
            if let Some(k) = s.body.iter().position(|b| b.carries_mesh) {
                let (vc, w) = body_motion(s, k)?;
                let at = s.body[k].position;
                v0 = (0..model.n_parts())
                    .flat_map(|p| {
                        crate::constraint::rigid_motion_velocity(model.part(p).mesh(), vc, at, w)
                    })
                    .collect();
            }
            let n_mesh = v0.len();
            v0.extend_from_slice(&vb);
            given_body_velocities_kept(s, &red, &v0, n_mesh)?;
            let e0 = sys.initial_state();
            (Some(sys), red, e0)
        }
    };
    let (probes, probe_parts) = located_probes(s, model)?;
    // the nodal forces too (loads.nodal was left out of dynamic runs: found by
    // tests/scene_fields.rs)
    let mut forces = parts.problem.forces.clone();
    if !parts.problem.nodal_forces.is_empty() {
        let f = forces.get_or_insert_with(|| vec![0.0; model.n_dofs()]);
        for (node, force) in &parts.problem.nodal_forces {
            let d = model.node_coordinates(*node)?.start;
            for (a, x) in force.iter().enumerate() {
                f[d + a] += x;
            }
        }
    }
    let options = DynamicOptions {
        dt: dy.dt,
        t_end: dy.t_end,
        rho_inf: dy.rho_inf,
        gravity: parts.problem.gravity,
        forces,
        tolerance: dy.tolerance,
        max_iterations: dy.max_iterations,
        linear_solver: dy.linear_solver,
        symmetric_iteration_matrix: dy.symmetric_iteration_matrix,
        force_scale: s.loads.scale.as_ref().map(|d| d.to_function()),
        ..Default::default()
    };
    Ok(DynamicRun {
        system,
        reduction,
        e0,
        v0,
        probes,
        probe_parts,
        options,
        integrator: dy.integrator,
        output_every: dy.output_every,
    })
}

/// Every node of part `p` moves with the velocity `v` (a rigid translation, added to the full
/// initial velocity `v0`).
fn add_part_velocity(v0: &mut [f64], model: &Model, p: usize, v: [f64; 3]) {
    let moved =
        crate::constraint::rigid_motion_velocity(model.part(p).mesh(), v, [0.0; 3], [0.0; 3]);
    for (x, y) in v0[model.part_dofs(p)].iter_mut().zip(moved) {
        *x += y;
    }
}

/// Initial velocity of the centre of mass and angular velocity of body b: given, or the
/// rotation at phi'(0) about the axis of its driven revolute joint, or zero.
pub(crate) fn body_motion(s: &Scene, b: usize) -> Result<([f64; 3], [f64; 3])> {
    let spec = &s.body[b];
    let mut v = spec.velocity;
    if let Some(m) = &spec.motion {
        // a driven body starts with its prescribed velocity d'(0)
        v.get_or_insert(m.functions().map(|f| f.eval(0.0)[1]));
    }
    let mut w = spec.angular_velocity;
    for j in &s.joint {
        if let (Some(d), Some(axis), Some(x)) = (&j.drive, j.axis, j.point) {
            let a = Vector3::from(axis);
            if body_index(&s.body, &j.body)? == b && a.norm() > 0.0 {
                let om = a.normalize() * d.to_function().eval(0.0)[1];
                let om = Vector3::from(*w.get_or_insert(om.into()));
                let r = Vector3::from(spec.position) - Vector3::from(x);
                v.get_or_insert(om.cross(&r).into());
            }
        }
    }
    Ok((v.unwrap_or([0.0; 3]), w.unwrap_or([0.0; 3])))
}

/// Refuses a body's `velocity` / `angular_velocity` that the joints' linear rows do not allow:
/// the reduction keeps the independent coordinates of the initial velocity only and rebuilds
/// the dependent ones, so a body pinned to the ground by a revolute joint would start with the
/// velocity its angular velocity implies, whatever `velocity` says (found by
/// tests/scene_fields.rs). `n_mesh`: the mesh's coordinates before the bodies' 12 each.
fn given_body_velocities_kept(s: &Scene, red: &Reduction, v0: &[f64], n_mesh: usize) -> Result<()> {
    let kept = red.expand_velocity(&red.project(v0), 0.0);
    for (k, b) in s.body.iter().enumerate() {
        let o = n_mesh + 12 * k;
        let fields = [
            ("velocity", b.velocity.is_some(), o..o + 3),
            (
                "angular_velocity",
                b.angular_velocity.is_some(),
                o + 3..o + 12,
            ),
        ];
        for (f, given, range) in fields {
            let scale = 1.0
                + v0[range.clone()]
                    .iter()
                    .fold(0.0_f64, |m, x| m.max(x.abs()));
            let off = range
                .clone()
                .map(|i| (kept[i] - v0[i]).abs())
                .fold(0.0_f64, f64::max);
            if given && off > 1e-9 * scale {
                let start: Vec<String> = kept[o..o + 3].iter().map(|x| format!("{x:.6}")).collect();
                return Err(AncfError::Scene(format!(
                    "body[{k}] ({}).{f}: the joints do not allow this initial motion (it is off \
                     by {off:.3e} in the body's velocity coordinates); the motion they allow \
                     from it starts with the centre's velocity [{}]: give a velocity the joints \
                     allow, or leave it out",
                    b.name,
                    start.join(", ")
                )));
            }
        }
    }
    Ok(())
}

/// The rigid bodies of the scene, checked (names, size, inertia, orientation, mass).
fn rigid_bodies(s: &Scene) -> Result<Vec<RigidBody>> {
    let mut out = Vec::new();
    for (k, b) in s.body.iter().enumerate() {
        let name = format!("body[{k}] ({})", b.name);
        let fail = |f: &str, m: &str| Err(AncfError::Scene(format!("{name}.{f}: {m}")));
        if b.name == "ground" || b.name == "mesh" {
            return fail("name", "\"ground\" and \"mesh\" are reserved");
        }
        if s.body[..k].iter().any(|o| o.name == b.name) {
            return fail("name", "two bodies have this name");
        }
        if let Some(sz) = b.size {
            if !sz.iter().all(|x| x.is_finite() && *x > 0.0) {
                return fail(
                    "size",
                    &format!("box edge lengths must be positive, got {sz:?}"),
                );
            }
        }
        let inertia = match (&b.inertia, b.size) {
            (Some(InertiaSpec::Principal(d)), _) => Matrix3::from_diagonal(&Vector3::from(*d)),
            (Some(InertiaSpec::Tensor(t)), _) => Matrix3::from_fn(|i, j| t[i][j]),
            (None, Some([a, bb, c])) => Matrix3::from_diagonal(&Vector3::new(
                b.mass / 12.0 * (bb * bb + c * c),
                b.mass / 12.0 * (a * a + c * c),
                b.mass / 12.0 * (a * a + bb * bb),
            )),
            (None, None) => return fail("inertia", "give the inertia or the box size"),
        };
        if (inertia - inertia.transpose()).norm() > 1e-12 * inertia.norm() {
            return fail("inertia", "the tensor must be symmetric");
        }
        let r = b.rotation();
        if (r.transpose() * r - Matrix3::identity()).norm() > 1e-10 || r.determinant() <= 0.0 {
            return fail(
                "orientation",
                "not a rotation matrix (orthonormal rows, determinant 1)",
            );
        }
        // about the centre of mass = the local origin
        let body = RigidBody {
            mass: b.mass,
            com: [0.0; 3],
            inertia,
            position: b.position,
            orientation: r,
        };
        body.mass_block().map_err(|e| field(&name, e))?;
        out.push(body);
        if s.body[..k].iter().any(|o| o.carries_mesh) && b.carries_mesh {
            return fail("carries_mesh", "only one body can carry the mesh");
        }
    }
    Ok(out)
}

/// The rigid bodies and joints: the system, the joints' linear rows (full coordinates) and
/// the bodies' initial velocities (12 per body). None without bodies.
#[allow(clippy::type_complexity)]
fn bodies<'m>(
    s: &Scene,
    model: &'m Model,
    walls: &[Wall],
) -> Result<Option<(MultibodySystem<'m>, Vec<ConstraintRow>, Vec<f64>)>> {
    if s.body.is_empty() {
        if !s.joint.is_empty() {
            return Err(AncfError::Scene(
                "joint: joints need at least one [[body]]".into(),
            ));
        }
        return Ok(None);
    }
    let mut sys = MultibodySystem::new(model, rigid_bodies(s)?)?;
    let mut rows = Vec::new();
    for (k, j) in s.joint.iter().enumerate() {
        rows.extend(joint(s, &mut sys, k, j)?);
    }
    for (k, b) in s.body.iter().enumerate() {
        if let Some(m) = &b.motion {
            rows.extend(
                sys.drive_body(k, &m.functions())
                    .map_err(|e| field(&format!("body[{k}] ({}).motion", b.name), e))?,
            );
        }
    }
    carried_walls(s, &mut sys, walls)?;
    let mut v = Vec::new();
    let mut w = Vec::new();
    for k in 0..s.body.len() {
        let (vk, wk) = body_motion(s, k)?;
        v.push(vk);
        w.push(wk);
    }
    let vb = sys.body_velocities(&v, &w)?;
    Ok(Some((sys, rows, vb)))
}

/// Joint `k` of the scene added to `sys`: its linear rows (the nonlinear ones and drives are
/// held by the system).
fn joint(
    s: &Scene,
    sys: &mut MultibodySystem<'_>,
    k: usize,
    j: &JointSpec,
) -> Result<Vec<ConstraintRow>> {
    let name = format!("joint[{k}] ({} {})", j.kind.name(), j.body);
    let ctx = |e: AncfError| field(&name, e);
    let fail = |f: &str, m: String| Err(AncfError::Scene(format!("{name}.{f}: {m}")));
    let a = body_index(&s.body, &j.body).map_err(|e| field(&format!("{name}.body"), e))?;
    let to = j.to.as_deref().unwrap_or(match j.kind {
        JointKind::Spherical => "mesh",
        _ => "ground",
    });
    // `to` names the ground, the mesh (the first part holding the point), a body or a part
    let to_part = match to {
        "ground" | "mesh" => None,
        t if body_index(&s.body, t).is_ok() => None,
        t => sys.model.part_index(t).filter(|_| sys.model.n_parts() > 1),
    };
    let to_mesh = to == "mesh" || to_part.is_some();
    let other = match to {
        "ground" | "mesh" => None,
        _ if to_part.is_some() => None,
        b => Some(body_index(&s.body, b).map_err(|e| field(&format!("{name}.to"), e))?),
    };
    let point = || {
        j.point.ok_or_else(|| {
            AncfError::Scene(format!(
                "{name}.point: required for a {} joint",
                j.kind.name()
            ))
        })
    };
    if j.drive.is_some() && (j.kind != JointKind::Revolute || to != "ground") {
        return fail(
            "drive",
            "drives are supported on revolute joints to the ground".into(),
        );
    }
    let point_to_mesh = matches!(j.kind, JointKind::Spherical | JointKind::Fixed) && to_mesh;
    if j.element.is_some() && !point_to_mesh {
        return fail(
            "element",
            "only spherical and fixed joints to the mesh take an element".into(),
        );
    }
    if !point_to_mesh && to_mesh {
        return fail("to", format!("a {} joint connects a body to the ground or another body; join bodies to the mesh with spherical or fixed joints", j.kind.name()));
    }
    // the part and element of a joint to the mesh at the world point x
    let mesh_point = |x: [f64; 3]| -> Result<(usize, usize)> {
        let model = sys.model;
        let part = to_part.unwrap_or_else(|| {
            (0..model.n_parts())
                .find(|&p| model.part(p).mesh().locate(x).is_ok())
                .unwrap_or(0)
        });
        let el = match j.element {
            Some(el) => el,
            None => {
                let mesh = model.part(part).mesh();
                mesh.locate(x)
                    .map_err(|e| field(&format!("{name}.point"), e))?
                    .0
            }
        };
        Ok((part, el))
    };
    let bodies = &s.body;
    match j.kind {
        JointKind::Revolute => {
            let ax = j.axis.ok_or_else(|| {
                AncfError::Scene(format!("{name}.axis: required for a revolute joint"))
            })?;
            revolute(s, sys, &name, (a, other), point()?, ax, j)
        }
        JointKind::Spherical => {
            let x = point()?;
            let s_a = bodies[a].to_local(x);
            match (to, other) {
                _ if to_mesh => {
                    let (part, el) = mesh_point(x)?;
                    sys.spherical_in_part(a, s_a, part, el, x).map_err(ctx)
                }
                (_, None) => sys.spherical_bodies(a, s_a, None, x).map_err(ctx),
                (_, Some(b)) => {
                    let s_b = bodies[b].to_local(x);
                    sys.spherical_bodies(a, s_a, Some((b, s_b)), x).map_err(ctx)
                }
            }
        }
        JointKind::Fixed if to_mesh => {
            // the body welded to the mesh at `point`
            let x = point()?;
            let (part, el) = mesh_point(x)?;
            sys.weld_to_mesh(a, bodies[a].to_local(x), part, el, x)
                .map_err(ctx)
        }
        JointKind::Fixed => match other {
            None => sys.fix_body(a).map_err(ctx),
            Some(b) => sys.weld(a, b).map_err(ctx),
        },
    }
}

/// A revolute joint of body `a` to the ground (`other` None; with its drive) or to body
/// `other` through the world point `x` about the world axis `ax`.
fn revolute(
    s: &Scene,
    sys: &mut MultibodySystem<'_>,
    name: &str,
    (a, other): (usize, Option<usize>),
    x: [f64; 3],
    ax: [f64; 3],
    j: &JointSpec,
) -> Result<Vec<ConstraintRow>> {
    let bodies = &s.body;
    let ctx = |e: AncfError| field(name, e);
    let local_axis =
        |b: usize| -> [f64; 3] { (bodies[b].rotation().transpose() * Vector3::from(ax)).into() };
    let s_a = bodies[a].to_local(x);
    let Some(b) = other else {
        let rows = sys
            .revolute_ground(a, s_a, local_axis(a), x, ax)
            .map_err(ctx)?;
        if let Some(d) = &j.drive {
            // the driven angle is that of a body vector normal to the axis
            let axn = Vector3::from(ax).normalize();
            let helper = if axn[0].abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            let n = axn.cross(&helper).normalize();
            sys.add_driver(Driver {
                body: a,
                vector: (bodies[a].rotation().transpose() * n).into(),
                axis: ax,
                phi: d.to_function(),
            })
            .map_err(|e| field(&format!("{name}.drive"), e))?;
        }
        return Ok(rows);
    };
    let s_b = bodies[b].to_local(x);
    sys.add_revolute(a, s_a, local_axis(a), b, s_b, local_axis(b))
        .map_err(ctx)
}
