//! Harness functions of the fuzz targets (`fuzz/fuzz_targets/*.rs`, run by `scripts/fuzz.sh`)
//! and of their corpus replay (`tests/fuzz_corpus.rs`, part of `cargo test`): both call the
//! functions here, so a seed or a crash file saved by the fuzzer is replayed by the ordinary test
//! suite through the same code.
//!
//! Each function takes arbitrary bytes and must return without panicking: a malformed input is an
//! `Err` of the library, never a panic, an abort or a hang. The checks that a panic would
//! report are the properties below (the `assert!`s).
//!
//! - [`scene_toml`] / [`scene_json`]: parse a scene (as `ancf check` and Python's
//!   `Scene.from_dict` do), validate it, check that its JSON form parses back to the same scene,
//!   and build it ([`Scene::check`]: mesh, model, constraints, bodies, joints, reduction, probes;
//!   no time integration) when its mesh is small ([`MAX_CELLS`]).
//! - [`mesh_arrays`]: `Mesh::new` (what `Mesh.from_arrays` calls) on a mesh decoded from the
//!   bytes ([`decode_mesh`]), then evaluation at every element's centre, `locate`, and a model's
//!   forces at the reference state.

use crate::element::ElementKind;
use crate::material::SaintVenantKirchhoff;
use crate::mesh::Mesh;
use crate::model::Model;
use crate::scene::Scene;
use std::sync::Arc;

/// The largest mesh a fuzzed scene is built with (cells, tetrahedra count 6 per cell): larger
/// ones are only parsed and validated (a 10^6-cell scene is valid, but building it is not a
/// test of the parser).
pub const MAX_CELLS: usize = 48;

/// A scene in TOML through parse, validate and build.
pub fn scene_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(s) = Scene::from_toml(text) {
        scene_built(&s);
    }
}

/// A scene in JSON (what `Scene.from_dict` sends) through parse, validate and build.
pub fn scene_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(s) = Scene::from_json(text) {
        scene_built(&s);
    }
}

/// What every parsed scene must satisfy: it serializes, its JSON parses back to the same scene
/// (the CLI's `scan` and `sweep` edit scenes through that JSON), and building it is an `Ok` or an
/// `Err`, never a panic.
fn scene_built(s: &Scene) {
    let json = s.to_json().expect("a parsed scene serializes to JSON");
    let back = Scene::from_json(&json)
        .unwrap_or_else(|e| panic!("a parsed scene's JSON does not parse back: {e}\n{json}"));
    let again = back.to_json().expect("a parsed scene serializes to JSON");
    assert_eq!(json, again, "the scene changed through its JSON form");
    let Ok(views) = s.part_views() else {
        return;
    };
    let small = views.iter().all(|v| {
        let cells = v
            .mesh
            .cells
            .iter()
            .try_fold(1usize, |a, &c| a.checked_mul(c));
        let per_cell = if v.mesh.element.is_tet() { 6 } else { 1 };
        cells.is_some_and(|c| c * per_cell <= MAX_CELLS)
    });
    if small {
        let _ = s.check();
    }
}

/// The element kinds in the order [`decode_mesh`] numbers them.
const KINDS: [ElementKind; 5] = ElementKind::ALL;

/// A coordinate from one byte: a multiple of 1/4 in [-31.75, 31.75], or a special value
/// (0x7f: +inf, 0x80: NaN, 0x81: a huge value, 0x82: a tiny one).
fn coordinate(b: u8) -> f64 {
    match b {
        0x7f => f64::INFINITY,
        0x80 => f64::NAN,
        0x81 => 1e300,
        0x82 => 1e-300,
        _ => (b as i8) as f64 * 0.25,
    }
}

/// A mesh's arrays as `Mesh.from_arrays` takes them.
#[derive(Debug, Clone)]
pub struct MeshArrays {
    /// The element kind.
    pub kind: ElementKind,
    /// Reference node positions (m).
    pub nodes: Vec<[f64; 3]>,
    /// Node indices per element.
    pub elements: Vec<Vec<usize>>,
    /// The stress-free state as offsets from the straight one ([`mesh_arrays`] adds them; one
    /// of the wrong length is passed as it is).
    pub reference: Option<Vec<f64>>,
}

/// Decode bytes into mesh arrays (never fails; a short input gives short arrays):
/// `[kind, n_nodes - 1, n_elements - 1, flags, nodes (3 bytes each), connectivity (1 byte per
/// index, taken modulo n_nodes + 1 so that one past the end occurs), reference offsets (1 byte
/// per DOF, in 1/64)]`. Flags: bit 0 a reference state, bit 1 one node too many in the first
/// element, bit 2 one too few, bit 3 a reference state one entry short.
pub fn decode_mesh(data: &[u8]) -> MeshArrays {
    let mut it = data.iter().copied();
    let mut next = || it.next().unwrap_or(0);
    let kind = KINDS[next() as usize % KINDS.len()];
    let n_nodes = 1 + next() as usize % 32;
    let n_elements = 1 + next() as usize % 8;
    let flags = next();
    let nodes: Vec<[f64; 3]> = (0..n_nodes)
        .map(|_| [coordinate(next()), coordinate(next()), coordinate(next())])
        .collect();
    let npe = kind.element().n_nodes();
    let elements: Vec<Vec<usize>> = (0..n_elements)
        .map(|e| {
            let n = match (e, flags & 0b110) {
                (0, 0b010) => npe + 1,
                (0, 0b100) => npe - 1,
                _ => npe,
            };
            (0..n).map(|_| next() as usize % (n_nodes + 1)).collect()
        })
        .collect();
    let reference = (flags & 1 == 1).then(|| {
        let short = usize::from(flags & 0b1000 != 0);
        (0..(n_nodes * kind.dofs_per_node()).saturating_sub(short))
            .map(|_| (next() as i8) as f64 / 64.0)
            .collect()
    });
    MeshArrays {
        kind,
        nodes,
        elements,
        reference,
    }
}

/// Encode mesh arrays as [`decode_mesh`] reads them (the seeds of the `mesh_arrays` corpus):
/// coordinates must be multiples of 1/4 in [-31.75, 31.75], at most 32 nodes and 8 elements.
pub fn encode_mesh(kind: ElementKind, nodes: &[[f64; 3]], elements: &[Vec<usize>]) -> Vec<u8> {
    assert!((1..=32).contains(&nodes.len()) && (1..=8).contains(&elements.len()));
    let k = KINDS.iter().position(|&x| x == kind).expect("a known kind");
    let mut out = vec![
        k as u8,
        (nodes.len() - 1) as u8,
        (elements.len() - 1) as u8,
        0,
    ];
    for x in nodes {
        for &v in x {
            let q = (v * 4.0).round();
            assert!(
                q.abs() <= 127.0 && q / 4.0 == v,
                "coordinate {v} not encodable"
            );
            out.push(q as i8 as u8);
        }
    }
    for conn in elements {
        out.extend(conn.iter().map(|&n| n as u8));
    }
    out
}

/// Mesh arrays through `Mesh::new`, then what a user does next with the mesh.
pub fn mesh_arrays(data: &[u8]) {
    let a = decode_mesh(data);
    let reference = match a.reference {
        Some(offsets) => {
            // offsets from the straight reference (a valid mesh's), so that most are plausible
            match Mesh::new(a.kind, a.nodes.clone(), a.elements.clone(), None) {
                Ok(m) if offsets.len() == m.n_dofs() => Some(
                    m.reference_state()
                        .iter()
                        .zip(&offsets)
                        .map(|(r, d)| r + d)
                        .collect(),
                ),
                _ => Some(offsets),
            }
        }
        None => None,
    };
    let Ok(mesh) = Mesh::new(a.kind, a.nodes, a.elements, reference) else {
        return;
    };
    let centre = if a.kind.is_tet() { [0.25; 3] } else { [0.5; 3] };
    let e0 = mesh.reference_state().to_vec();
    for e in 0..mesh.n_elements() {
        if let Ok((r, _)) = mesh.evaluate(e, centre, &e0) {
            let _ = mesh.locate(r.into());
        }
    }
    let Ok(law) = SaintVenantKirchhoff::new(1e6, 0.3, 1000.0) else {
        return;
    };
    if let Ok(model) = Model::new(Arc::new(mesh), Arc::new(law)) {
        let _ = model.internal_forces(&e0);
        let _ = model.strain_energy(&e0);
        let _ = model.tangent_stiffness(&e0);
    }
}
