//! `ancf scan`: a scene over values of a field (the paper's penalty study, Figs. 22-23) and over
//! meshes (the refinements, Figs. 24-25) writes a table and two plots; a run that fails is a row
//! with its status (never a NaN) and the scan goes on; a bad field path is an error naming it.

mod common;

use common::{bin, scene_path, tmp};
use std::path::{Path, PathBuf};
use std::process::Output;

fn scan(args: &[&str], out: &Path) -> Output {
    bin()
        .arg("scan")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// `ancf scan scenes/SCENE.toml ARGS` into the fresh folder `tag`, which must succeed.
fn short_scan(tag: &str, scene: &str, args: &[&str]) -> ScanRun {
    let out = tmp(tag);
    let mut all = vec![scene_path(scene)];
    all.extend(args.iter().map(|a| a.to_string()));
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    let o = scan(&all, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    ScanRun {
        out,
        stdout: o.stdout,
    }
}

/// A scan that succeeded: its output folder and standard output.
struct ScanRun {
    out: PathBuf,
    stdout: Vec<u8>,
}

/// (header, rows) of the scan's scan.csv
fn table(o: &ScanRun) -> (Vec<String>, Vec<Vec<String>>) {
    let csv = std::fs::read_to_string(o.out.join("scan.csv")).unwrap();
    assert!(!csv.to_lowercase().contains("nan"), "{csv}");
    let mut lines = csv.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    // (status messages are quoted and hold no commas here)
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (head, rows)
}

#[test]
fn penalty_scan_writes_the_jump_and_the_cost_against_k() {
    let args = [
        "--set",
        "material.bulk_modulus=1e5,1e6,1e7",
        "--t-end",
        "0.05",
    ];
    let o = short_scan("k", "sloshing_bricks_plain", &args);
    // the lines a person reads: plain numbers with the field's unit, no Rust debug text
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        !stdout.contains("Some(") && !stdout.contains("None") && !stdout.contains('['),
        "{stdout}"
    );
    let line = stdout
        .lines()
        .find(|l| l.contains("material.bulk_modulus = 1e6 Pa"))
        .unwrap_or_else(|| panic!("{stdout}"));
    let jumps = line
        .split("max jump (B, C) ")
        .nth(1)
        .unwrap_or_else(|| panic!("{line}"));
    for j in jumps.split(", ") {
        let x: f64 = j.parse().unwrap_or_else(|_| panic!("{line}"));
        assert!(x > 0.0 && x.is_finite(), "{line}");
    }
    let (head, rows) = table(&o);
    assert_eq!(head[1], "material.bulk_modulus");
    let jb = head.iter().position(|h| h == "B_max_jump").unwrap();
    let gz = head.iter().position(|h| h == "G_z_final").unwrap();
    assert_eq!(rows.len(), 3);
    for (r, k) in rows.iter().zip(["1e5", "1e6", "1e7"]) {
        assert_eq!((r[1].as_str(), r[8].as_str()), (k, "finished"), "{r:?}");
        let jump: f64 = r[jb].parse().unwrap();
        let z: f64 = r[gz].parse().unwrap();
        assert!(jump > 0.0 && jump.is_finite(), "{r:?}");
        assert!(z < 0.5 && z > 0.48, "{r:?}");
    }
    for (file, title) in [
        (
            "scan_jump.svg",
            "sloshing_bricks_plain: gradient jump over 0.05 s",
        ),
        (
            "scan_time.svg",
            "sloshing_bricks_plain: wall time of 0.05 s",
        ),
    ] {
        let svg = std::fs::read_to_string(o.out.join(file)).unwrap();
        assert!(svg.contains(title), "{svg}");
        // the axes carry their units
        assert!(svg.contains(">material.bulk_modulus (Pa)</text>"), "{svg}");
    }
    let svg = std::fs::read_to_string(o.out.join("scan_time.svg")).unwrap();
    assert!(svg.contains(">wall time (s)</text>"), "{svg}");
    // one curve per jump probe (B and C) of three points; one wall-time curve
    let svg = std::fs::read_to_string(o.out.join("scan_jump.svg")).unwrap();
    assert_eq!(svg.matches("<polyline").count(), 2);
    assert_eq!(svg.matches("<circle").count(), 6);
    let svg = std::fs::read_to_string(o.out.join("scan_time.svg")).unwrap();
    assert_eq!(svg.matches("<polyline").count(), 1);
}

/// Gradient-jump probes are located from their point on each mesh: on the tetrahedra B and D
/// are interface points of the five-tetrahedron block and of the 2^3-cell mesh (5 and 40
/// elements, the paper's tetrahedral refinements); on 3 x 1 x 1 bricks B and C (X1 = 0.5) lie
/// inside an element: they are left out there with a note and empty cells.
#[test]
fn mesh_scan_locates_the_jump_probes_on_each_mesh() {
    let args = ["--cells", "1x1x1,2x2x2", "--t-end", "0.02"];
    let o = short_scan("cells", "sloshing_tets_plain", &args);
    let (head, rows) = table(&o);
    let at = |name: &str| head.iter().position(|h| h == name).unwrap();
    let n = at("n_elements");
    assert_eq!((rows[0][n].as_str(), rows[1][n].as_str()), ("5", "40"));
    // against the element count: one curve per jump probe over both meshes
    let svg = std::fs::read_to_string(o.out.join("scan_jump.svg")).unwrap();
    assert!(svg.contains("number of elements"));
    assert_eq!(svg.matches("<polyline").count(), 2);
    assert_eq!(svg.matches("<circle").count(), 4);
    for r in &rows {
        for p in ["B_max_jump", "D_max_jump"] {
            let j: f64 = r[at(p)].parse().unwrap();
            assert!(j.is_finite() && j > 0.0, "{p}: {r:?}");
        }
    }
    let args = ["--cells", "2x1x1,3x1x1", "--t-end", "0.02"];
    let o = short_scan("cells-bricks", "sloshing_bricks_plain", &args);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let (head, rows) = table(&o);
    let at = |name: &str| head.iter().position(|h| h == name).unwrap();
    for p in ["B", "C"] {
        assert!(
            rows[0][at(&format!("{p}_max_jump"))]
                .parse::<f64>()
                .unwrap()
                > 0.0
        );
        assert!(rows[1][at(&format!("{p}_max_jump"))].is_empty(), "{rows:?}");
        assert!(
            rows[1][at(&format!("{p}_dF11_final"))].is_empty(),
            "{rows:?}"
        );
        assert!(
            stdout.contains(&format!("note: probe {p} left out on 3x1x1 cells")),
            "{stdout}"
        );
    }
    assert!(rows[1][at("G_z_final")].parse::<f64>().unwrap() < 0.5);
}

#[test]
fn failed_runs_are_rows_and_bad_paths_are_errors() {
    let args = ["--set", "material.bulk_modulus=-1,1e6", "--t-end", "0.02"];
    let o = short_scan("fail", "sloshing_bricks_plain", &args);
    let (_, rows) = table(&o);
    assert!(
        rows[0][8].contains("failed") && rows[0][8].contains("bulk_modulus"),
        "{rows:?}"
    );
    assert!(rows[0][2].is_empty(), "{rows:?}");
    assert_eq!(rows[1][8], "finished");
    let o = scan(
        &[
            &scene_path("sloshing_bricks_plain"),
            "--set",
            "material.nope=1",
        ],
        &tmp("path"),
    );
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("material.nope"), "{err}");
    let o = scan(&[&scene_path("sloshing_bricks_plain")], &tmp("none"));
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--set"));
}
