//! The base scenes of the walk (each tiny: a run takes milliseconds; their texts are
//! `tests/data/fields_*.toml`) and the run kinds.

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Base {
    /// Two bricks clamped at X1 = 0 under gravity, a traction and a nodal force.
    Solid,
    /// A solid on a tetrahedral mesh.
    Tet,
    /// The solid as a Mooney-Rivlin law (its `c10`, `c01`).
    Mooney,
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
    /// The solid as two `[[part]]`s of different stiffness tied at X1 = 0.5.
    Parts,
    /// The solid on a grid of planes (`[mesh] grid`: 2 x 2 x 1 cells, none cut out).
    Grid,
}

const SOLID: &str = include_str!("../data/fields_solid.toml");

const DYNAMIC: &str = include_str!("../data/fields_dynamic.toml");

const FLUID: &str = include_str!("../data/fields_fluid.toml");

const BODIES: &str = include_str!("../data/fields_bodies.toml");

const DRIVER: &str = include_str!("../data/fields_driver.toml");

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Static,
    Implicit,
    Explicit,
}

pub fn table(text: &str) -> toml::Table {
    toml::from_str(text).unwrap()
}

/// The base scene for a run kind: static drops `[dynamics]` and the dynamic-only output;
/// explicit takes central differences at a step below the critical one.
pub fn base(b: Base, k: Kind) -> toml::Table {
    let mut t = match b {
        Base::Grid => {
            let mut t = table(&format!("{SOLID}{DYNAMIC}"));
            t["mesh"] = table(
                "element = \"brick\"\ngrid = [[0.0, 0.5, 1.0], [0.0, 0.05, 0.1], [0.0, 0.1]]",
            )
            .into();
            t
        }
        Base::Solid | Base::Tet | Base::Walled | Base::Mooney => {
            let mut t = table(&format!("{SOLID}{DYNAMIC}"));
            if b == Base::Mooney {
                // mu = 2 (c10 + c01) = 3.8e7, kappa = 8.3e7: the neo-Hookean's E = 1e8, nu = 0.3
                t["material"] = table(
                    "model = \"mooney_rivlin\"\nc10 = 1.5e7\nc01 = 4.0e6\nbulk_modulus = 8.3e7\n\
                     density = 1000.0",
                )
                .into();
            }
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
            // the stiffening law, not the default barrier: the barrier does not act in 3 steps
            // of corner ratios ~1 - 1e-8, so `hourglass` and its amplitude would not show
            t["material"]
                .as_table_mut()
                .unwrap()
                .insert("hourglass".into(), "stiffening".into());
            t
        }
        Base::Bodies => table(BODIES),
        Base::Driver => table(DRIVER),
        Base::Parts => {
            let mut t = table(&format!("{SOLID}{DYNAMIC}"));
            let material = t.remove("material").unwrap();
            t.remove("mesh");
            let mut stiff = material.clone();
            stiff["young_modulus"] = 4.0e8.into();
            let part = |name: &str, x0: f64, m: toml::Value| {
                let mut p = table(&format!(
                    "name = \"{name}\"\nmesh = {{ element = \"brick\", size = [0.5, 0.1, 0.1], \
                     cells = [1, 1, 1], origin = [{x0}, 0.0, 0.0] }}"
                ));
                p.insert("material".into(), m);
                toml::Value::Table(p)
            };
            t.insert(
                "part".into(),
                toml::Value::Array(vec![part("left", 0.0, material), part("right", 0.5, stiff)]),
            );
            t.insert(
                "tie".into(),
                toml::Value::Array(vec![table("parts = [\"left\", \"right\"]").into()]),
            );
            // the gradient jump's elements are the one mesh's
            t["probe"].as_array_mut().unwrap().truncate(1);
            t
        }
    };
    match k {
        Kind::Static => {
            t.remove("dynamics");
            t.remove("probe");
            if let Some(o) = t.get_mut("output").and_then(|o| o.as_table_mut()) {
                o.remove("vtu_every");
            }
            if matches!(
                b,
                Base::Solid | Base::Tet | Base::Walled | Base::Mooney | Base::Grid
            ) {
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
