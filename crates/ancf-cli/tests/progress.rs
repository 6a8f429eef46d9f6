//! The progress bars as a terminal shows them (through `script`, which gives the binary a
//! pseudo-terminal; indicatif draws nothing elsewhere): `ancf run` shows t / t_end and an ETA
//! from its first frame on, `ancf sweep` a bar over its runs.

mod common;

use std::process::Command;

/// The terminal output of the `ancf` arguments `args`, or None where `script` is missing.
fn on_a_terminal(args: &str) -> Option<String> {
    let cmd = format!("{} {args}", common::BIN);
    let o = Command::new("script")
        .args(["-qfec", &cmd, "/dev/null"])
        .output()
        .ok()?;
    assert!(o.status.success(), "{o:?}");
    Some(String::from_utf8_lossy(&o.stdout).into_owned())
}

fn short_pendulum(dir: &std::path::Path) -> std::path::PathBuf {
    let text = common::scene("pendulum_bricks_curvature")
        .replace("t_end = 2.0", "t_end = 0.2")
        .replace("vtu_every = 50", "vtu_every = 0");
    std::fs::create_dir_all(dir).unwrap();

    common::write(dir, "p.toml", &text)
}

/// The terminal output of `ancf SUBCOMMAND <short pendulum> ARGS --out <folder>` in the fresh
/// folder `tag`, or None (said on stderr) where `script` is missing.
fn pendulum_on_a_terminal(tag: &str, subcommand: &str, args: &str) -> Option<String> {
    let dir = common::tmp(tag);
    let p = short_pendulum(&dir);
    let out = on_a_terminal(&format!(
        "{subcommand} {} {args}--out {}",
        p.display(),
        dir.join("out").display()
    ));
    if out.is_none() {
        eprintln!("no `script` on this machine: the bar is not checked");
    }
    out
}

#[test]
fn run_bar_shows_t_of_t_end_and_an_eta() {
    let Some(out) = pendulum_on_a_terminal("bar", "run", "") else {
        return;
    };
    // every frame carries the end time and an ETA; the first one already t = 0
    let frames: Vec<&str> = out.split('\r').filter(|f| f.contains("] t =")).collect();
    assert!(!frames.is_empty(), "no bar in {out:?}");
    assert!(frames[0].contains("t = 0.0000 / 0.2 s"), "{:?}", frames[0]);
    assert!(
        frames.iter().all(|f| f.contains("/ 0.2 s, ETA ")),
        "{frames:?}"
    );
    assert!(!out.contains("t =  s"), "{out:?}");
}

#[test]
fn sweep_bar_counts_the_runs() {
    let args = "--dt 4e-3,2e-3 --reference-dt 1e-3 --t-end 0.02 ";
    let Some(out) = pendulum_on_a_terminal("sweepbar", "sweep", args) else {
        return;
    };
    assert!(out.contains("0/3 runs done, now reference"), "{out:?}");
    assert!(
        out.contains("2/3 runs done, now cells 2x1x1, rho_inf 0.8, dt 2e-3"),
        "{out:?}"
    );
    assert!(out.contains("ETA"), "{out:?}");
    // the per-run lines are still printed
    assert!(
        out.contains("cells 2x1x1, rho_inf 0.8: dt 4.000e-3"),
        "{out:?}"
    );
}
