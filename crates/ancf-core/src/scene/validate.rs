//! Checks of a parsed scene that need no mesh: every number finite (NaN and infinity are
//! rejected with the field's path, e.g. `body[0] (holder).velocity[1]`), sizes positive, cell
//! counts at least 1; and the parse errors' wording (the field's path instead of a position in
//! a JSON text the user never wrote, no internal struct names). Range checks that need the
//! built parts (a point inside the mesh, a material's admissible constants) stay in
//! [`super::build`].

use super::spec::{DriveSpec, InertiaSpec, MeshSpec, Scene};
use crate::error::{AncfError, Result};

/// `<path> <msg>` (msg: `must be <rule>, got <value>`, or another phrase about the field).
fn fail(path: &str, msg: String) -> AncfError {
    AncfError::Scene(format!("{path} {msg}"))
}

/// `x` finite, or an error naming `path`.
fn finite(path: &str, x: f64) -> Result<()> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(fail(path, format!("must be a finite number, got {x}")))
    }
}

/// Every component of `v` finite (the error names the component: `path[i]`).
fn finite_all(path: &str, v: &[f64]) -> Result<()> {
    for (i, x) in v.iter().enumerate() {
        finite(&format!("{path}[{i}]"), *x)?;
    }
    Ok(())
}

fn finite_opt(path: &str, v: &Option<[f64; 3]>) -> Result<()> {
    v.as_ref().map_or(Ok(()), |v| finite_all(path, v))
}

/// The mesh's box: finite origin, positive finite edge lengths, at least one cell each way and
/// at most [`MAX_CELLS`] in all.
fn mesh(pre: &str, m: &MeshSpec) -> Result<()> {
    if let Some(g) = &m.grid {
        grid(pre, m, g)?;
    }
    for (i, v) in m.voids.iter().enumerate() {
        finite_all(&format!("{pre}mesh.voids[{i}].min"), &v.min)?;
        finite_all(&format!("{pre}mesh.voids[{i}].max"), &v.max)?;
        if let Some(d) = (0..3).find(|&d| v.max[d] <= v.min[d]) {
            return Err(fail(
                &format!("{pre}mesh.voids[{i}].max[{d}]"),
                format!("must exceed min[{d}] = {}, got {}", v.min[d], v.max[d]),
            ));
        }
    }
    for (i, x) in m.size.iter().enumerate() {
        // NaN fails `> 0.0` too
        if !(x.is_finite() && *x > 0.0) {
            return Err(fail(
                &format!("{pre}mesh.size[{i}]"),
                format!("must be a positive length (box edge, m), got {x}"),
            ));
        }
    }
    for (i, n) in m.cells.iter().enumerate() {
        if *n == 0 {
            return Err(fail(
                &format!("{pre}mesh.cells[{i}]"),
                "must be a positive integer, got 0".into(),
            ));
        }
    }
    // the mesh's arrays are sized from the cells: checked before anything is allocated
    let n_cells = m.cells.iter().try_fold(1usize, |a, &n| a.checked_mul(n));
    match n_cells {
        Some(n) if n <= MAX_CELLS => {}
        _ => {
            let total: f64 = m.cells.iter().map(|&n| n as f64).product();
            return Err(fail(
                &format!("{pre}mesh.cells"),
                format!(
                    "must make at most {MAX_CELLS:.0e} cells, got {:?} = {total:.3e} cells (the element matrices of a brick alone take 74 kB each: {:.1e} GB)",
                    m.cells,
                    total * 96.0 * 96.0 * 8.0 / 1e9
                ),
            ));
        }
    }
    finite_all(&format!("{pre}mesh.origin"), &m.origin)
}

/// A grid's node planes: at least two per direction, finite, strictly increasing; `size`,
/// `cells` and `origin` (set from it when left out) agree with it.
fn grid(pre: &str, m: &MeshSpec, g: &[Vec<f64>; 3]) -> Result<()> {
    for (d, l) in g.iter().enumerate() {
        if l.len() < 2 {
            return Err(fail(
                &format!("{pre}mesh.grid[{d}]"),
                format!("must hold at least two node planes, got {}", l.len()),
            ));
        }
        finite_all(&format!("{pre}mesh.grid[{d}]"), l)?;
        if let Some(k) = (1..l.len()).find(|&k| l[k] <= l[k - 1]) {
            return Err(fail(
                &format!("{pre}mesh.grid[{d}][{k}]"),
                format!(
                    "must exceed the plane before it ({}), got {}",
                    l[k - 1],
                    l[k]
                ),
            ));
        }
        let (n, size, origin) = (l.len() - 1, l[l.len() - 1] - l[0], l[0]);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        if m.cells[d] != n {
            return Err(fail(
                &format!("{pre}mesh.cells[{d}]"),
                format!(
                    "must be the grid's {n} cells (mesh.grid sets it: leave it out), got {}",
                    m.cells[d]
                ),
            ));
        }
        if !close(m.size[d], size) || !close(m.origin[d], origin) {
            return Err(fail(
                &format!("{pre}mesh.size[{d}]"),
                format!(
                    "and origin[{d}] must be the grid's {size} and {origin} (mesh.grid sets them: leave them out), got {} and {}",
                    m.size[d], m.origin[d]
                ),
            ));
        }
    }
    Ok(())
}

/// The most cells a scene's box mesh may have: 10^7 bricks would need ~0.7 TB for their
/// element matrices alone, far beyond any machine this runs on, so larger counts are typos
/// (and would overflow or abort in the allocator instead of giving an error).
const MAX_CELLS: usize = 10_000_000;

fn drive(path: &str, d: &DriveSpec) -> Result<()> {
    match d {
        DriveSpec::Rate(r) => finite(&format!("{path}.rate"), *r),
        DriveSpec::Polynomial(c) => finite_all(&format!("{path}.polynomial"), c),
        DriveSpec::Harmonic {
            amplitude,
            omega,
            phase,
            offset,
        } => {
            finite(&format!("{path}.harmonic.amplitude"), *amplitude)?;
            finite(&format!("{path}.harmonic.omega"), *omega)?;
            finite(&format!("{path}.harmonic.phase"), *phase)?;
            finite(&format!("{path}.harmonic.offset"), *offset)
        }
        DriveSpec::Table { t, v } => {
            finite_all(&format!("{path}.table.t"), t)?;
            finite_all(&format!("{path}.table.v"), v)
        }
    }
}

/// Bodies, joints and probes: the names in the paths are those of the build's errors
/// (`body[0] (holder)`, `joint[1] (spherical holder)`, `probe[0] (A)`).
fn multibody(s: &Scene) -> Result<()> {
    for (k, b) in s.body.iter().enumerate() {
        let p = format!("body[{k}] ({})", b.name);
        finite(&format!("{p}.mass"), b.mass)?;
        match &b.inertia {
            Some(InertiaSpec::Principal(d)) => finite_all(&format!("{p}.inertia"), d)?,
            Some(InertiaSpec::Tensor(t)) => {
                for (i, row) in t.iter().enumerate() {
                    finite_all(&format!("{p}.inertia[{i}]"), row)?;
                }
            }
            None => {}
        }
        finite_opt(&format!("{p}.size"), &b.size)?;
        finite_all(&format!("{p}.position"), &b.position)?;
        if let Some(r) = &b.orientation {
            for (i, row) in r.iter().enumerate() {
                finite_all(&format!("{p}.orientation[{i}]"), row)?;
            }
        }
        finite_opt(&format!("{p}.velocity"), &b.velocity)?;
        finite_opt(&format!("{p}.angular_velocity"), &b.angular_velocity)?;
    }
    for (k, j) in s.joint.iter().enumerate() {
        let p = format!("joint[{k}] ({} {})", j.kind.name(), j.body);
        finite_opt(&format!("{p}.point"), &j.point)?;
        finite_opt(&format!("{p}.axis"), &j.axis)?;
        if let Some(d) = &j.drive {
            drive(&format!("{p}.drive"), d)?;
        }
    }
    for (k, pr) in s.probe.iter().enumerate() {
        let p = format!("probe[{k}] ({})", pr.name);
        finite_opt(&format!("{p}.point"), &pr.point)?;
        finite_opt(&format!("{p}.direction"), &pr.direction)?;
    }
    Ok(())
}

/// The container's box and motion.
fn container(c: &super::spec::ContainerSpec) -> Result<()> {
    for (i, x) in c.size.iter().enumerate() {
        if !(x.is_finite() && *x > 0.0) {
            return Err(fail(
                &format!("container.size[{i}]"),
                format!("must be a positive length (m), got {x}"),
            ));
        }
    }
    finite_opt("container.origin", &c.origin)?;
    for (axis, d) in [("x", &c.motion.x), ("y", &c.motion.y), ("z", &c.motion.z)] {
        if let Some(d) = d {
            drive(&format!("container.motion.{axis}"), d)?;
        }
    }
    Ok(())
}

/// Check every number of the scene (see the module doc); the first offending field is named.
pub fn validate(s: &Scene) -> Result<()> {
    let views = s.part_views()?;
    for v in &views {
        mesh(&v.prefix, v.mesh)?;
    }
    parts(s)?;
    if let Some(c) = &s.container {
        container(c)?;
    }
    for v in &views {
        for (name, x) in v.material.numbers() {
            finite(&format!("{}material.{name}", v.prefix), x)?;
        }
    }
    for (i, c) in s.clamp.iter().enumerate() {
        finite(&format!("clamp[{i}].value"), c.value)?;
    }
    finite_opt("loads.gravity", &s.loads.gravity)?;
    for (i, t) in s.loads.traction.iter().enumerate() {
        finite(&format!("loads.traction[{i}].value"), t.value)?;
        finite_all(&format!("loads.traction[{i}].traction"), &t.traction)?;
    }
    for (i, n) in s.loads.nodal.iter().enumerate() {
        finite_all(&format!("loads.nodal[{i}].force"), &n.force)?;
    }
    finite("static.tolerance", s.statics.tolerance)?;
    ranges(s)?;
    for (i, p) in s.output.probes.iter().enumerate() {
        finite_all(&format!("output.probes[{i}]"), p)?;
    }
    if let Some(d) = &s.dynamics {
        finite("dynamics.t_end", d.t_end)?;
        finite("dynamics.dt", d.dt)?;
        finite("dynamics.rho_inf", d.rho_inf)?;
        finite("dynamics.tolerance", d.tolerance)?;
    }
    if let Some(d) = &s.driver {
        finite_all("driver.axis", &d.axis)?;
        finite_all("driver.point", &d.point)?;
        finite("driver.rate", d.rate)?;
        for (k, j) in d.joints.iter().enumerate() {
            finite_all(&format!("driver.joints[{k}]"), j)?;
        }
    }
    multibody(s)?;
    unused(s)
}

/// The ranges that need no mesh: axes, counts, tolerances, the `[dynamics]` settings (the
/// rules of [`crate::dynamics::DynamicOptions::validate`], so Python's `Model.simulate`
/// refuses what a scene refuses) and the material's constants (its law built, as the run
/// builds it).
fn ranges(s: &Scene) -> Result<()> {
    for v in s.part_views()? {
        let (m, pre) = (v.mesh, &v.prefix);
        if m.element.is_tet() && m.tets_per_cell != 5 && m.tets_per_cell != 6 {
            return Err(fail(
                &format!("{pre}mesh.tets_per_cell"),
                format!("must be 5 or 6, got {}", m.tets_per_cell),
            ));
        }
        if m.quadrature == Some(0) {
            return Err(fail(
                &format!("{pre}mesh.quadrature"),
                "must be a positive integer, got 0".into(),
            ));
        }
    }
    let axis = |path: String, a: usize| {
        if a > 2 {
            Err(fail(&path, format!("must be 0, 1 or 2, got {a}")))
        } else {
            Ok(())
        }
    };
    for (i, c) in s.clamp.iter().enumerate() {
        axis(format!("clamp[{i}].axis"), c.axis)?;
    }
    for (i, t) in s.loads.traction.iter().enumerate() {
        axis(format!("loads.traction[{i}].axis"), t.axis)?;
    }
    let st = &s.statics;
    for (name, n) in [
        ("static.load_steps", st.load_steps),
        ("static.max_iterations", st.max_iterations),
    ] {
        if n == 0 {
            return Err(fail(name, "must be a positive integer, got 0".into()));
        }
    }
    if !(st.tolerance > 0.0 && st.tolerance < 1.0) {
        return Err(fail(
            "static.tolerance",
            format!("must lie in (0, 1), got {}", st.tolerance),
        ));
    }
    if let Some(d) = &s.dynamics {
        if d.output_every == 0 {
            return Err(fail(
                "dynamics.output_every",
                "must be a positive integer, got 0".into(),
            ));
        }
        let o = crate::dynamics::DynamicOptions {
            dt: d.dt,
            t_end: d.t_end,
            rho_inf: d.rho_inf,
            tolerance: d.tolerance,
            max_iterations: d.max_iterations,
            ..Default::default()
        };
        o.validate_named("dynamics.")
            .map_err(|e| super::build::field("dynamics", e))?;
    }
    for v in s.part_views()? {
        super::build::material_law(s, &v)?;
    }
    Ok(())
}

/// The `[[part]]` names (non-empty, distinct), the ties' and the probes' and container's part
/// names (existing; two distinct parts per tie).
fn parts(s: &Scene) -> Result<()> {
    for (i, p) in s.part.iter().enumerate() {
        if p.name.is_empty() {
            return Err(fail(&format!("part[{i}].name"), "must not be empty".into()));
        }
        if let Some(j) = s.part[..i].iter().position(|q| q.name == p.name) {
            return Err(fail(
                &format!("part[{i}].name"),
                format!("must be unique, got {:?} (also part[{j}])", p.name),
            ));
        }
    }
    let names = || {
        s.part
            .iter()
            .map(|p| format!("{:?}", p.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let known = |path: &str, name: &str| -> Result<()> {
        if s.part.is_empty() {
            return Err(fail(path, "is for scenes of [[part]] entries".into()));
        }
        if s.part_index(name).is_none() {
            return Err(fail(
                path,
                format!("must name a part ({}), got {name:?}", names()),
            ));
        }
        Ok(())
    };
    for (k, t) in s.tie.iter().enumerate() {
        for (j, n) in t.parts.iter().enumerate() {
            known(&format!("tie[{k}].parts[{j}]"), n)?;
        }
        if t.parts[0] == t.parts[1] {
            return Err(fail(
                &format!("tie[{k}].parts"),
                format!("must name two different parts, got {:?} twice", t.parts[0]),
            ));
        }
    }
    for (k, p) in s.probe.iter().enumerate() {
        if let Some(n) = &p.part {
            known(&format!("probe[{k}] ({}).part", p.name), n)?;
        }
    }
    if let Some(c) = &s.container {
        if let Some(b) = &c.body {
            if !s.body.iter().any(|x| &x.name == b) {
                let names: Vec<String> = s.body.iter().map(|x| format!("{:?}", x.name)).collect();
                return Err(fail(
                    "container.body",
                    format!("must name a [[body]] ({}), got {b:?}", names.join(", ")),
                ));
            }
            let m = &c.motion;
            if m.x.is_some() || m.y.is_some() || m.z.is_some() {
                return Err(fail(
                    "container.motion",
                    "is for a container without a body: a container carried by a body moves \
                     with it"
                        .into(),
                ));
            }
        }
        match &c.part {
            Some(n) => known("container.part", n)?,
            None if s.part.len() > 1 => {
                return Err(fail(
                    "container.part",
                    format!("is required with several parts: one of {}", names()),
                ))
            }
            None => {}
        }
    }
    Ok(())
}

/// A field the run kind does not use is refused, naming the field and why (issue 21: nothing
/// a user writes is silently ignored). A field at its default is harmless (the run is the
/// same as without it), so only set values are refused.
fn unused(s: &Scene) -> Result<()> {
    let refuse = |path: &str, why: &str| Err(AncfError::Scene(format!("{path} {why}")));
    for v in s.part_views()? {
        let m = v.mesh;
        if !m.element.is_tet() && m.tets_per_cell != 5 {
            return refuse(
                &format!("{}mesh.tets_per_cell", v.prefix),
                &format!(
                    "is for tetrahedral elements only, the mesh is {:?}",
                    m.element.name()
                ),
            );
        }
    }
    for (k, p) in s.probe.iter().enumerate() {
        use super::spec::ProbeKind as K;
        let name = format!("probe[{k}] ({})", p.name);
        let kind = p.kind.name();
        let takes = |f: &str| match f {
            "elements" | "direction" => p.kind == K::GradientJump,
            "body" => p.kind == K::Body,
            _ => true,
        };
        for (f, given) in [
            ("elements", p.elements.is_some()),
            ("direction", p.direction.is_some()),
            ("body", p.body.is_some()),
        ] {
            if given && !takes(f) {
                return refuse(
                    &format!("{name}.{f}"),
                    &format!("is not used by a {kind:?} probe"),
                );
            }
        }
    }
    let Some(d) = &s.dynamics else {
        // a static run: one solve of the equilibrium, no time
        let why = "is not used by a static run (no [dynamics] section)";
        if s.driver.is_some() {
            return refuse("driver", &format!("{why}: it prescribes a motion in time"));
        }
        if !s.body.is_empty() {
            return refuse(
                "body",
                &format!("{why}: rigid bodies run in dynamic runs only"),
            );
        }
        if !s.joint.is_empty() {
            return refuse("joint", &format!("{why}: joints run in dynamic runs only"));
        }
        if s.loads.scale.is_some() {
            return refuse(
                "loads.scale",
                &format!("{why}: it is the loads' history in time (a static run ramps them in load_steps)"),
            );
        }
        if !s.probe.is_empty() {
            return refuse(
                "probe",
                &format!("{why}: a static run reports the displacement at output.probes"),
            );
        }
        if s.output.vtu_every != 0 {
            return refuse(
                "output.vtu_every",
                &format!("{why}: a static run writes its one deformed state"),
            );
        }
        if s.output.checkpoint_every != 0 {
            return refuse(
                "output.checkpoint_every",
                &format!("{why}: a static solve has no steps to continue from"),
            );
        }
        if let Some(c) = &s.container {
            let mo = &c.motion;
            if mo.x.is_some() || mo.y.is_some() || mo.z.is_some() {
                return refuse(
                    "container.motion",
                    &format!("{why}: the walls stand at their t = 0 place"),
                );
            }
        }
        if let Some(k) = s.clamp.iter().position(|c| c.motion.is_some()) {
            let path = format!("clamp[{k}].motion");
            return refuse(&path, &format!("{why}: the clamp holds its t = 0 place"));
        }
        for v in s.part_views()? {
            if let Some((name, rest)) = v.material.params().static_refusal(why) {
                return refuse(&format!("{}material.{name}", v.prefix), &rest);
            }
        }
        return Ok(());
    };
    // a dynamic run
    let st = &s.statics;
    let def = super::spec::StaticSpec::default();
    for (f, set) in [
        ("load_steps", st.load_steps != def.load_steps),
        ("max_iterations", st.max_iterations != def.max_iterations),
        ("tolerance", st.tolerance != def.tolerance),
    ] {
        if set {
            return refuse(
                &format!("static.{f}"),
                "is not used by a dynamic run (the step's Newton settings are in [dynamics])",
            );
        }
    }
    if !s.output.probes.is_empty() {
        return refuse(
            "output.probes",
            "is not used by a dynamic run (it records the [[probe]]s; output.probes are a static run's)",
        );
    }
    // (output.vtu_subdivisions with vtu_every = 0 is not refused: sweeps, scans and Python's
    // with_dynamics switch the frames off on a scene that has them)
    if d.integrator == super::spec::IntegratorKind::CentralDifference {
        if !s.body.is_empty() {
            return refuse(
                "dynamics.integrator",
                "= \"central_difference\" does not handle rigid bodies (the augmented system); \
                 use \"generalized_alpha\"",
            );
        }
        let why = "is not used by the explicit integrator \"central_difference\" (no Newton iteration, no damping parameter)";
        for (f, set) in [
            ("rho_inf", d.rho_inf != 0.8),
            ("tolerance", d.tolerance != 1e-10),
            ("max_iterations", d.max_iterations != 12),
            ("linear_solver", d.linear_solver != Default::default()),
            ("symmetric_iteration_matrix", !d.symmetric_iteration_matrix),
        ] {
            if set {
                return refuse(&format!("dynamics.{f}"), why);
            }
        }
    }
    Ok(())
}

/// A serde message without the internal type names (`expected struct MeshSpec` -> `expected a
/// table`; `untagged enum InertiaSpec` -> what the field takes).
pub(crate) fn clean_message(msg: &str) -> String {
    let mut out = msg.replace(
        "data did not match any variant of untagged enum InertiaSpec",
        "expected principal moments [I1, I2, I3] or a 3x3 tensor",
    );
    for (kind, word) in [("struct ", "a table"), ("enum ", "a table")] {
        while let Some(i) = out.find(&format!("expected {kind}")) {
            let start = i + "expected ".len();
            let name_end = out[start + kind.len()..]
                .find(|c: char| !c.is_alphanumeric() && c != '_')
                .map_or(out.len(), |e| start + kind.len() + e);
            out.replace_range(start..name_end, word);
        }
    }
    out
}

/// A JSON scene parsed with the failing field's path in the error. A text on one line (what the
/// Python `Scene.from_dict` sends) gets no "line 1 column N"; NaN and infinity (which JSON does
/// not have, and Python's `json.dumps` writes as `NaN` / `Infinity`) are named as such.
pub(crate) fn from_json(text: &str) -> Result<Scene> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let res: std::result::Result<Scene, _> = serde_path_to_error::deserialize(de);
    let err = match res {
        Ok(mut s) => {
            s.resolve_grids();
            return Ok(s);
        }
        Err(e) => e,
    };
    let path = super::locate::path_string(err.path());
    let inner = err.into_inner();
    let (line, col) = (inner.line(), inner.column());
    let mut msg = inner.to_string();
    let one_line = !text.trim_end().contains('\n');
    if one_line {
        let tail = format!(" at line {line} column {col}");
        if let Some(stripped) = msg.strip_suffix(&tail) {
            msg = stripped.to_string();
        }
    }
    if inner.is_syntax() && line >= 1 {
        // the offending token: just before the reported column of its line
        let l = text.lines().nth(line - 1).unwrap_or("").as_bytes();
        let (lo, hi) = (col.saturating_sub(12).min(l.len()), (col + 3).min(l.len()));
        let near = String::from_utf8_lossy(&l[lo..hi]);
        if near.contains("NaN") || near.contains("Inf") {
            msg = "must be a finite number, got NaN or infinity".into();
        }
    }
    Err(AncfError::Scene(super::locate::user_words(&path, &msg)))
}
