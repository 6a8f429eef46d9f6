//! `ancf run` on a sloshing scene that cannot be integrated (the tank shaken at 300 rad/s
//! inverts an element): the run fails with the cause in summary.json, and the rows of
//! probes.csv written before are all finite numbers (never a NaN written as a result).

mod common;

use common::{run, scene, summary, tmp, write};

#[test]
fn a_failed_sloshing_run_writes_no_nan() {
    let dir = tmp("shaken");
    let text = scene("sloshing_bricks_plain")
        .replace("omega = 3.0", "omega = 300.0")
        .replace("output_every = 2", "output_every = 1")
        .replace("vtu_every = 20", "vtu_every = 0");
    let scene = write(&dir, "shaken.toml", &text);
    let out = dir.join("out");
    let o = run(&scene, &out);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("inverted element"), "{err}");
    let summary = summary(&out);
    assert_eq!(summary["status"], "failed");
    assert!(summary["error"]
        .as_str()
        .unwrap()
        .contains("time step rejected"));
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(
        head.contains(&"wall_work") && head.contains(&"G_vz"),
        "{head:?}"
    );
    let rows: Vec<&str> = lines.collect();
    assert!(!rows.is_empty());
    for r in rows {
        let v: Vec<f64> = r.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), head.len());
        assert!(v.iter().all(|x| x.is_finite()), "{r}");
    }
}
