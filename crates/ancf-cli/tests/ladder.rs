//! Probes named by position: a gradient-jump probe finds the two elements at its interface point
//! on any mesh, so the README's mesh ladder `ancf sweep scenes/pendulum_bricks_plain.toml
//! --cells 2x1x1,4x1x1` runs; the work-precision plot is titled with the scene and labels each
//! point with its step.

mod common;

use ancf_core::output::probe::interface_pair;
use ancf_core::{ElementKind, Mesh};
use common::{bin, scene_path, tmp};

fn bar(cells: usize) -> Mesh {
    Mesh::box_mesh(
        [2.0, 0.2, 0.2],
        [cells, 1, 1],
        ElementKind::Brick3843,
        [0.0; 3],
    )
    .unwrap()
}

/// The interface X1 = 1 of a 2 m bar is between elements 0 and 1 on 2 bricks, 1 and 2 on 4,
/// 3 and 4 on 8; a direction picks the order (from a into b), the parameters are those of the
/// point in each element.
#[test]
fn gradient_jump_elements_are_found_from_the_point() {
    let x = [1.0, 0.1, 0.1];
    for (cells, want) in [(2, (0, 1)), (4, (1, 2)), (8, (3, 4))] {
        let m = bar(cells);
        let (a, b) = interface_pair(&m, x, None, None).unwrap();
        assert_eq!((a.0, b.0), want, "{cells} cells");
        // the Newton of the reference map ends within round-off of the face centre
        let near = |xi: [f64; 3], want: [f64; 3]| (0..3).all(|i| (xi[i] - want[i]).abs() < 1e-12);
        assert!(near(a.1, [1.0, 0.5, 0.5]), "{:?}", a.1);
        assert!(near(b.1, [0.0, 0.5, 0.5]), "{:?}", b.1);
        let (a2, b2) = interface_pair(&m, x, None, Some([-1.0, 0.0, 0.0])).unwrap();
        assert_eq!((a2.0, b2.0), (want.1, want.0));
        // elements given stay accepted as they are
        let (a3, b3) = interface_pair(&m, x, Some([want.1, want.0]), None).unwrap();
        assert_eq!((a3.0, b3.0), (want.1, want.0));
    }
    // on a tetrahedral mesh the point of a face shared by two tetrahedra
    let t =
        Mesh::box_mesh_tets([1.0, 1.0, 1.0], [1, 1, 1], ElementKind::Tet4, [0.0; 3], 6).unwrap();
    let found = (0..t.n_elements())
        .flat_map(|e| {
            let nodes: Vec<[f64; 3]> = t.element_nodes(e)[..4]
                .iter()
                .map(|&n| t.nodes()[n])
                .collect();
            // each face's centroid
            (0..4).map(move |skip| {
                let f: Vec<&[f64; 3]> = (0..4).filter(|k| *k != skip).map(|k| &nodes[k]).collect();
                std::array::from_fn::<f64, 3, _>(|i| (f[0][i] + f[1][i] + f[2][i]) / 3.0)
            })
        })
        .find_map(|c| interface_pair(&t, c, None, None).ok());
    let (a, b) = found.expect("an interior face of the 6-tet cube");
    assert!(a.0 < b.0);
}

#[test]
fn gradient_jump_point_errors_say_why() {
    let m = bar(4);
    let e = interface_pair(&m, [0.75, 0.1, 0.1], None, None).unwrap_err();
    assert!(e.to_string().contains("inside element 1"), "{e}");
    let e = interface_pair(&m, [5.0, 0.1, 0.1], None, None).unwrap_err();
    assert!(e.to_string().contains("lies in no element"), "{e}");
    // a corner of the 2 x 2 x 1 cross-section mesh: four elements share the edge
    let m4 = Mesh::box_mesh([2.0, 0.2, 0.2], [2, 2, 1], ElementKind::Brick3843, [0.0; 3]).unwrap();
    let e = interface_pair(&m4, [1.0, 0.1, 0.1], None, None).unwrap_err();
    assert!(e.to_string().contains("give a `direction`"), "{e}");
    let (a, b) = interface_pair(&m4, [1.0, 0.05, 0.1], None, Some([1.0, 0.0, 0.0])).unwrap();
    assert_ne!(a.0, b.0);
    let e = interface_pair(&m, [1.0, 0.1, 0.1], None, Some([0.0, 1.0, 0.0])).unwrap_err();
    assert!(
        e.to_string().contains("does not cross one interface"),
        "{e}"
    );
    let e = interface_pair(&m, [1.0, 0.1, 0.1], None, Some([0.0, 0.0, 0.0])).unwrap_err();
    assert!(e.to_string().contains("nonzero"), "{e}");
}

/// The README's example, verbatim but for a short end time and steps: both meshes run, the
/// gradient jump of B is measured at the same interface on each, and the plot is titled with
/// the scene and labels every point with its dt.
#[test]
fn readme_sweep_over_a_mesh_ladder_runs() {
    let out = tmp("ladder");
    let scene = scene_path("pendulum_bricks_plain");
    let o = bin()
        .args(["sweep", &scene, "--cells", "2x1x1,4x1x1"])
        .args([
            "--t-end",
            "0.02",
            "--dt",
            "4e-3,2e-3",
            "--reference-dt",
            "1e-3",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("work_precision.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 4);
    assert_eq!((rows[0][0], rows[2][0]), ("2x1x1", "4x1x1"));
    for r in &rows {
        let err: f64 = r[6].parse().unwrap();
        assert!(err.is_finite() && err > 0.0, "{r:?}");
    }
    let svg = std::fs::read_to_string(out.join("work_precision.svg")).unwrap();
    assert!(svg.contains("pendulum_bricks_plain: work precision at t_end = 0.02 s"));
    assert_eq!(svg.matches("<polyline").count(), 2);
    for dt in ["dt = 4e-3", "dt = 2e-3"] {
        assert_eq!(svg.matches(dt).count(), 2, "{dt} labels in {svg}");
    }
    // ticks between decades: the errors span less than three decades
    assert!(
        svg.contains(">2e-") || svg.contains(">5e-") || svg.contains(">0.02<"),
        "{svg}"
    );
}
