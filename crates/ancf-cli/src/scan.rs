//! `ancf scan`: a scene run over a ladder of values of one scene field (`--set
//! material.bulk_modulus=1e5,1e6,1e7`, any numeric field by its dotted path) and/or of meshes
//! (`--cells 2x1x1,6x6x6`), writing a table of what each run gives and two log-log plots: the
//! largest gradient jump over the run at each `gradient_jump` probe, and the wall time, against
//! the value (or the number of elements). The paper's penalty study (Figs. 22-23: the jump at B
//! and the CPU time against k) and its mesh refinements (Figs. 24-25: the jump at C or D against
//! the number of elements) are
//! ```text
//! ancf scan scenes/sloshing_bricks_plain.toml --set material.bulk_modulus=1e5,1e6,1e7,1e8
//! ancf scan scenes/sloshing_bricks_plain.toml --cells 2x1x1,2x2x2,4x4x4,6x6x6
//! ```
//! (with a `gradient_jump` probe at C, `direction = [1, 0, 0]`, for the mesh ladder: a probe is
//! located from its point on each mesh, so element numbers are dropped). A run that fails (a
//! step rejected down to the smallest step, a scene value out of range) is a row with its
//! status and empty numbers (never a NaN), and the scan goes on; the command fails only when
//! every run failed.

use crate::load;
use crate::plot::{loglog_svg, Point, Series};
use ancf_core::output::probe::interface_pair;
use ancf_core::scene::{ProbeKind, Scene};
use std::path::{Path, PathBuf};

/// The options of `ancf scan`.
#[derive(clap::Args)]
pub(crate) struct ScanArgs {
    scene: PathBuf,
    /// A scene field and its values, `PATH=v1,v2,...` (dotted path into the scene, array
    /// indices as numbers: `material.bulk_modulus=1e5,1e6`,
    /// `container.motion.x.harmonic.amplitude=0.1,0.3`).
    #[arg(long)]
    set: Option<String>,
    /// Meshes (`mesh.cells`), comma separated, e.g. `2x1x1,6x6x6`.
    #[arg(long, value_delimiter = ',')]
    cells: Vec<String>,
    /// End time of every run (default: the scene's `dynamics.t_end`).
    #[arg(long)]
    t_end: Option<f64>,
    /// Step of every run (default: the scene's `dynamics.dt`).
    #[arg(long)]
    dt: Option<f64>,
    #[arg(long, default_value = "out/scan")]
    out: PathBuf,
}

/// `PATH=v1,v2,...` into the path and the values (`ancf run --set` takes them too, one value).
pub(crate) fn parse_set(text: &str) -> Result<(String, Vec<f64>), String> {
    let bad = || {
        format!("--set: {text:?} is not of the form PATH=v1,v2,... (e.g. material.bulk_modulus=1e5,1e6)")
    };
    let (path, values) = text.split_once('=').ok_or_else(bad)?;
    let values: Vec<f64> = values
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    if path.trim().is_empty() || values.is_empty() || !values.iter().all(|v| v.is_finite()) {
        return Err(bad());
    }
    Ok((path.trim().to_string(), values))
}

/// The scene with the field at the dotted `path` set to `value` (an integer where the field
/// holds one), through its JSON form, so every field of every section is reachable and the
/// result is checked like any scene (an unknown field is an error naming it).
fn with_field(scene: &Scene, path: &str, value: f64) -> Result<Scene, String> {
    let mut json: serde_json::Value =
        serde_json::from_str(&scene.to_json().map_err(|e| e.to_string())?)
            .map_err(|e| e.to_string())?;
    set_field(&mut json, path, value)?;
    Scene::from_json(&json.to_string()).map_err(|e| format!("--set {path}={value}: {e}"))
}

/// Set the field at the dotted `path` of a scene's JSON form to `value` (an integer where the
/// field holds one); an optional field left out is added. `ancf run --set` applies its
/// overrides so.
pub(crate) fn set_field(
    json: &mut serde_json::Value,
    path: &str,
    value: f64,
) -> Result<(), String> {
    let at = field_mut(json, path)?;
    let integral = value.fract() == 0.0 && value.abs() < 9e15;
    *at = if at.is_u64() && integral && value >= 0.0 {
        serde_json::Value::from(value as u64)
    } else if at.is_i64() && integral {
        serde_json::Value::from(value as i64)
    } else {
        serde_json::Value::from(value)
    };
    Ok(())
}

/// The field at the dotted `path` of a scene's JSON form (an optional field left out is added
/// as null), for [`set_field`] and `ancf run --set` of a word (`dynamics.linear_solver=direct`).
pub(crate) fn field_mut<'j>(
    json: &'j mut serde_json::Value,
    path: &str,
) -> Result<&'j mut serde_json::Value, String> {
    let keys: Vec<&str> = path.split('.').collect();
    let mut at = json;
    for (i, key) in keys.iter().enumerate() {
        let last = i + 1 == keys.len();
        let here = keys[..=i].join(".");
        at = match at {
            serde_json::Value::Array(a) => {
                let k: usize = key
                    .parse()
                    .map_err(|_| format!("--set: {here}: {key:?} is not an index of an array"))?;
                let n = a.len();
                a.get_mut(k)
                    .ok_or_else(|| format!("--set: {here}: index {k} out of range (length {n})"))?
            }
            serde_json::Value::Object(o) => {
                if last && !o.contains_key(*key) {
                    // an optional field left out of the JSON (e.g. material.bulk_viscosity)
                    o.insert(key.to_string(), serde_json::Value::Null);
                }
                o.get_mut(*key)
                    .ok_or_else(|| format!("--set: {here}: the scene has no such field"))?
            }
            _ => return Err(format!("--set: {here}: the scene has no such field")),
        };
    }
    Ok(at)
}

/// The unit of a scene field by its dotted path (its last name decides; the motion's
/// amplitude and offset are lengths, the container's and bodies' motions being positions),
/// `None` for a count or a ratio.
pub(crate) fn field_unit(path: &str) -> Option<&'static str> {
    let last = path.rsplit('.').find(|k| k.parse::<usize>().is_err())?;
    Some(match last {
        "young_modulus" | "bulk_modulus" | "hourglass_modulus" | "pressure_stabilization" => "Pa",
        "viscosity" | "bulk_viscosity" => "Pa s",
        "density" => "kg/m^3",
        "t_end" | "dt" => "s",
        "phase" => "rad",
        "omega" | "rate" | "angular_velocity" => "rad/s",
        "amplitude" | "offset" | "size" | "origin" | "position" | "point" => "m",
        "gravity" => "m/s^2",
        "velocity" => "m/s",
        "mass" => "kg",
        "traction" => "Pa",
        "force" => "N",
        "damping" => "s",
        _ => return None,
    })
}

/// An axis label: the field and its unit, `material.bulk_modulus (Pa)`.
pub(crate) fn axis_label(path: &str) -> String {
    match field_unit(path) {
        Some(u) => format!("{path} ({u})"),
        None => path.to_string(),
    }
}

/// Numbers as a person reads them: 4 significant digits, `-` for a missing one
/// (`[Some(0.0631), None]` -> `0.06310, -`).
fn plain_numbers(values: &[Option<f64>]) -> String {
    let texts: Vec<String> = values
        .iter()
        .map(|v| v.map_or("-".to_string(), |x| format!("{x:.4e}")))
        .collect();
    texts.join(", ")
}

/// What one run gives: sizes, cost, the largest |F_a - F_b| per jump probe, the final probe
/// values (or the error).
struct Outcome {
    n_elements: usize,
    n_dofs: usize,
    n_reduced: usize,
    steps: usize,
    newton: usize,
    wall: f64,
    jumps: Vec<Option<f64>>,
    finals: Vec<Option<f64>>,
}

/// Run `sc`; its jump maxima and final values are given in the order of the header's
/// `jump_names` and `probe_cols` (None for a probe this run does not have).
fn run_one(sc: &Scene, jump_names: &[String], probe_cols: &[String]) -> Result<Outcome, String> {
    let cols = sc.probe_columns();
    let n_probe = sc.n_probe_values();
    let jump_cols: Vec<Vec<usize>> = jump_names
        .iter()
        .map(|name| {
            (0..n_probe)
                .filter(|&i| cols[i].starts_with(&format!("{name}_dF")))
                .collect()
        })
        .collect();
    let mut jumps = vec![0.0f64; jump_cols.len()];
    let mut last = Vec::new();
    let rep = sc
        .run_dynamic(&mut |_, _, v, _| {
            for (j, c) in jumps.iter_mut().zip(&jump_cols) {
                *j = c.iter().map(|&i| v[i].abs()).fold(*j, f64::max);
            }
            last = v[..n_probe].to_vec();
            Ok(())
        })
        .map_err(|e| e.to_string())?;
    let finals = probe_cols
        .iter()
        .map(|c| cols[..n_probe].iter().position(|x| x == c).map(|i| last[i]))
        .collect();
    let jumps = jumps
        .into_iter()
        .zip(&jump_cols)
        .map(|(j, c)| (!c.is_empty()).then_some(j))
        .collect();
    Ok(Outcome {
        n_elements: sc.build_mesh().map_err(|e| e.to_string())?.n_elements(),
        n_dofs: rep.n_dofs,
        n_reduced: rep.n_reduced,
        steps: rep.steps,
        newton: rep.newton_iterations,
        wall: rep.wall_time_s,
        jumps,
        finals,
    })
}

/// On another mesh, the gradient-jump probes whose point is on no interface of that mesh (or
/// is ambiguous there) are left out of the run, with a note: their columns stay empty.
fn drop_unlocatable(sc: &mut Scene) -> Result<(), String> {
    let mesh = sc.build_mesh().map_err(|e| e.to_string())?;
    let cells = sc.single_mesh("a mesh ladder").map_or([0; 3], |m| m.cells);
    sc.probe.retain(|p| {
        if p.kind != ProbeKind::GradientJump {
            return true;
        }
        let Some(x) = p.point else { return true };
        match interface_pair(&mesh, x, None, p.direction) {
            Ok(_) => true,
            Err(e) => {
                println!(
                    "note: probe {} left out on {}x{}x{} cells: {e}",
                    p.name, cells[0], cells[1], cells[2]
                );
                false
            }
        }
    });
    Ok(())
}

/// `,v` per value (`,` alone for a missing one: the CSV never holds a NaN).
fn cells_of(values: &[Option<f64>]) -> String {
    values
        .iter()
        .map(|v| v.map_or(",".to_string(), |x| format!(",{x:e}")))
        .collect()
}

/// Run the scan; a failure before the runs (bad arguments, a scene that does not parse) leaves
/// `summary.json` with `"status": "failed"`, as `ancf sweep` does.
pub(crate) fn scan(a: ScanArgs) -> Result<(), String> {
    crate::with_failure_summary(&a.scene, &a.out, scan_runs(&a))
}

fn scan_runs(a: &ScanArgs) -> Result<(), String> {
    let (sc, name) = scan_scene(a)?;
    let ladder = Ladder::of(a)?;
    let out = &a.out;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut table = Table::new(&sc, &ladder.field);
    for m in &ladder.meshes {
        scan_mesh(&sc, &ladder, *m, &mut table)?;
    }
    std::fs::write(out.join("scan.csv"), &table.csv).map_err(|e| e.to_string())?;
    let stem = a
        .scene
        .file_stem()
        .map_or(name.clone(), |s| s.to_string_lossy().into_owned());
    let t_end = sc.dynamics.as_ref().map_or(0.0, |d| d.t_end);
    write_plots(out, &stem, t_end, &ladder, &table)?;
    let (failures, runs) = (table.failures, ladder.meshes.len() * ladder.values.len());
    if failures == runs {
        return Err(format!(
            "every run of the scan failed (see {}/scan.csv)",
            out.display()
        ));
    }
    println!(
        "{failures} of {runs} runs failed; wrote {0}/scan.csv, {0}/scan_jump.svg and {0}/scan_time.svg",
        out.display()
    );
    Ok(())
}

/// The scene of the scan: `--t-end` and `--dt` applied, a row every step, no VTU frames (and
/// its name).
fn scan_scene(a: &ScanArgs) -> Result<(Scene, String), String> {
    let (mut sc, name) = load(Some(&a.scene))?;
    let d = sc
        .dynamics
        .as_mut()
        .ok_or("the scene has no [dynamics] section")?;
    if let Some(t) = a.t_end {
        d.t_end = t;
    }
    if let Some(dt) = a.dt {
        d.dt = dt;
    }
    d.output_every = 1;
    sc.output.vtu_every = 0;
    Ok((sc, name))
}

/// What the scan runs: every value of the field on every mesh (`None`: the scene's own).
struct Ladder {
    /// The `--set` path, or `value` without one.
    field: String,
    values: Vec<Option<f64>>,
    meshes: Vec<Option<[usize; 3]>>,
}

impl Ladder {
    /// From `--set` and `--cells` (one of them at least).
    fn of(a: &ScanArgs) -> Result<Self, String> {
        let set = a.set.as_deref().map(parse_set).transpose()?;
        if set.is_none() && a.cells.is_empty() {
            return Err("give --set PATH=v1,v2,... and/or --cells NXxNYxNZ,...".into());
        }
        let meshes = if a.cells.is_empty() {
            vec![None]
        } else {
            a.cells
                .iter()
                .map(|c| crate::sweep::parse_cells(c).map(Some))
                .collect::<Result<_, _>>()?
        };
        let values = match &set {
            Some((_, v)) => v.iter().map(|x| Some(*x)).collect(),
            None => vec![None],
        };
        let field = set.map_or("value".to_string(), |s| s.0);
        Ok(Ladder {
            field,
            values,
            meshes,
        })
    }
}

/// What the scan collects: the table's text and the plots' curves (one per jump probe, and the
/// wall time), and how many runs failed.
struct Table {
    jump_names: Vec<String>,
    probe_cols: Vec<String>,
    csv: String,
    jump_series: Vec<Series>,
    time_series: Vec<Series>,
    failures: usize,
}

impl Table {
    /// The header: the run's sizes and cost, the largest jump per `gradient_jump` probe and the
    /// final value of every probe column.
    fn new(sc: &Scene, field: &str) -> Self {
        let jump_names: Vec<String> = sc
            .probe
            .iter()
            .filter(|p| p.kind == ProbeKind::GradientJump)
            .map(|p| p.name.clone())
            .collect();
        let probe_cols: Vec<String> = sc.probe_columns()[..sc.n_probe_values()].to_vec();
        let csv = format!(
            "cells,{field},n_elements,n_dofs,n_reduced,steps,newton_iterations,wall_time_s,status{}{}\n",
            jump_names.iter().map(|j| format!(",{j}_max_jump")).collect::<String>(),
            probe_cols.iter().map(|c| format!(",{c}_final")).collect::<String>(),
        );
        Table {
            jump_names,
            probe_cols,
            csv,
            jump_series: Vec::new(),
            time_series: Vec::new(),
            failures: 0,
        }
    }

    /// A failed run's row: its status and empty numbers.
    fn failed(&mut self, what: &str, tag: &str, vtext: &str, e: &str) {
        println!("{what}: failed: {e}");
        let status = format!("\"failed: {}\"", e.replace('"', "'"));
        let empty = ",".repeat(self.jump_names.len() + self.probe_cols.len());
        self.failures += 1;
        self.csv += &format!("{tag},{vtext},,,,,,,{status}{empty}\n");
    }

    /// A finished run's row.
    fn finished(&mut self, what: &str, tag: &str, vtext: &str, o: &Outcome) {
        let jumps = if self.jump_names.is_empty() {
            String::new()
        } else {
            format!(
                ", max jump ({}) {}",
                self.jump_names.join(", "),
                plain_numbers(&o.jumps)
            )
        };
        println!(
            "{what}: {} elements, {} steps, {} Newton, {:.3} s{jumps}",
            o.n_elements, o.steps, o.newton, o.wall
        );
        self.csv += &format!(
            "{tag},{vtext},{},{},{},{},{},{:.6},finished{}{}\n",
            o.n_elements,
            o.n_dofs,
            o.n_reduced,
            o.steps,
            o.newton,
            o.wall,
            cells_of(&o.jumps),
            cells_of(&o.finals),
        );
    }

    /// One mesh's points: one curve per jump probe (and per mesh when values are scanned on
    /// several meshes); a mesh ladder alone is one curve over the meshes, against the element
    /// count.
    fn add_curves(&mut self, ladder: &Ladder, tag: &str, jp: Vec<Vec<Point>>, tp: Vec<Point>) {
        let suffix = if ladder.meshes.len() > 1 && ladder.values.len() > 1 {
            format!(" ({tag})")
        } else {
            String::new()
        };
        let add = |series: &mut Vec<Series>, label: String, points: Vec<Point>| match series
            .iter_mut()
            .find(|s| s.label == label)
        {
            Some(s) => s.points.extend(points),
            None => series.push(Series { label, points }),
        };
        for (n, p) in self.jump_names.iter().zip(jp) {
            add(&mut self.jump_series, format!("{n}{suffix}"), p);
        }
        add(&mut self.time_series, format!("wall time{suffix}"), tp);
    }
}

/// The scene of one run: the value `v` in the ladder's field, the mesh `m` (its probes located
/// again: element numbers dropped, jump probes off that mesh's interfaces left out).
/// `Ok(Err(e))`: a value its field's rules refuse, that run's failure; `Err`: the command's
/// error (a path that names no field).
fn run_scene(
    sc: &Scene,
    field: &str,
    v: Option<f64>,
    m: Option<[usize; 3]>,
) -> Result<Result<Scene, String>, String> {
    let prepared = match v {
        Some(x) => with_field(sc, field, x),
        None => Ok(sc.clone()),
    };
    let mut run_scene = match prepared {
        Ok(s) => s,
        // a path the scene does not have (a section's field, or a parameter the material's
        // model does not take) is the scan's error, not a failed run
        Err(e) if e.contains("is not a field of") || e.contains("is not a parameter of model") => {
            return Err(e)
        }
        Err(e) => return Ok(Err(e)),
    };
    if let Some(cells) = m {
        let now = run_scene
            .single_mesh("ancf scan --cells")
            .map_err(|e| e.to_string())?
            .cells;
        if now != cells {
            run_scene = run_scene.on_cells(cells);
            drop_unlocatable(&mut run_scene)?;
        }
    }
    Ok(Ok(run_scene))
}

/// Every value of the ladder on the mesh `m`: a row each, and the mesh's curves.
fn scan_mesh(
    sc: &Scene,
    ladder: &Ladder,
    m: Option<[usize; 3]>,
    table: &mut Table,
) -> Result<(), String> {
    let field = &ladder.field;
    let tag = m.map_or("scene".to_string(), |m| {
        format!("{}x{}x{}", m[0], m[1], m[2])
    });
    let mut jp: Vec<Vec<Point>> = table.jump_names.iter().map(|_| Vec::new()).collect();
    let mut tp = Vec::new();
    for v in &ladder.values {
        let unit = field_unit(field).map_or(String::new(), |u| format!(" {u}"));
        let what = match v {
            Some(x) => format!("cells {tag}, {field} = {x:e}{unit}"),
            None => format!("cells {tag}"),
        };
        let vtext = v.map_or(String::new(), |x| format!("{x:e}"));
        let run_scene = match run_scene(sc, field, *v, m)? {
            Ok(s) => s,
            Err(e) => {
                table.failed(&what, &tag, &vtext, &e);
                continue;
            }
        };
        match run_one(&run_scene, &table.jump_names, &table.probe_cols) {
            Ok(o) => {
                table.finished(&what, &tag, &vtext, &o);
                let x = v.unwrap_or(o.n_elements as f64);
                let label = v.map_or(tag.clone(), |_| String::new());
                for (p, j) in jp.iter_mut().zip(&o.jumps) {
                    if let Some(y) = *j {
                        p.push(Point {
                            x,
                            y,
                            label: label.clone(),
                        });
                    }
                }
                tp.push(Point {
                    x,
                    y: o.wall,
                    label,
                });
            }
            Err(e) => table.failed(&what, &tag, &vtext, &e),
        }
    }
    table.add_curves(ladder, &tag, jp, tp);
    Ok(())
}

/// The two log-log plots: the largest jump and the wall time against the value (or the number
/// of elements).
fn write_plots(
    out: &Path,
    stem: &str,
    t_end: f64,
    ladder: &Ladder,
    table: &Table,
) -> Result<(), String> {
    let xlabel = if ladder.values.len() > 1 {
        axis_label(&ladder.field)
    } else {
        "number of elements".into()
    };
    let svg = loglog_svg(
        &table.jump_series,
        &format!("{stem}: gradient jump over {t_end} s"),
        &xlabel,
        "max |F_a - F_b| over the run (-)",
    );
    std::fs::write(out.join("scan_jump.svg"), svg).map_err(|e| e.to_string())?;
    let svg = loglog_svg(
        &table.time_series,
        &format!("{stem}: wall time of {t_end} s"),
        &xlabel,
        "wall time (s)",
    );
    std::fs::write(out.join("scan_time.svg"), svg).map_err(|e| e.to_string())
}
