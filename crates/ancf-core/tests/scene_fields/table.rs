//! The table: every field, the base it matters in and a non-default value.

use crate::bases::{table, Base};

/// An edit of a base scene's table.
pub type Edit = Box<dyn Fn(&mut toml::Table)>;

/// The entry that sets the field `path` (`section.key`) to `value`.
fn field(path: &'static str, b: Base, value: toml::Value) -> (&'static str, Base, Edit) {
    field_at(path, b, path, value)
}

/// The entry of the field `path` that sets the field `at` (`section.key`: `path` or the
/// composite field holding it) to `value`.
fn field_at(
    path: &'static str,
    b: Base,
    at: &'static str,
    value: toml::Value,
) -> (&'static str, Base, Edit) {
    let (section, key) = at.rsplit_once('.').unwrap();
    (
        path,
        b,
        Box::new(move |t| set(t, section, key, value.clone())),
    )
}

/// The entry of the `[dynamics]` float `path` that sets it to `change` of its base value
/// (`default` where the base has none).
fn dynamics_float(
    path: &'static str,
    b: Base,
    default: f64,
    change: fn(f64) -> f64,
) -> (&'static str, Base, Edit) {
    let key = path.rsplit_once('.').unwrap().1;
    (
        path,
        b,
        Box::new(move |t| {
            let x = t
                .get("dynamics")
                .and_then(|d| d.get(key))
                .and_then(|x| x.as_float());
            set(t, "dynamics", key, v(change(x.unwrap_or(default))))
        }),
    )
}

pub fn v<T: serde::Serialize>(x: T) -> toml::Value {
    toml::Value::try_from(x).unwrap()
}

/// A TOML table value from its text.
pub fn tv(text: &str) -> toml::Value {
    toml::Value::Table(table(text))
}

/// `t[section][key] = value`, the section made if missing (for arrays of tables: the first).
pub fn set(t: &mut toml::Table, section: &str, key: &str, value: toml::Value) {
    let mut cur = t;
    for s in section.split('.') {
        let entry = cur
            .entry(s.to_string())
            .or_insert_with(|| toml::Value::Table(Default::default()));
        let entry = match entry {
            toml::Value::Array(a) => {
                if a.is_empty() {
                    a.push(toml::Value::Table(Default::default()));
                }
                &mut a[0]
            }
            e => e,
        };
        cur = entry.as_table_mut().unwrap();
    }
    cur.insert(key.to_string(), value);
}

/// Sections whose fields are walked one by one (the section itself is composite).
pub const COMPOSITE: [&str; 20] = [
    "mesh",
    "material",
    "part",
    "tie",
    "clamp",
    "loads",
    "loads.traction",
    "loads.nodal",
    "static",
    "output",
    "dynamics",
    "driver",
    "constraints",
    "body",
    "joint",
    "probe",
    "container",
    "container.motion",
    "joint.drive",
    "body.motion",
];

pub fn entries() -> Vec<(&'static str, Base, Edit)> {
    use Base::*;
    vec![
        field("mesh.element", Solid, v("hex8")),
        field("mesh.size", Solid, v([1.0, 0.12, 0.1])),
        (
            "mesh.cells",
            Solid,
            Box::new(|t| {
                set(t, "mesh", "cells", v([4, 1, 1]));
                // the jump probe's interface X1 = 0.5 lies between elements 1 and 2 there
                if let Some(p) = t.get_mut("probe").and_then(|p| p.as_array_mut()) {
                    if let Some(b) = p.get_mut(1).and_then(|b| b.as_table_mut()) {
                        b.insert("elements".into(), v([1, 2]));
                    }
                }
            }),
        ),
        field("mesh.origin", Solid, v([0.0, 0.0, 0.01])),
        // the y plane moves (the probes' point y = 0.05 stays in the first layer of cells)
        field(
            "mesh.grid",
            Grid,
            v([vec![0.0, 0.5, 1.0], vec![0.0, 0.06, 0.1], vec![0.0, 0.1]]),
        ),
        // the cell (1, 1) cut out: the probes and loads stay on the cells left
        field(
            "mesh.voids",
            Grid,
            v([tv("min = [0.5, 0.05, 0.0]\nmax = [1.0, 0.1, 0.1]")]),
        ),
        field("mesh.quadrature", Solid, v(5)),
        field("mesh.tets_per_cell", Tet, v(6)),
        field("material.model", Solid, v("saint_venant_kirchhoff")),
        field("material.young_modulus", Solid, v(2.0e6)),
        field("material.poisson_ratio", Solid, v(0.25)),
        field("material.density", Solid, v(1200.0)),
        field("material.c10", Mooney, v(1.0e7)),
        field("material.c01", Mooney, v(1.0e6)),
        field("material.viscosity", Fluid, v(0.5)),
        field("material.bulk_modulus", Fluid, v(2.0e7)),
        field("material.bulk_viscosity", Fluid, v(0.5)),
        field("material.incompressibility", Fluid, v("mixed_constant")),
        field("material.pressure_stabilization", Fluid, v(1.0e4)),
        field("material.hourglass_modulus", FluidHex8, v(5.0e3)),
        (
            "material.hourglass",
            FluidHex8,
            Box::new(|t| {
                set(t, "material", "hourglass", v("linear"));
                // (the amplitude belongs to the stiffening law)
                t["material"]
                    .as_table_mut()
                    .unwrap()
                    .remove("hourglass_amplitude");
            }),
        ),
        // eps_0 far below the 3-step run's mode amplitudes (~1e-8): the quartic term shows
        field("material.hourglass_amplitude", FluidHex8, v(2.0e-6)),
        field("material.damping", Solid, v(0.01)),
        field("clamp.axis", Solid, v(2)),
        field("clamp.value", Solid, v(0.5)),
        field("clamp.free_normal_gradient", Solid, v(true)),
        field(
            "clamp.motion",
            Solid,
            tv("z = { harmonic = { amplitude = 1e-3, omega = 300.0 } }"),
        ),
        field("part.name", Parts, v("middle")),
        field_at("part.mesh", Parts, "part.mesh.cells", v([2, 1, 1])),
        field_at(
            "part.material",
            Parts,
            "part.material.young_modulus",
            v(2.0e8),
        ),
        field("tie.parts", Parts, v(["left", "left"])),
        field("tie.kind", Parts, v("full")),
        field("probe.part", Parts, v("left")),
        field("container.part", Walled, v("left")),
        field("container.body", Walled, v("tank")),
        field("loads.gravity", Solid, v([0.0, -9.81, 0.0])),
        (
            "loads.traction.axis",
            Solid,
            Box::new(|t| {
                set(t, "loads.traction", "axis", v(2));
                set(t, "loads.traction", "value", v(0.1));
            }),
        ),
        field("loads.traction.value", Solid, v(0.5)),
        field("loads.traction.traction", Solid, v([0.0, 0.0, -2.0e2])),
        field("loads.nodal.node", Solid, v(4)),
        field("loads.nodal.force", Solid, v([0.0, -1.0, 0.0])),
        field("loads.scale", Solid, tv("rate = 2.0")),
        field("static.load_steps", Solid, v(2)),
        field("static.max_iterations", Solid, v(1)),
        field("static.tolerance", Solid, v(1e-4)),
        field("output.probes", Solid, v([[0.5, 0.05, 0.05]])),
        field("output.vtu_every", Solid, v(2)),
        field("output.checkpoint_every", Solid, v(1)),
        field("output.vtu_subdivisions", Solid, v(2)),
        // 2/3 of the base's run, half its step
        dynamics_float("dynamics.t_end", Solid, 3e-3, |x| x * 2.0 / 3.0),
        dynamics_float("dynamics.dt", Solid, 1e-3, |x| x / 2.0),
        field("dynamics.rho_inf", Solid, v(0.5)),
        field("dynamics.output_every", Solid, v(2)),
        (
            "dynamics.integrator",
            Solid,
            Box::new(|t| {
                let explicit = t
                    .get("dynamics")
                    .and_then(|d| d.get("integrator"))
                    .is_some();
                let other = if explicit {
                    "generalized_alpha"
                } else {
                    "central_difference"
                };
                set(t, "dynamics", "integrator", v(other))
            }),
        ),
        field("dynamics.tolerance", Solid, v(1e-5)),
        field("dynamics.max_iterations", Fluid, v(1)),
        field("dynamics.linear_solver", Solid, v("iterative")),
        field("dynamics.symmetric_iteration_matrix", Fluid, v(false)),
        field("driver.axis", Driver, v([0.0, 0.0, 1.0])),
        field("driver.point", Driver, v([0.0, 0.1, 0.0])),
        field("driver.rate", Driver, v(3.0)),
        field(
            "driver.joints",
            Driver,
            v([[0.0, 0.0, 0.0], [0.0, 0.2, 0.2]]),
        ),
        field("driver.initial_rotation", Driver, v(false)),
        field("constraints.curvature_on_interfaces", Solid, v(true)),
        field("body.name", Bodies, v("plate")),
        field("body.mass", Bodies, v(3.0)),
        field("body.inertia", Bodies, v([0.02, 0.03, 0.04])),
        field("body.size", Bodies, v([0.1, 0.1, 0.1])),
        field("body.position", Bodies, v([-0.06, 0.05, 0.05])),
        field(
            "body.orientation",
            Bodies,
            v([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
        ),
        field("body.velocity", Bodies, v([0.1, 0.0, 0.0])),
        field("body.angular_velocity", Bodies, v([0.0, 0.8, 0.0])),
        field("body.carries_mesh", Bodies, v(true)),
        field("body.motion", Bodies, tv("x = { rate = 0.1 }")),
        field_at(
            "body.motion.x",
            Bodies,
            "body.motion",
            tv("x = { rate = 0.1 }"),
        ),
        field_at(
            "body.motion.y",
            Bodies,
            "body.motion",
            tv("y = { rate = 0.1 }"),
        ),
        field_at(
            "body.motion.z",
            Bodies,
            "body.motion",
            tv("z = { rate = 0.1 }"),
        ),
        field("joint.kind", Bodies, v("fixed")),
        field("joint.body", Bodies, v("holdr")),
        field("joint.to", Bodies, v("mesh")),
        field("joint.point", Bodies, v([-0.05, 0.05, 0.4])),
        field("joint.axis", Bodies, v([1.0, 0.0, 0.0])),
        (
            "joint.element",
            Bodies,
            Box::new(|t| {
                // on the first spherical joint (to the mesh): the element holding its point
                let j = t["joint"].as_array_mut().unwrap();
                j[1].as_table_mut().unwrap().insert("element".into(), v(1));
            }),
        ),
        field("joint.drive", Bodies, tv("rate = 1.0")),
        field_at("joint.drive.rate", Bodies, "joint.drive", tv("rate = 1.0")),
        field_at(
            "joint.drive.polynomial",
            Bodies,
            "joint.drive",
            tv("polynomial = [0.0, 1.0, 0.5]"),
        ),
        field_at(
            "joint.drive.harmonic",
            Bodies,
            "joint.drive",
            tv("harmonic = { amplitude = 0.1, omega = 2.0 }"),
        ),
        field_at(
            "joint.drive.table",
            Bodies,
            "joint.drive",
            tv("table = { t = [0.0, 1.0], v = [0.0, 1.0] }"),
        ),
        field("probe.name", Solid, v("Tip")),
        field("probe.kind", Solid, v("velocity")),
        field("probe.point", Solid, v([0.75, 0.05, 0.05])),
        field("probe.elements", Solid, v([0, 1])),
        field("probe.direction", Solid, v([1.0, 0.0, 0.0])),
        field("probe.body", Solid, v("holder")),
        field("container.size", Walled, v([0.9, 0.1, 0.1])),
        field("container.origin", Walled, v([-0.1, 0.0, 0.0])),
        field("container.walls", Walled, v(["x+", "bottom"])),
        field("container.motion", Walled, tv("x = { rate = -1.0 }")),
        field("container.motion.x", Fluid, tv("rate = 0.5")),
        field("container.motion.y", Fluid, tv("rate = 0.5")),
        field("container.motion.z", Fluid, tv("rate = 0.5")),
    ]
}

/// The words of a path the refusal must contain: the field, or a section it lies in.
pub fn named(msg: &str, path: &str) -> bool {
    let parts: Vec<&str> = path.split('.').collect();
    (1..=parts.len()).any(|n| {
        let head = parts[..n].join(".");
        let last = parts[n - 1];
        msg.contains(&head) || (n == parts.len() && msg.contains(last))
    })
}

/// A refusal without its ` (<toml>:line)` citation (an edit moves the lines).
pub fn uncited(m: &str) -> &str {
    m.split(" (<toml>:").next().unwrap_or(m)
}
