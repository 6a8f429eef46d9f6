//! The parts of a scene's model (part of [`super`], the one build path): the model of its
//! `[[part]]`s, the supports, loads, ties, probes and carried walls laid on every part in the
//! model's coordinates (docs/design.md §9).

use super::{field, material_law, part_meshes, Wall};
use crate::constraint::{Constraints, TieKind};
use crate::error::{AncfError, Result};
use crate::loads::{nodes_on_plane, traction_forces};
use crate::material::MaterialKind;
use crate::mesh::Mesh;
use crate::model::{Model, Part};
use crate::multibody::MultibodySystem;
use crate::output::probe::Probe;
use crate::quadrature::rule_for;
use crate::scene::spec::{body_index, Scene, TieKindSpec};
use crate::statics::StaticProblem;
use nalgebra::Vector3;
use std::sync::Arc;

/// `on(part mesh)` for every part, the results of the parts it holds for (an `Err` of a
/// part: that part has nothing there) with the part's index; the error of the last part when
/// none holds (a plane no node of any part lies on).
pub(super) fn on_parts<T>(
    model: &Model,
    mut on: impl FnMut(&Mesh) -> Result<T>,
) -> Result<Vec<(usize, T)>> {
    let mut out = Vec::new();
    let mut last = None;
    for p in 0..model.n_parts() {
        match on(model.part(p).mesh()) {
            Ok(v) => out.push((p, v)),
            Err(e) => last = Some(e),
        }
    }
    match (out.is_empty(), last) {
        (true, Some(e)) if model.n_parts() > 1 => {
            Err(AncfError::input(format!("no part has it: {e}")))
        }
        (true, Some(e)) => Err(e),
        _ => Ok(out),
    }
}

/// The nodes on the clamp planes (the model's node numbers), ascending, once each.
pub(super) fn clamped_nodes(s: &Scene, model: &Model) -> Result<Vec<usize>> {
    let mut nodes = Vec::new();
    for (i, c) in s.clamp.iter().enumerate() {
        let found = on_parts(model, |m| nodes_on_plane(m, c.axis, c.value))
            .map_err(|e| field(&format!("clamp[{i}]"), e))?;
        for (p, list) in found {
            nodes.extend(list.into_iter().map(|n| n + model.node_offset(p)));
        }
    }
    nodes.sort_unstable();
    nodes.dedup();
    Ok(nodes)
}

/// The clamps when one leaves its normal gradient free: each node (ascending, the model's
/// numbers) holds the union of its planes' slots (0 the position, `1 + j` the gradient
/// `r_Xj`; a plane with `free_normal_gradient` leaves out `1 + axis`).
pub(super) fn clamp_slots(s: &Scene, model: &Model, c: &mut Constraints) -> Result<()> {
    let mut slots: std::collections::BTreeMap<usize, [bool; 4]> = Default::default();
    // the nodes of moving clamps: the first moving clamp through a node moves it
    let mut moving: std::collections::BTreeMap<usize, usize> = Default::default();
    for (i, cl) in s.clamp.iter().enumerate() {
        let found = on_parts(model, |m| nodes_on_plane(m, cl.axis, cl.value))
            .map_err(|e| field(&format!("clamp[{i}]"), e))?;
        for (p, list) in found {
            let dpn = model.part(p).mesh().dofs_per_node();
            if cl.free_normal_gradient && dpn != 12 {
                return Err(AncfError::Scene(format!(
                    "clamp[{i}].free_normal_gradient is for ANCF elements (nodal gradients); \
                     part {p} has positions only"
                )));
            }
            for n in list {
                if cl.motion.is_some() {
                    moving.entry(n + model.node_offset(p)).or_insert(i);
                }
                let e = slots.entry(n + model.node_offset(p)).or_default();
                for (k, slot) in e.iter_mut().enumerate().take(dpn / 3) {
                    *slot |= !(cl.free_normal_gradient && k == 1 + cl.axis);
                }
            }
        }
    }
    for (p, part) in model.parts().iter().enumerate() {
        let mut cp = Constraints::for_model(model, p);
        let (o, n) = (model.node_offset(p), part.mesh().n_nodes());
        for (&g, held) in slots.range(o..o + n) {
            let motion = moving.get(&g).map(|&i| (i, &s.clamp[i]));
            let list: Vec<usize> = (0..4)
                .filter(|&k| held[k] && !(k == 0 && motion.is_some()))
                .collect();
            cp.fix_node(g - o, &list).map_err(|e| field("clamp", e))?;
            if let Some((i, cl)) = motion {
                let d = cl.motion.as_ref().expect("moving").functions();
                let x = part.mesh().nodes()[g - o];
                let f = std::array::from_fn(|k| super::shifted(&d[k], x[k]));
                cp.prescribe_node(g - o, f)
                    .map_err(|e| field(&format!("clamp[{i}].motion"), e))?;
            }
        }
        c.absorb(cp)?;
    }
    Ok(())
}

/// Clamp the model's nodes `nodes` (ascending): each part's through its own builder, in the
/// parts' order, into `c`.
pub(super) fn fix_model_nodes(model: &Model, c: &mut Constraints, nodes: &[usize]) -> Result<()> {
    if model.n_parts() == 1 {
        return c.fix_nodes(nodes);
    }
    for p in 0..model.n_parts() {
        let (o, n) = (model.node_offset(p), model.part(p).mesh().n_nodes());
        let local: Vec<usize> = nodes
            .iter()
            .filter(|&&g| g >= o && g < o + n)
            .map(|g| g - o)
            .collect();
        let mut cp = Constraints::for_model(model, p);
        cp.fix_nodes(&local)?;
        c.absorb(cp)?;
    }
    Ok(())
}

/// Tractions, nodal forces and gravity (no supports).
pub(super) fn loads(s: &Scene, model: &Model) -> Result<StaticProblem> {
    let mut forces = vec![0.0; model.n_dofs()];
    for (i, t) in s.loads.traction.iter().enumerate() {
        let tr = t.traction;
        let found = on_parts(model, |m| traction_forces(m, t.axis, t.value, &|_| tr))
            .map_err(|e| field(&format!("loads.traction[{i}]"), e))?;
        for (p, f) in found {
            for (a, b) in forces[model.part_dofs(p)].iter_mut().zip(f) {
                *a += b;
            }
        }
    }
    for (i, n) in s.loads.nodal.iter().enumerate() {
        if n.node >= model.n_nodes() {
            return Err(AncfError::Scene(format!(
                "loads.nodal[{i}].node: node {} does not exist (the mesh has {} nodes)",
                n.node,
                model.n_nodes()
            )));
        }
    }
    Ok(StaticProblem {
        fixed_dofs: Vec::new(),
        nodal_forces: s.loads.nodal.iter().map(|n| (n.node, n.force)).collect(),
        forces: Some(forces),
        gravity: s.loads.gravity,
    })
}

/// The scene's model: one part per `[[part]]` (or the one of `[mesh]` and `[material]`), each
/// with its law and quadrature.
pub(super) fn model(s: &Scene) -> Result<Model> {
    let views = s.part_views()?;
    let meshes = part_meshes(s)?;
    let mut parts = Vec::with_capacity(views.len());
    for (v, mesh) in views.iter().zip(meshes) {
        let mesh = Arc::new(mesh);
        let law = material_law(s, v)?;
        let part = match v.mesh.quadrature {
            Some(n) => rule_for(mesh.kind(), n).and_then(|r| Part::with_rule(mesh.clone(), law, r)),
            None => Part::new(mesh.clone(), law),
        }
        .map_err(|e| field(&format!("{}mesh.quadrature", v.prefix), e))?;
        parts.push(part.named(v.name));
    }
    Model::from_parts(parts)
}

/// The `[[tie]]`s as rows of `c`.
pub(crate) fn ties(s: &Scene, model: &Model, c: &mut Constraints) -> Result<()> {
    for (k, t) in s.tie.iter().enumerate() {
        let index = |j: usize| {
            model.part_index(&t.parts[j]).ok_or_else(|| {
                AncfError::Scene(format!("tie[{k}].parts[{j}]: no part {:?}", t.parts[j]))
            })
        };
        let kind = match t.kind {
            TieKindSpec::Interface => TieKind::Interface,
            TieKindSpec::Full => TieKind::Full,
            TieKindSpec::Slip => TieKind::Slip,
        };
        c.tie_parts(model, index(0)?, index(1)?, kind)
            .map_err(|e| field(&format!("tie[{k}]"), e))?;
    }
    Ok(())
}

/// The container's part: the named one, else the first.
pub(super) fn container_part(s: &Scene, model: &Model) -> usize {
    s.container
        .as_ref()
        .and_then(|c| c.part.as_deref())
        .and_then(|n| model.part_index(n))
        .unwrap_or(0)
}

/// `[constraints] curvature_on_interfaces`: the curvature conditions on the element interfaces
/// of the mesh (of each ANCF part of a scene of several; the parts' own interfaces, not the
/// ties between parts) added to `c`.
pub(super) fn curvature_conditions(s: &Scene, model: &Model, c: &mut Constraints) -> Result<()> {
    if !s.constraints.curvature_on_interfaces {
        return Ok(());
    }
    let ctx = |e| field("constraints.curvature_on_interfaces", e);
    if model.n_parts() == 1 {
        return c
            .curvature_continuity_on_interfaces()
            .map(|_| ())
            .map_err(ctx);
    }
    for p in 0..model.n_parts() {
        if model.part(p).mesh().dofs_per_node() != 12 {
            continue;
        }
        let mut cp = Constraints::for_model(model, p);
        cp.curvature_continuity_on_interfaces()
            .and_then(|_| c.absorb(cp))
            .map_err(ctx)?;
    }
    Ok(())
}

/// The bulk modulus k of a fluid part's law (what a `pressure` probe needs), None for a solid.
pub(super) fn fluid_bulk_modulus(part: &Part) -> Option<f64> {
    let law = part.material();
    (law.kind() == MaterialKind::NewtonianFluid)
        .then(|| law.bulk_modulus())
        .flatten()
}

/// The `[[probe]]`s located, with their parts: the named part, else (several parts) the first
/// part whose mesh holds the probe's point (part 0 for the probes without a point).
pub(super) fn located_probes(s: &Scene, model: &Model) -> Result<(Vec<Probe>, Vec<usize>)> {
    let mut probes = Vec::with_capacity(s.probe.len());
    let mut at = Vec::with_capacity(s.probe.len());
    for (k, p) in s.probe.iter().enumerate() {
        let part = match (&p.part, p.point) {
            (Some(n), _) => model.part_index(n).ok_or_else(|| {
                AncfError::Scene(format!("probe[{k}] ({}).part: no part {n:?}", p.name))
            })?,
            (None, Some(x)) if model.n_parts() > 1 => (0..model.n_parts())
                .find(|&q| model.part(q).mesh().locate(x).is_ok())
                .ok_or_else(|| {
                    AncfError::Scene(format!(
                        "probe[{k}] ({}).point: {x:?} lies in no part",
                        p.name
                    ))
                })?,
            _ => 0,
        };
        let pm = model.part(part);
        let probe = if model.n_parts() == 1 {
            Probe::locate_in_model(k, p, model, &s.body, fluid_bulk_modulus(pm))?
        } else {
            Probe::locate_in_part(k, p, model, part, &s.body, fluid_bulk_modulus(pm))?
        };
        probes.push(probe);
        at.push(part);
    }
    Ok((probes, at))
}

/// The walls of a container carried by a body (`container.body`) as the system's bilinear
/// rows ([`MultibodySystem::carry_wall`]): each wall's plane `X[axis] = position` of the
/// reference configuration, in the body's axes at t = 0.
pub(super) fn carried_walls(
    s: &Scene,
    sys: &mut MultibodySystem<'_>,
    walls: &[Wall],
) -> Result<()> {
    let Some(c) = &s.container else {
        return Ok(());
    };
    let Some(name) = &c.body else {
        return Ok(());
    };
    let b = body_index(&s.body, name).map_err(|e| field("container.body", e))?;
    let (x_b, r0) = (Vector3::from(s.body[b].position), s.body[b].rotation());
    let origin = c.origin.unwrap_or(
        s.part_views()?[walls.first().map_or(0, |w| w.part)]
            .mesh
            .origin,
    );
    for w in walls {
        let mesh = sys.model.part(w.part).mesh();
        let (dpn, off) = (mesh.dofs_per_node(), sys.model.part_dofs(w.part).start);
        let n = Vector3::ith(w.axis, 1.0);
        let upper = w.outward > 0.0;
        let position = origin[w.axis] + if upper { c.size[w.axis] } else { 0.0 };
        let d = position - x_b[w.axis];
        let helper = if w.axis == 0 {
            Vector3::y()
        } else {
            Vector3::x()
        };
        let t1 = n.cross(&helper).normalize();
        let t2 = n.cross(&t1);
        let nodes: Vec<usize> = w.nodes.iter().map(|&k| off + k * dpn).collect();
        sys.carry_wall(
            b,
            &nodes,
            dpn == 12,
            (r0.transpose() * n).into(),
            d,
            [t1.into(), t2.into()],
        )
        .map_err(|e| field(&format!("container.walls ({})", w.name), e))?;
    }
    Ok(())
}
