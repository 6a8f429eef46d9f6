//! Every field of the scene spec, for every run kind (static, implicit dynamic, explicit
//! dynamic), is used by the run or refused naming the field (issue 21 point 1): a field set to
//! a non-default value either changes what the run writes (rows, state, frames, summary without
//! its timings, or how it ends) or the scene is refused with an error naming the field or its
//! section. The fields are enumerated from the spec types through serde (the field lists their
//! `Deserialize` impls hand to `deserialize_struct`), and the test's table must cover exactly
//! them, so a new field without an entry fails here.

use ancf_core::output::run_files::RunFiles;
use ancf_core::scene::*;
use serde::de::{self, Deserializer, Visitor};
use std::collections::BTreeSet;

// ---------------------------------------------------------------------------------------------
// The spec's field names, from serde

struct Fields<'a>(&'a mut Vec<&'static str>);

impl<'de> Deserializer<'de> for Fields<'_> {
    type Error = de::value::Error;
    fn deserialize_any<V: Visitor<'de>>(self, _v: V) -> Result<V::Value, Self::Error> {
        Err(de::Error::custom("not a struct"))
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        _v: V,
    ) -> Result<V::Value, Self::Error> {
        self.0.extend_from_slice(fields);
        Err(de::Error::custom("fields read"))
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        _v: V,
    ) -> Result<V::Value, Self::Error> {
        self.0.extend_from_slice(variants);
        Err(de::Error::custom("variants read"))
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map identifier ignored_any
    }
}

fn fields_of<T: for<'de> serde::Deserialize<'de>>() -> Vec<&'static str> {
    let mut out = Vec::new();
    let _ = T::deserialize(Fields(&mut out));
    assert!(
        !out.is_empty(),
        "no fields read for {}",
        std::any::type_name::<T>()
    );
    out
}

/// Every `section.field` of the spec (arrays of tables without an index).
fn spec_fields() -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut add = |prefix: &str, names: Vec<&'static str>| {
        for n in names {
            out.insert(if prefix.is_empty() {
                n.to_string()
            } else {
                format!("{prefix}.{n}")
            });
        }
    };
    add("", fields_of::<Scene>());
    add("mesh", fields_of::<MeshSpec>());
    add("material", fields_of::<MaterialSpec>());
    add("clamp", fields_of::<PlaneSpec>());
    add("loads", fields_of::<LoadSpec>());
    add("loads.traction", fields_of::<TractionSpec>());
    add("loads.nodal", fields_of::<NodalSpec>());
    add("static", fields_of::<StaticSpec>());
    add("output", fields_of::<OutputSpec>());
    add("dynamics", fields_of::<DynamicSpec>());
    add("driver", fields_of::<DriverSpec>());
    add("constraints", fields_of::<ConstraintSpec>());
    add("body", fields_of::<BodySpec>());
    add("joint", fields_of::<JointSpec>());
    add("probe", fields_of::<ProbeSpec>());
    add("container", fields_of::<ContainerSpec>());
    add("container.motion", fields_of::<MotionSpec>());
    add("joint.drive", fields_of::<DriveSpec>());
    out
}

// ---------------------------------------------------------------------------------------------
// Base scenes (each tiny: a run takes milliseconds)

#[derive(Clone, Copy, Debug, PartialEq)]
enum Base {
    /// Two bricks clamped at X1 = 0 under gravity, a traction and a nodal force.
    Solid,
    /// A solid on a tetrahedral mesh.
    Tet,
    /// The solid with a slip wall at its free end (a `[container]`).
    Walled,
    /// A fluid (bricks, the mixed pressure) in a moving tank.
    Fluid,
    /// A hex8 fluid (its hourglass control).
    FluidHex8,
    /// A free-swinging rigid body holding the bar through spherical joints.
    Bodies,
    /// The bar held by a `[driver]` (a prescribed rotating body).
    Driver,
}

const SOLID: &str = r#"
[mesh]
element = "brick"
size = [1.0, 0.1, 0.1]
cells = [2, 1, 1]
[material]
model = "neo_hookean"
young_modulus = 1.0e8
poisson_ratio = 0.3
density = 1000.0
[[clamp]]
axis = 0
value = 0.0
[loads]
gravity = [0.0, 0.0, -9.81]
[[loads.traction]]
axis = 0
value = 1.0
traction = [0.0, 0.0, -1.0e2]
[[loads.nodal]]
node = 5
force = [0.0, 0.0, -1.0]
"#;

const DYNAMIC: &str = r#"
[dynamics]
t_end = 3e-3
dt = 1e-3
[output]
vtu_every = 1
[[probe]]
name = "A"
kind = "position"
point = [1.0, 0.05, 0.05]
[[probe]]
name = "B"
kind = "gradient_jump"
point = [0.5, 0.05, 0.05]
elements = [0, 1]
"#;

const FLUID: &str = r#"
[mesh]
element = "brick"
size = [0.2, 0.1, 0.1]
cells = [2, 1, 1]
[material]
model = "newtonian_fluid"
density = 1000.0
viscosity = 1.0e-3
bulk_modulus = 1.0e7
incompressibility = "mixed"
[loads]
gravity = [0.0, 0.0, -9.81]
nodal = [{ node = 11, force = [0.0, 0.0, -1.0] }]
[container]
size = [0.2, 0.1, 0.1]
motion = { x = { harmonic = { amplitude = 0.01, omega = 6.0 } } }
[dynamics]
t_end = 3e-3
dt = 1e-3
[output]
vtu_every = 1
[[probe]]
name = "P"
kind = "pressure"
point = [0.1, 0.05, 0.05]
[[probe]]
name = "M"
kind = "mass_centre"
"#;

const BODIES: &str = r#"
[mesh]
element = "brick"
size = [0.6, 0.1, 0.1]
cells = [2, 1, 1]
[material]
model = "neo_hookean"
young_modulus = 2e5
poisson_ratio = 0.3
density = 1000.0
[loads]
gravity = [0.0, 0.0, -9.81]
[[body]]
name = "holder"
mass = 2.0
inertia = [0.02, 0.02, 0.03]
position = [-0.05, 0.05, 0.05]
angular_velocity = [0.0, 0.4, 0.0]
[[joint]]
kind = "revolute"
body = "holder"
point = [-0.05, 0.05, 0.3]
axis = [0.0, 1.0, 0.0]
[[joint]]
kind = "spherical"
body = "holder"
point = [0.0, 0.0, 0.0]
[[joint]]
kind = "spherical"
body = "holder"
point = [0.0, 0.1, 0.1]
[dynamics]
t_end = 3e-3
dt = 1e-3
[output]
vtu_every = 1
[[probe]]
name = "C"
kind = "body"
body = "holder"
"#;

const DRIVER: &str = r#"
[mesh]
element = "brick"
size = [2.0, 0.2, 0.2]
cells = [2, 1, 1]
[material]
model = "neo_hookean"
young_modulus = 1.2e6
poisson_ratio = 0.3
density = 1500.0
[driver]
axis = [0.0, 1.0, 0.0]
point = [0.0, 0.1, 0.1]
rate = 2.0
joints = [[0.0, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.2], [0.0, 0.2, 0.2]]
[dynamics]
t_end = 3e-3
dt = 1e-3
[[probe]]
name = "A"
kind = "position"
point = [2.0, 0.1, 0.1]
"#;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Static,
    Implicit,
    Explicit,
}

fn table(text: &str) -> toml::Table {
    toml::from_str(text).unwrap()
}

/// The base scene for a run kind: static drops `[dynamics]` and the dynamic-only output;
/// explicit takes central differences at a step below the critical one.
fn base(b: Base, k: Kind) -> toml::Table {
    let mut t = match b {
        Base::Solid | Base::Tet | Base::Walled => {
            let mut t = table(&format!("{SOLID}{DYNAMIC}"));
            if b == Base::Tet {
                t["mesh"]["element"] = "ancf_tet".into();
                t["mesh"]["cells"] = toml::Value::try_from([2, 1, 1]).unwrap();
                // a tet mesh's interfaces are not the bricks' (no jump probe between 0 and 1)
                t["probe"].as_array_mut().unwrap().truncate(1);
            }
            if b == Base::Walled {
                t.insert(
                    "container".into(),
                    table("size = [1.0, 0.1, 0.1]\nwalls = [\"x+\"]").into(),
                );
            }
            t
        }
        Base::Fluid => table(FLUID),
        Base::FluidHex8 => {
            let mut t = table(FLUID);
            t["mesh"]["element"] = "hex8".into();
            t["material"]["incompressibility"] = "mixed_constant".into();
            // eps_0 small enough that the stiffening term shows in 3 steps
            t["material"]
                .as_table_mut()
                .unwrap()
                .insert("hourglass_amplitude".into(), 1.0e-6.into());
            t
        }
        Base::Bodies => table(BODIES),
        Base::Driver => table(DRIVER),
    };
    match k {
        Kind::Static => {
            t.remove("dynamics");
            t.remove("probe");
            if let Some(o) = t.get_mut("output").and_then(|o| o.as_table_mut()) {
                o.remove("vtu_every");
            }
            if b == Base::Solid || b == Base::Tet || b == Base::Walled {
                t.insert(
                    "output".into(),
                    table("probes = [[1.0, 0.05, 0.05]]").into(),
                );
            }
            if let Some(c) = t.get_mut("container").and_then(|c| c.as_table_mut()) {
                c.remove("motion");
            }
        }
        Kind::Implicit => {}
        Kind::Explicit => {
            let d = t["dynamics"].as_table_mut().unwrap();
            d.insert("integrator".into(), "central_difference".into());
            d.insert("dt".into(), 1e-6.into());
            d.insert("t_end".into(), 3e-6.into());
        }
    }
    t
}

// ---------------------------------------------------------------------------------------------
// What a run writes

/// What a run leaves: its files (summary.json without its timings) or the error's text.
#[derive(Debug, PartialEq)]
enum Outcome {
    Wrote(Vec<(String, Vec<u8>)>),
    Refused(String),
    Failed(String),
}

fn files(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let name = p.strip_prefix(dir).unwrap().display().to_string();
            let mut bytes = std::fs::read(&p).unwrap();
            if name == "summary.json" {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                let m = v.as_object_mut().unwrap();
                m.retain(|k, _| !(k.contains("time") || k.contains("memory")));
                bytes = v.to_string().into_bytes();
            }
            out.push((name, bytes));
        }
    }
    out.sort();
    out
}

fn outcome(t: &toml::Table, tag: &str) -> Outcome {
    let text = toml::to_string(t).unwrap();
    let scene = match Scene::from_toml(&text) {
        Ok(s) => s,
        Err(e) => return Outcome::Refused(e.to_string()),
    };
    let dir = std::env::temp_dir().join(format!("ancf_scene_fields_{}_{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let res = (|| -> ancf_core::Result<()> {
        let mut f = RunFiles::create(&dir, &scene, "scene")?;
        if scene.dynamics.is_some() {
            // the CLI's path: checkpoints every output.checkpoint_every steps
            let files = std::cell::RefCell::new(f);
            let ck_path = dir.join(ancf_core::checkpoint::FILE_NAME);
            let mut save = |ck: ancf_core::checkpoint::Checkpoint| ck.write(&ck_path);
            let plan = ancf_core::scene::CheckpointPlan {
                every: scene.output.checkpoint_every,
                resume: None,
                save: &mut save,
            };
            let rep = scene
                .run_dynamic_checkpointed(
                    &mut |row| files.borrow_mut().row_with(row),
                    &mut |_| false,
                    Some(plan),
                )
                .map_err(|b| b.error)?;
            files.into_inner().finish_dynamic(&rep)?;
        } else {
            let (rep, sol, model) = scene.run_static()?;
            f.finish_static(&rep, model.mesh(), &sol.e)?;
        }
        Ok(())
    })();
    let out = match res {
        Ok(()) => Outcome::Wrote(files(&dir)),
        Err(e @ ancf_core::AncfError::Scene(_)) => Outcome::Refused(e.to_string()),
        Err(e) => Outcome::Failed(e.to_string()),
    };
    let _ = std::fs::remove_dir_all(&dir);
    out
}

// ---------------------------------------------------------------------------------------------
// The table: every field, the base it matters in and a non-default value

type Edit = fn(&mut toml::Table);

fn v<T: serde::Serialize>(x: T) -> toml::Value {
    toml::Value::try_from(x).unwrap()
}

/// `t[section][key] = value`, the section made if missing (for arrays of tables: the first).
fn set(t: &mut toml::Table, section: &str, key: &str, value: toml::Value) {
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
const COMPOSITE: [&str; 17] = [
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

fn entries() -> Vec<(&'static str, Base, Edit)> {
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
fn named(msg: &str, path: &str) -> bool {
    let parts: Vec<&str> = path.split('.').collect();
    (1..=parts.len()).any(|n| {
        let head = parts[..n].join(".");
        let last = parts[n - 1];
        msg.contains(&head) || (n == parts.len() && msg.contains(last))
    })
}

/// A refusal without its ` (<toml>:line)` citation (an edit moves the lines).
fn uncited(m: &str) -> &str {
    m.split(" (<toml>:").next().unwrap_or(m)
}

// (The last walk's three "known, open" fields are closed: `dynamics.max_iterations` is walked on
// the fluid, whose steps need 4-5 Newton iterations, so a cap of 1 (3 with the Jacobian reuse)
// rejects steps; the fluid's bulk modulus is 1e7, above the mixed form's default k_s = 1e6, below
// which `incompressibility` had no effect (now refused, see
// `a_mixed_form_without_effect_is_refused`); and the nodal force excites the hourglass patterns
// that a 2-cell mesh under gravity alone never shows in 3 steps, so the explicit run's
// `hourglass_modulus` shows; the hex8 base's tiny `hourglass_amplitude` makes the stiffening
// term show, so `hourglass = "linear"` and the amplitude are walked too.)

#[test]
fn the_table_covers_every_spec_field() {
    let mut covered: BTreeSet<String> = entries().iter().map(|e| e.0.to_string()).collect();
    covered.extend(COMPOSITE.iter().map(|s| s.to_string()));
    let spec = spec_fields();
    let missing: Vec<_> = spec.difference(&covered).collect();
    let extra: Vec<_> = covered.difference(&spec).collect();
    assert!(
        missing.is_empty(),
        "spec fields without an entry: {missing:?}"
    );
    assert!(
        extra.is_empty(),
        "entries that are not spec fields: {extra:?}"
    );
}

#[test]
fn every_field_is_used_or_refused_by_every_run_kind() {
    let mut bases = std::collections::HashMap::new();
    let mut report = Vec::new();
    let mut bad = Vec::new();
    for (path, b, edit) in entries() {
        for k in [Kind::Static, Kind::Implicit, Kind::Explicit] {
            let tag = format!("{b:?}_{k:?}");
            let base_out = bases
                .entry(tag.clone())
                .or_insert_with(|| outcome(&base(b, k), &format!("{tag}_base")));
            // every base runs implicitly (a refused base would let all its fields pass as
            // "refused (as its base)": the bodies' base did, with a degenerate inertia)
            if k == Kind::Implicit {
                assert!(
                    !matches!(base_out, Outcome::Refused(_)),
                    "the {b:?} base is refused by an implicit run: {base_out:?}"
                );
            }
            let mut t = base(b, k);
            edit(&mut t);
            let out = outcome(&t, &tag);
            let verdict = match (&out, &*base_out) {
                (Outcome::Refused(m), _) if named(m, path) => "refused",
                // the whole configuration is refused by this run kind (a static run of a
                // fluid, rigid bodies under central differences): nothing is run, nothing
                // ignored
                (Outcome::Refused(m), Outcome::Refused(mb)) if uncited(m) == uncited(mb) => {
                    "refused (as its base)"
                }
                (Outcome::Refused(m), _) => {
                    bad.push(format!(
                        "{path} ({k:?}, {b:?}): refused without naming it: {m}"
                    ));
                    "?"
                }
                (o, ob) if o == ob => {
                    bad.push(format!("{path} ({k:?}, {b:?}): neither used nor refused"));
                    "ignored"
                }
                (Outcome::Failed(_), _) => "used (the run fails)",
                _ => "used",
            };
            if let Outcome::Refused(m) = &out {
                report.push(format!(
                    "{path:40} {k:?}: {verdict}: {}",
                    m.lines().next().unwrap_or("")
                ));
            } else {
                report.push(format!("{path:40} {k:?}: {verdict}"));
            }
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn a_mixed_form_without_effect_is_refused() {
    // k = 1e5 below the default k_s = 1e6: the pressure space drops out
    let mut t = base(Base::Fluid, Kind::Implicit);
    set(&mut t, "material", "bulk_modulus", v(1.0e5));
    let Outcome::Refused(m) = outcome(&t, "mixed_low_k") else {
        panic!("a mixed form at k <= k_s must be refused");
    };
    assert!(
        m.contains("material.incompressibility") && m.contains("material.pressure_stabilization"),
        "{m}"
    );
    // a k_s below k is accepted
    set(&mut t, "material", "pressure_stabilization", v(1.0e4));
    assert!(matches!(outcome(&t, "mixed_low_ks"), Outcome::Wrote(_)));
    // the penalty takes no pressure_stabilization
    set(&mut t, "material", "incompressibility", v("penalty"));
    let Outcome::Refused(m) = outcome(&t, "penalty_ks") else {
        panic!("pressure_stabilization under the penalty must be refused");
    };
    assert!(m.contains("material.pressure_stabilization"), "{m}");
}
