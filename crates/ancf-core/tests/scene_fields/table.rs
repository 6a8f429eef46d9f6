//! The table: every field, the base it matters in and a non-default value.

use crate::bases::{table, Base};

pub type Edit = fn(&mut toml::Table);

pub fn v<T: serde::Serialize>(x: T) -> toml::Value {
    toml::Value::try_from(x).unwrap()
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
pub const COMPOSITE: [&str; 17] = [
    "mesh",
    "material",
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
];

pub fn entries() -> Vec<(&'static str, Base, Edit)> {
    use Base::*;
    vec![
        ("mesh.element", Solid, |t| {
            set(t, "mesh", "element", v("hex8"))
        }),
        ("mesh.size", Solid, |t| {
            set(t, "mesh", "size", v([1.0, 0.12, 0.1]))
        }),
        ("mesh.cells", Solid, |t| {
            set(t, "mesh", "cells", v([4, 1, 1]));
            // the jump probe's interface X1 = 0.5 lies between elements 1 and 2 there
            if let Some(p) = t.get_mut("probe").and_then(|p| p.as_array_mut()) {
                if let Some(b) = p.get_mut(1).and_then(|b| b.as_table_mut()) {
                    b.insert("elements".into(), v([1, 2]));
                }
            }
        }),
        ("mesh.origin", Solid, |t| {
            set(t, "mesh", "origin", v([0.0, 0.0, 0.01]))
        }),
        ("mesh.quadrature", Solid, |t| {
            set(t, "mesh", "quadrature", v(5))
        }),
        ("mesh.tets_per_cell", Tet, |t| {
            set(t, "mesh", "tets_per_cell", v(6))
        }),
        ("material.model", Solid, |t| {
            set(t, "material", "model", v("saint_venant_kirchhoff"))
        }),
        ("material.young_modulus", Solid, |t| {
            set(t, "material", "young_modulus", v(2.0e6))
        }),
        ("material.poisson_ratio", Solid, |t| {
            set(t, "material", "poisson_ratio", v(0.25))
        }),
        ("material.density", Solid, |t| {
            set(t, "material", "density", v(1200.0))
        }),
        ("material.viscosity", Fluid, |t| {
            set(t, "material", "viscosity", v(0.5))
        }),
        ("material.bulk_modulus", Fluid, |t| {
            set(t, "material", "bulk_modulus", v(2.0e7))
        }),
        ("material.bulk_viscosity", Fluid, |t| {
            set(t, "material", "bulk_viscosity", v(0.5))
        }),
        ("material.incompressibility", Fluid, |t| {
            set(t, "material", "incompressibility", v("mixed_constant"))
        }),
        ("material.pressure_stabilization", Fluid, |t| {
            set(t, "material", "pressure_stabilization", v(1.0e4))
        }),
        ("material.hourglass_modulus", FluidHex8, |t| {
            set(t, "material", "hourglass_modulus", v(5.0e3))
        }),
        ("material.hourglass", FluidHex8, |t| {
            set(t, "material", "hourglass", v("linear"));
            // (the amplitude belongs to the stiffening law)
            t["material"]
                .as_table_mut()
                .unwrap()
                .remove("hourglass_amplitude");
        }),
        ("material.hourglass_amplitude", FluidHex8, |t| {
            // eps_0 far below the 3-step run's mode amplitudes (~1e-8): the quartic term shows
            set(t, "material", "hourglass_amplitude", v(2.0e-6))
        }),
        ("material.damping", Solid, |t| {
            set(t, "material", "damping", v(0.01))
        }),
        ("clamp.axis", Solid, |t| set(t, "clamp", "axis", v(2))),
        ("clamp.value", Solid, |t| set(t, "clamp", "value", v(0.5))),
        ("loads.gravity", Solid, |t| {
            set(t, "loads", "gravity", v([0.0, -9.81, 0.0]))
        }),
        ("loads.traction.axis", Solid, |t| {
            set(t, "loads.traction", "axis", v(2));
            set(t, "loads.traction", "value", v(0.1));
        }),
        ("loads.traction.value", Solid, |t| {
            set(t, "loads.traction", "value", v(0.5))
        }),
        ("loads.traction.traction", Solid, |t| {
            set(t, "loads.traction", "traction", v([0.0, 0.0, -2.0e2]))
        }),
        ("loads.nodal.node", Solid, |t| {
            set(t, "loads.nodal", "node", v(4))
        }),
        ("loads.nodal.force", Solid, |t| {
            set(t, "loads.nodal", "force", v([0.0, -1.0, 0.0]))
        }),
        ("static.load_steps", Solid, |t| {
            set(t, "static", "load_steps", v(2))
        }),
        ("static.max_iterations", Solid, |t| {
            set(t, "static", "max_iterations", v(1))
        }),
        ("static.tolerance", Solid, |t| {
            set(t, "static", "tolerance", v(1e-4))
        }),
        ("output.probes", Solid, |t| {
            set(t, "output", "probes", v([[0.5, 0.05, 0.05]]))
        }),
        ("output.vtu_every", Solid, |t| {
            set(t, "output", "vtu_every", v(2))
        }),
        ("output.checkpoint_every", Solid, |t| {
            set(t, "output", "checkpoint_every", v(1))
        }),
        ("output.vtu_subdivisions", Solid, |t| {
            set(t, "output", "vtu_subdivisions", v(2))
        }),
        ("dynamics.t_end", Solid, |t| {
            let te = t
                .get("dynamics")
                .and_then(|d| d.get("t_end"))
                .and_then(|x| x.as_float());
            set(t, "dynamics", "t_end", v(te.unwrap_or(3e-3) * 2.0 / 3.0))
        }),
        ("dynamics.dt", Solid, |t| {
            let dt = t
                .get("dynamics")
                .and_then(|d| d.get("dt"))
                .and_then(|x| x.as_float());
            set(t, "dynamics", "dt", v(dt.unwrap_or(1e-3) / 2.0))
        }),
        ("dynamics.rho_inf", Solid, |t| {
            set(t, "dynamics", "rho_inf", v(0.5))
        }),
        ("dynamics.output_every", Solid, |t| {
            set(t, "dynamics", "output_every", v(2))
        }),
        ("dynamics.integrator", Solid, |t| {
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
        ("dynamics.tolerance", Solid, |t| {
            set(t, "dynamics", "tolerance", v(1e-5))
        }),
        ("dynamics.max_iterations", Fluid, |t| {
            set(t, "dynamics", "max_iterations", v(1))
        }),
        ("dynamics.linear_solver", Solid, |t| {
            set(t, "dynamics", "linear_solver", v("iterative"))
        }),
        ("dynamics.symmetric_iteration_matrix", Fluid, |t| {
            set(t, "dynamics", "symmetric_iteration_matrix", v(false))
        }),
        ("driver.axis", Driver, |t| {
            set(t, "driver", "axis", v([0.0, 0.0, 1.0]))
        }),
        ("driver.point", Driver, |t| {
            set(t, "driver", "point", v([0.0, 0.1, 0.0]))
        }),
        ("driver.rate", Driver, |t| set(t, "driver", "rate", v(3.0))),
        ("driver.joints", Driver, |t| {
            set(t, "driver", "joints", v([[0.0, 0.0, 0.0], [0.0, 0.2, 0.2]]))
        }),
        ("driver.initial_rotation", Driver, |t| {
            set(t, "driver", "initial_rotation", v(false))
        }),
        ("constraints.curvature_on_interfaces", Solid, |t| {
            set(t, "constraints", "curvature_on_interfaces", v(true))
        }),
        ("body.name", Bodies, |t| set(t, "body", "name", v("plate"))),
        ("body.mass", Bodies, |t| set(t, "body", "mass", v(3.0))),
        ("body.inertia", Bodies, |t| {
            set(t, "body", "inertia", v([0.02, 0.03, 0.04]))
        }),
        ("body.size", Bodies, |t| {
            set(t, "body", "size", v([0.1, 0.1, 0.1]))
        }),
        ("body.position", Bodies, |t| {
            set(t, "body", "position", v([-0.06, 0.05, 0.05]))
        }),
        ("body.orientation", Bodies, |t| {
            set(
                t,
                "body",
                "orientation",
                v([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
            )
        }),
        ("body.velocity", Bodies, |t| {
            set(t, "body", "velocity", v([0.1, 0.0, 0.0]))
        }),
        ("body.angular_velocity", Bodies, |t| {
            set(t, "body", "angular_velocity", v([0.0, 0.8, 0.0]))
        }),
        ("body.carries_mesh", Bodies, |t| {
            set(t, "body", "carries_mesh", v(true))
        }),
        ("joint.kind", Bodies, |t| {
            set(t, "joint", "kind", v("fixed"))
        }),
        ("joint.body", Bodies, |t| {
            set(t, "joint", "body", v("holdr"))
        }),
        ("joint.to", Bodies, |t| set(t, "joint", "to", v("mesh"))),
        ("joint.point", Bodies, |t| {
            set(t, "joint", "point", v([-0.05, 0.05, 0.4]))
        }),
        ("joint.axis", Bodies, |t| {
            set(t, "joint", "axis", v([1.0, 0.0, 0.0]))
        }),
        ("joint.element", Bodies, |t| {
            // on the first spherical joint (to the mesh): the element holding its point
            let j = t["joint"].as_array_mut().unwrap();
            j[1].as_table_mut().unwrap().insert("element".into(), v(1));
        }),
        ("joint.drive", Bodies, |t| {
            set(t, "joint", "drive", toml::Value::Table(table("rate = 1.0")))
        }),
        ("joint.drive.rate", Bodies, |t| {
            set(t, "joint", "drive", toml::Value::Table(table("rate = 1.0")))
        }),
        ("joint.drive.polynomial", Bodies, |t| {
            set(
                t,
                "joint",
                "drive",
                toml::Value::Table(table("polynomial = [0.0, 1.0, 0.5]")),
            )
        }),
        ("joint.drive.harmonic", Bodies, |t| {
            set(
                t,
                "joint",
                "drive",
                toml::Value::Table(table("harmonic = { amplitude = 0.1, omega = 2.0 }")),
            )
        }),
        ("joint.drive.table", Bodies, |t| {
            set(
                t,
                "joint",
                "drive",
                toml::Value::Table(table("table = { t = [0.0, 1.0], v = [0.0, 1.0] }")),
            )
        }),
        ("probe.name", Solid, |t| set(t, "probe", "name", v("Tip"))),
        ("probe.kind", Solid, |t| {
            set(t, "probe", "kind", v("velocity"))
        }),
        ("probe.point", Solid, |t| {
            set(t, "probe", "point", v([0.75, 0.05, 0.05]))
        }),
        ("probe.elements", Solid, |t| {
            set(t, "probe", "elements", v([0, 1]))
        }),
        ("probe.direction", Solid, |t| {
            set(t, "probe", "direction", v([1.0, 0.0, 0.0]))
        }),
        ("probe.body", Solid, |t| {
            set(t, "probe", "body", v("holder"))
        }),
        ("container.size", Walled, |t| {
            set(t, "container", "size", v([0.9, 0.1, 0.1]))
        }),
        ("container.origin", Walled, |t| {
            set(t, "container", "origin", v([-0.1, 0.0, 0.0]))
        }),
        ("container.walls", Walled, |t| {
            set(t, "container", "walls", v(["x+", "bottom"]))
        }),
        ("container.motion", Walled, |t| {
            set(
                t,
                "container",
                "motion",
                toml::Value::Table(table("x = { rate = -1.0 }")),
            )
        }),
        ("container.motion.x", Fluid, |t| {
            set(
                t,
                "container.motion",
                "x",
                toml::Value::Table(table("rate = 0.5")),
            )
        }),
        ("container.motion.y", Fluid, |t| {
            set(
                t,
                "container.motion",
                "y",
                toml::Value::Table(table("rate = 0.5")),
            )
        }),
        ("container.motion.z", Fluid, |t| {
            set(
                t,
                "container.motion",
                "z",
                toml::Value::Table(table("rate = 0.5")),
            )
        }),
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
