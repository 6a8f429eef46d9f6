//! Shared helpers for the integration tests.
#![allow(dead_code)]

use ancf_core::{
    ElementKind, Material, Mesh, Model, NeoHookean, SaintVenantKirchhoff, StaticOptions,
    StaticProblem, StaticSolution,
};
use nalgebra::{Matrix3, Unit, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::f64::consts::PI;
use std::sync::Arc;

/// Every element kind: a new kind joins the battery by being listed here.
pub const ALL_KINDS: &[ElementKind] = &ElementKind::ALL;

pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

pub fn materials() -> Vec<(&'static str, Arc<dyn Material>)> {
    vec![
        (
            "svk",
            Arc::new(SaintVenantKirchhoff::new(1.0e6, 0.3, 1000.0).unwrap()),
        ),
        (
            "neo_hookean",
            Arc::new(NeoHookean::new(1.0e6, 0.3, 1000.0).unwrap()),
        ),
    ]
}

/// A box of ANCF bricks (`Brick3843`, corner at the origin) of `size` on `cells`, and its model.
pub fn bar(size: [f64; 3], cells: [usize; 3], mat: Arc<dyn Material>) -> (Arc<Mesh>, Model) {
    bar_at(size, cells, [0.0; 3], mat)
}

/// [`bar`] with its corner at `origin`.
pub fn bar_at(
    size: [f64; 3],
    cells: [usize; 3],
    origin: [f64; 3],
    mat: Arc<dyn Material>,
) -> (Arc<Mesh>, Model) {
    let mesh = Arc::new(Mesh::box_mesh(size, cells, ElementKind::Brick3843, origin).unwrap());
    let m = Model::new(mesh.clone(), mat).unwrap();
    (mesh, m)
}

/// The paper's soft solid, Saint Venant-Kirchhoff: E = 1.2 MPa, nu = 0.3, rho = 1500 kg/m^3.
pub fn paper_svk() -> Arc<dyn Material> {
    Arc::new(SaintVenantKirchhoff::new(1.2e6, 0.3, 1500.0).unwrap())
}

/// The paper's soft solid as a neo-Hookean one (E = 1.2 MPa, nu = 0.3, rho = 1500 kg/m^3).
pub fn paper_neo_hookean() -> Arc<dyn Material> {
    Arc::new(NeoHookean::new(1.2e6, 0.3, 1500.0).unwrap())
}

/// The static solution of `m` (default options) under `forces`, the DOF `fixed_dofs` held at
/// their reference values.
pub fn solve_fixed(m: &Model, fixed_dofs: Vec<usize>, forces: Vec<f64>) -> StaticSolution {
    m.solve_static(
        &StaticProblem {
            fixed_dofs,
            forces: Some(forces),
            ..Default::default()
        },
        &StaticOptions::default(),
    )
    .unwrap()
}

pub fn model(mesh: Mesh, mat: Arc<dyn Material>) -> Model {
    Model::new(Arc::new(mesh), mat).unwrap()
}

/// Rotation by `angle` about `axis`.
pub fn rotation(axis: [f64; 3], angle: f64) -> Matrix3<f64> {
    *nalgebra::Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::from(axis)), angle).matrix()
}

/// Apply `r -> A r + c` to a state (positions and gradients of every node).
pub fn affine_state(mesh: &Mesh, base: &[f64], a: &Matrix3<f64>, c: [f64; 3]) -> Vec<f64> {
    let dpn = mesh.dofs_per_node();
    let mut e = base.to_vec();
    for n in 0..mesh.n_nodes() {
        for slot in 0..dpn / 3 {
            let o = n * dpn + 3 * slot;
            let v = a * Vector3::new(base[o], base[o + 1], base[o + 2]);
            for i in 0..3 {
                e[o + i] = v[i] + if slot == 0 { c[i] } else { 0.0 };
            }
        }
    }
    e
}

/// The reference state plus a random perturbation of relative size `amp`.
pub fn random_state(mesh: &Mesh, amp: f64, seed: u64) -> Vec<f64> {
    let mut r = rng(seed);
    // positions perturbed relative to the smallest extent of the mesh (keeps elements uninverted)
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for x in mesh.nodes() {
        for d in 0..3 {
            lo[d] = lo[d].min(x[d]);
            hi[d] = hi[d].max(x[d]);
        }
    }
    let scale = (0..3).map(|d| hi[d] - lo[d]).fold(f64::INFINITY, f64::min);
    let dpn = mesh.dofs_per_node();
    mesh.reference_state()
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let s = if i % dpn < 3 { scale } else { 1.0 };
            v + amp * s * (r.random::<f64>() * 2.0 - 1.0)
        })
        .collect()
}

/// The text of the shipped scene `scenes/<name>.toml`.
pub fn shipped(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../scenes/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The rows a dynamic scene run hands out: (t, probe values).
pub type Rows = Vec<(f64, Vec<f64>)>;

/// Run a dynamic scene: (columns, rows of (t, values), report).
pub fn run_scene(
    s: &ancf_core::scene::Scene,
) -> (Vec<String>, Rows, ancf_core::scene::DynamicReport) {
    let mut rows = Vec::new();
    let rep = s
        .run_dynamic(&mut |_, t, v, _| {
            rows.push((t, v.to_vec()));
            Ok(())
        })
        .unwrap();
    (s.probe_columns(), rows, rep)
}

/// The index of column `name` (panics naming the columns when there is none).
pub fn col(cols: &[String], name: &str) -> usize {
    cols.iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {cols:?}"))
}

/// The columns of the energy budget: (kinetic, strain_energy, external_work, dissipated,
/// wall_work).
pub fn energy_columns(cols: &[String]) -> [usize; 5] {
    [
        "kinetic",
        "strain_energy",
        "external_work",
        "dissipated",
        "wall_work",
    ]
    .map(|c| col(cols, c))
}

/// The paper's soft SVK cantilever clamped at X1 = 0 (`tests/data/soft_cantilever.toml`, 1 x 0.2
/// x 0.2 m on 4 bricks) on `size` and `cells`, followed by the sections `rest`.
pub fn soft_cantilever(size: [f64; 3], cells: [usize; 3], rest: &str) -> String {
    include_str!("../data/soft_cantilever.toml")
        .replace("size = [1.0, 0.2, 0.2]", &format!("size = {size:?}"))
        .replace("cells = [4, 1, 1]", &format!("cells = {cells:?}"))
        + rest
}

/// The hex8 water cube (1 m, `n^3` cells, open tank, `bulk_modulus = {K}` in the `e` format,
/// gravity `-{G}`) with the volumetric `[material]` lines `volumetric`: the text of
/// `tests/data/water_cube_hex8.toml` with its `{..}` slots filled.
pub fn water_cube_hex8(n: usize, k: f64, g: f64, volumetric: &str) -> String {
    include_str!("../data/water_cube_hex8.toml")
        .replace("{n}", &n.to_string())
        .replace("{K}", &format!("{k:e}"))
        .replace("{G}", &g.to_string())
        .replace("{volumetric}", volumetric)
}

/// The swirl `v1 = A sin(pi X1) cos(pi X3)`, `v3 = -A cos(pi X1) sin(pi X3)` (stream function
/// `A sin(pi X1) sin(pi X3) / pi`) as nodal position and gradient rates: divergence-free, and
/// on every wall of the unit box `v . n = 0` with zero shear stress `mu (dv_t/dn + dv_n/dt)`,
/// so it satisfies the slip walls exactly.
pub fn swirl(m: &Model, a: f64) -> Vec<f64> {
    let dpn = m.mesh().dofs_per_node();
    let mut v = vec![0.0; m.n_dofs()];
    for (n, x) in m.mesh().nodes().iter().enumerate() {
        let (s1, c1, s3, c3) = (
            (PI * x[0]).sin(),
            (PI * x[0]).cos(),
            (PI * x[2]).sin(),
            (PI * x[2]).cos(),
        );
        let b = n * dpn;
        v[b] = a * s1 * c3;
        v[b + 2] = -a * c1 * s3;
        // d/dX1 (slot 1) and d/dX3 (slot 3); nothing depends on X2
        v[b + 3] = a * PI * c1 * c3;
        v[b + 5] = a * PI * s1 * s3;
        v[b + 9] = -a * PI * s1 * s3;
        v[b + 11] = -a * PI * c1 * c3;
    }
    v
}

/// `(x + h e_j, x - h e_j)`: the two states of a central difference in coordinate `j`.
pub fn plus_minus(x: &[f64], j: usize, h: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut p, mut m) = (x.to_vec(), x.to_vec());
    p[j] += h;
    m[j] -= h;
    (p, m)
}

/// The largest entry of `|(f(x + h e_j) - f(x - h e_j)) / (2 h) - d[i][j]|`: how far the dense
/// matrix `d` is from the central-difference derivative of `f` at `x`.
pub fn fd_error(d: &[Vec<f64>], x: &[f64], h: f64, f: impl Fn(&[f64]) -> Vec<f64>) -> f64 {
    let mut worst: f64 = 0.0;
    for j in 0..x.len() {
        let (xp, xm) = plus_minus(x, j, h);
        let (fp, fm) = (f(&xp), f(&xm));
        for i in 0..fp.len() {
            worst = worst.max(((fp[i] - fm[i]) / (2.0 * h) - d[i][j]).abs());
        }
    }
    worst
}

/// The largest `|d[i][j] - d[j][i]|` of a dense square matrix.
pub fn asymmetry(d: &[Vec<f64>]) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..d.len() {
        for j in 0..d.len() {
            worst = worst.max((d[i][j] - d[j][i]).abs());
        }
    }
    worst
}

/// A random nodal velocity: [`random_state`]`(mesh, amp, seed)` minus the reference state.
pub fn random_velocity(mesh: &Mesh, amp: f64, seed: u64) -> Vec<f64> {
    random_state(mesh, amp, seed)
        .iter()
        .zip(mesh.reference_state())
        .map(|(a, b)| a - b)
        .collect()
}

pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Dense symmetric eigenvalues (ascending) of a CSC matrix.
pub fn eigenvalues(k: &ancf_core::CscMatrix) -> Vec<f64> {
    let d = k.to_dense();
    let n = d.len();
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| 0.5 * (d[i][j] + d[j][i]));
    let mut ev: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    ev
}

/// Least-squares slope of `ln err` against `ln h`: the observed order of convergence of a
/// refinement ladder (scikit-fem's `polyfit` of the log-log points).
pub fn fitted_order(h: &[f64], err: &[f64]) -> f64 {
    assert!(
        h.len() == err.len() && h.len() >= 2,
        "need two or more (h, error) pairs"
    );
    let (x, y): (Vec<f64>, Vec<f64>) = h.iter().zip(err).map(|(h, e)| (h.ln(), e.ln())).unzip();
    line_fit(&x, &y).0
}

/// The least-squares line `y = a + b x` through the points: (b, a).
pub fn line_fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = x.iter().map(|x| (x - mx) * (x - mx)).sum();
    let b = sxy / sxx;
    (b, my - b * mx)
}

/// The hex8 2^3 box of side 2 with its interior node moved to (1.13, 0.91, 1.07): a mesh whose
/// elements are not parallelepipeds (the hourglass tests).
pub fn distorted_hex8_box() -> Mesh {
    let m = Mesh::box_mesh([2.0; 3], [2, 2, 2], ElementKind::Hex8, [0.0; 3]).unwrap();
    let mut nodes = m.nodes().to_vec();
    nodes[13] = [1.13, 0.91, 1.07];
    let conn: Vec<Vec<usize>> = (0..m.n_elements())
        .map(|e| m.element_nodes(e).to_vec())
        .collect();
    Mesh::new(ElementKind::Hex8, nodes, conn, None).unwrap()
}

/// scenes/sloshing_hex8.toml with its `hourglass*` lines replaced by `hourglass` (TOML lines
/// after `pressure_stabilization`), on `n^3` cells, shaken at `amplitude` (m, 3 rad/s) until
/// `t_end`, without VTU frames.
pub fn sloshing_hex8(n: usize, amplitude: f64, t_end: f64, hourglass: &str) -> String {
    let shipped = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/sloshing_hex8.toml"
    ))
    .unwrap();
    let lines: Vec<String> = shipped
        .lines()
        .filter(|l| !l.trim_start().starts_with("hourglass"))
        .map(|l| {
            let t = l.trim_start();
            if t.starts_with("cells") {
                format!("cells = [{n}, {n}, {n}]")
            } else if t.starts_with("t_end") {
                format!("t_end = {t_end:?}")
            } else if t.starts_with("vtu_every") {
                "vtu_every = 0".into()
            } else if t.starts_with("motion") {
                format!(
                    "motion = {{ x = {{ harmonic = {{ amplitude = {amplitude:?}, omega = 3.0 }} }} }}"
                )
            } else if t.starts_with("pressure_stabilization") {
                format!("{l}\n{hourglass}")
            } else {
                l.to_string()
            }
        })
        .collect();
    lines.join("\n")
}

/// The largest |a_i - b_i|.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Nodal data of a field p(X): positions and (ANCF kinds) gradients at the nodes.
pub fn nodal_state(
    mesh: &Mesh,
    field: &dyn Fn([f64; 3]) -> (Vector3<f64>, Matrix3<f64>),
) -> Vec<f64> {
    let dpn = mesh.dofs_per_node();
    let mut e = mesh.reference_state().to_vec();
    for (n, x) in mesh.nodes().iter().enumerate() {
        let (p, g) = field(*x);
        for i in 0..3 {
            e[dpn * n + i] = p[i];
            if dpn == 12 {
                for d in 0..3 {
                    e[dpn * n + 3 + 3 * d + i] = g[(i, d)];
                }
            }
        }
    }
    e
}

/// The reduction with the positions (slot 0: the node points) of the nodes on the plane
/// `X1 = x1` fixed, gradients free: the plane's points held as by welded bodies.
pub fn fix_points_on_plane(mesh: &Arc<Mesh>, x1: f64) -> ancf_core::Reduction {
    let mut c = ancf_core::Constraints::new(mesh.clone());
    for &nd in &ancf_core::loads::nodes_on_plane(mesh, 0, x1).unwrap() {
        c.fix_node(nd, &[0]).unwrap();
    }
    c.reduce().unwrap()
}

/// The same hold as [`fix_points_on_plane`] through body 0 of `sys`: the body fixed and the
/// points of the nodes on the plane `X1 = x1` joined to it by spherical joints where they are.
pub fn welded_to_fixed_body(
    sys: &mut ancf_core::multibody::MultibodySystem<'_>,
    mesh: &Mesh,
    x1: f64,
) -> ancf_core::Reduction {
    let mut rows = sys.fix_body(0).unwrap();
    for &nd in &ancf_core::loads::nodes_on_plane(mesh, 0, x1).unwrap() {
        let x = mesh.nodes()[nd];
        rows.extend(sys.spherical(0, x, 0, x).unwrap());
    }
    ancf_core::Reduction::new(sys.n_full(), &rows, 1e-10).unwrap()
}
