//! The fuzz targets' committed corpus (`fuzz/corpus/<target>/`: the seeds and every input a
//! finding was fixed for) replayed through the same harness functions (`ancf_core::fuzzing`) as
//! a normal test: the CI smoke run of the fuzzers. `scripts/fuzz.sh` runs the fuzzers themselves.
//!
//! `cargo test --release -p ancf-core --test fuzz_corpus -- --ignored write_seeds` rewrites
//! the generated seeds (the shipped scenes as JSON, small meshes) after a scene or mesh change.

use ancf_core::fuzzing;
use ancf_core::scene::Scene;
use ancf_core::{ElementKind, Mesh};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every file of `fuzz/corpus/<target>/`, sorted.
fn corpus(target: &str) -> Vec<PathBuf> {
    let dir = root().join("fuzz/corpus").join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|f| f.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

fn replay(target: &str, harness: fn(&[u8])) -> usize {
    let files = corpus(target);
    for f in &files {
        let data = std::fs::read(f).unwrap();
        // a panic names the input
        let r = std::panic::catch_unwind(|| harness(&data));
        assert!(r.is_ok(), "{target}: {} panicked", f.display());
    }
    files.len()
}

/// The shipped scenes (`scenes/*.toml`), sorted.
fn shipped_scenes() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("python/ancf/scenes"))
        .unwrap()
        .map(|f| f.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn scene_toml_corpus_replays() {
    let n = replay("scene_toml", fuzzing::scene_toml);
    // the shipped scenes are seeds
    assert!(n >= shipped_scenes().len(), "{n} files");
    for s in shipped_scenes() {
        let name = s.file_name().unwrap();
        assert!(
            root().join("fuzz/corpus/scene_toml").join(name).is_file(),
            "scene {name:?} is not a seed of fuzz/corpus/scene_toml"
        );
    }
}

#[test]
fn scene_json_corpus_replays() {
    let n = replay("scene_json", fuzzing::scene_json);
    assert!(n >= shipped_scenes().len(), "{n} files");
}

#[test]
fn mesh_arrays_corpus_replays() {
    let n = replay("mesh_arrays", fuzzing::mesh_arrays);
    assert!(n >= 5, "{n} files");
}

/// The mesh seeds decode to the meshes they were made from (the encoding is what the fuzzer
/// mutates: a decoding bug would leave it fuzzing garbage).
#[test]
fn mesh_seeds_decode_to_valid_meshes() {
    for (name, kind, nodes, elements) in mesh_seeds() {
        let a = fuzzing::decode_mesh(&fuzzing::encode_mesh(kind, &nodes, &elements));
        assert_eq!(a.kind, kind, "{name}");
        assert_eq!(a.nodes, nodes, "{name}");
        assert_eq!(a.elements, elements, "{name}");
        assert!(a.reference.is_none(), "{name}");
        Mesh::new(kind, nodes, elements, None).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// Small meshes of every kind: one box cell, two cells side by side (a shared face).
#[allow(clippy::type_complexity)]
fn mesh_seeds() -> Vec<(String, ElementKind, Vec<[f64; 3]>, Vec<Vec<usize>>)> {
    let mut out = Vec::new();
    for kind in ElementKind::ALL {
        for (label, size, cells) in [
            ("cell", [1.0, 1.0, 1.0], [1, 1, 1]),
            ("pair", [2.0, 0.5, 0.25], [2, 1, 1]),
        ] {
            let m = Mesh::box_mesh(size, cells, kind, [0.0; 3]).unwrap();
            let elements = (0..m.n_elements())
                .map(|e| m.element_nodes(e).to_vec())
                .collect::<Vec<_>>();
            if elements.len() > 8 {
                continue;
            }
            out.push((
                format!("{}_{label}", kind.name()),
                kind,
                m.nodes().to_vec(),
                elements,
            ));
        }
    }
    out
}

/// Rewrites the generated seeds: the shipped scenes into `scene_toml/`, their full JSON form
/// (`Scene::to_json`, what `Scene.to_dict` gives) as `scene_json/<scene>.full.json`, and
/// `mesh_arrays/<kind>_<cell|pair>.bin`. (`scene_json/<scene>.json` are the TOML files as JSON,
/// only the fields written, as a user's `Scene.from_dict` dict: `python3 -c` with `tomllib`.)
#[test]
#[ignore = "writes fuzz/corpus; run by hand after a scene or mesh format change"]
fn write_seeds() {
    let dir = root().join("fuzz/corpus");
    for t in ["scene_toml", "scene_json", "mesh_arrays"] {
        std::fs::create_dir_all(dir.join(t)).unwrap();
    }
    for s in shipped_scenes() {
        let name = s.file_stem().unwrap().to_str().unwrap().to_string();
        std::fs::copy(&s, dir.join("scene_toml").join(format!("{name}.toml"))).unwrap();
        let scene = Scene::from_file(&s).unwrap();
        std::fs::write(
            dir.join("scene_json").join(format!("{name}.full.json")),
            scene.to_json().unwrap(),
        )
        .unwrap();
    }
    for (name, kind, nodes, elements) in mesh_seeds() {
        std::fs::write(
            dir.join("mesh_arrays").join(format!("{name}.bin")),
            fuzzing::encode_mesh(kind, &nodes, &elements),
        )
        .unwrap();
    }
}
