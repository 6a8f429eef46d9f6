"""Long runs from Python: Ctrl-C (SIGINT) ends them within a step with the partial result on the
exception, a callback watches and stops them, the final state and kept states come back, and
every path reports the same result keys.

The interrupt tests run the long call in a subprocess (a real SIGINT to a real interpreter), send
SIGINT about 1 s after the run started, and require the process to end within 3 s of the signal
(the acceptance: "within a second"; the margin covers the interpreter's exit on a loaded
2-core machine). Without the signal the runs would take minutes, so an ignored SIGINT fails.
"""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import ancf

SCENES = Path(__file__).parents[1] / "scenes"

SETUP = """
import json, sys, time
import numpy as np
import ancf
mesh = ancf.Mesh.box((1.0, 0.1, 0.1), (8, 1, 1))
model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e7, 0.3, 1000.0))
root = mesh.nodes_on_plane(0, 0.0)
"""

CASES = {
    "simulate": """
        call = lambda: model.simulate(1000.0, 1e-3, clamped_nodes=root, gravity=(0, 0, -9.81))
    """,
    "scene": f"""
        scene = ancf.Scene.from_file({str(SCENES / "pendulum_bricks_plain.toml")!r})
        # rows only every 100000 steps: Ctrl-C must be seen between rows
        scene = scene.with_dynamics(t_end=1000.0, output_every=100000)
        call = lambda: scene.run()
    """,
    "solve_static": """
        tip = model.traction_forces(0, 1.0, (0, 0, -1e3))
        call = lambda: model.solve_static(root, forces=tip, load_steps=1000000)
    """,
}

REPORT = """
print("ready", flush=True)
try:
    call()
    print(json.dumps({"caught": None}))
except ancf.RunInterrupted as exc:
    p = getattr(exc, "partial", None)
    # CPU time of the process over the next 0.5 s: a solve left running in the background
    # would burn it
    c0 = time.process_time()
    time.sleep(0.5)
    busy = time.process_time() - c0
    print(json.dumps({
        "caught": type(exc).__name__,
        "keyboard": isinstance(exc, KeyboardInterrupt),
        "ancf": isinstance(exc, ancf.AncfError),
        "message": str(exc),
        "busy": busy,
        "rows": None if p is None or "t" not in p else len(p["t"]),
        "state": None if p is None or "state" not in p else len(p["state"]),
        "status": None if p is None else p["status"],
        "summary_status": None if p is None or "summary" not in p else p["summary"]["status"],
        "static": None if p is None or "e" not in p else {
            "e": len(p["e"]),
            "load_steps_done": p["load_steps_done"],
            "load_factor": p["load_factor"],
            "iterations": p["iterations"],
            "per_step": len(p["iterations_per_step"]),
            "moved": float(np.abs(p["e"] - mesh.reference_state()).max()),
        },
    }), flush=True)
"""


def _default_sigint():
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize("case", sorted(CASES))
def test_ctrl_c_ends_a_long_run_within_a_second_with_the_partial_result(case):
    code = SETUP + textwrap.dedent(CASES[case]) + REPORT
    proc = subprocess.Popen(
        [sys.executable, "-c", code],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=dict(os.environ, PYTHONUNBUFFERED="1"),
        # a test suite started in the background by a non-interactive shell (`cmd &`) inherits
        # SIGINT ignored, and Python then installs no KeyboardInterrupt handler: give the child
        # the default disposition, as an interactive terminal would
        preexec_fn=_default_sigint,
    )
    try:
        assert proc.stdout.readline().strip() == "ready", proc.stderr.read()
        time.sleep(1.0)
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
        took = time.monotonic() - sent
    finally:
        proc.kill()
    assert took < 3.0, f"the run went on {took:.1f} s after SIGINT"
    lines = [line for line in out.splitlines() if line.startswith("{")]
    assert lines, f"stdout {out!r}, stderr {err!r}"
    got = json.loads(lines[-1])
    assert got["caught"] == "RunInterrupted", got
    assert got["keyboard"] and got["ancf"], got
    assert "PanicException" not in err, err
    # nothing goes on after the exception (issue 21: the static Newton used to finish in
    # the background; it now checks a cancel token every iteration)
    assert got["busy"] < 0.2, f"the process used {got['busy']:.2f} s of CPU after the interrupt"
    if case != "solve_static":
        # the partial result: the rows up to the interrupt and the state there
        assert got["rows"] >= 2, got
        assert got["state"] > 0, got
        assert got["status"] == got["summary_status"] == "interrupted", got
    else:
        # the state of the last converged load step, with the counts up to there
        st = got["static"]
        assert got["status"] == "interrupted", got
        assert st is not None and st["e"] > 0, got
        assert st["load_steps_done"] >= 1 and st["per_step"] == st["load_steps_done"], got
        assert st["load_factor"] == st["load_steps_done"] / 1000000, got
        assert st["iterations"] >= st["load_steps_done"] and st["moved"] > 0.0, got


@pytest.fixture
def bar():
    mesh = ancf.Mesh.box((1.0, 0.1, 0.1), (4, 1, 1))
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e7, 0.3, 1000.0))
    return mesh, model, mesh.nodes_on_plane(0, 0.0)


def test_callback_sees_every_step_and_can_stop_the_run(bar):
    mesh, model, root = bar
    seen = []

    def watch(info):
        seen.append(info)
        return info["step"] == 5

    out = model.simulate(1.0, 1e-3, clamped_nodes=root, gravity=(0, 0, -9.81), callback=watch)
    assert out["status"] == out["summary"]["status"] == "stopped"
    # steps 0 (the initial state) to 5
    assert [s["step"] for s in seen] == list(range(6))
    assert len(out["t"]) == 6 and out["steps"] == 5
    assert out["t"][-1] == pytest.approx(5e-3)
    # a stopped run has the counters of a finished one, up to where it got
    assert out["rejected_steps"] == 0 and out["factorizations"] >= 1
    assert out["t_final"] == out["t"][-1]
    last = seen[-1]
    for key in ("t", "newton", "kinetic", "strain_energy", "external_work", "dissipated"):
        assert key in last
    assert last["violation"] >= 0
    np.testing.assert_array_equal(last["state"], out["state"])
    np.testing.assert_array_equal(last["velocity"], out["velocity"])
    assert out["state"].shape == (mesh.n_dofs,)
    # the state is a copy: editing it does not change the run's result
    last["state"][:] = 0.0
    assert np.any(out["state"] != 0.0)


def test_a_callback_that_raises_ends_the_run_with_its_own_error_and_the_partial_result(bar):
    _, model, root = bar

    def boom(info):
        if info["step"] == 3:
            raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback") as exc:
        model.simulate(1.0, 1e-3, clamped_nodes=root, callback=boom)
    assert len(exc.value.partial["t"]) == 4
    assert exc.value.partial["status"] == "failed"


def test_final_state_and_states_every(bar):
    mesh, model, root = bar
    out = model.simulate(0.01, 1e-3, clamped_nodes=root, gravity=(0, 0, -9.81), states_every=4)
    assert out["status"] == "finished"
    n = len(out["t"])
    assert n == 11
    # steps 0, 4, 8
    assert out["states"].shape == (3, mesh.n_dofs)
    np.testing.assert_allclose(out["states_t"], out["t"][[0, 4, 8]])
    np.testing.assert_array_equal(out["states"][0], mesh.reference_state())
    # the final state is the run's: its strain energy is the last of the series
    assert model.strain_energy(out["state"]) == pytest.approx(out["strain_energy"][-1], rel=1e-12)
    assert out["velocity"].shape == (mesh.n_dofs,)
    # without states_every no states are kept
    out = model.simulate(0.002, 1e-3, clamped_nodes=root)
    assert "states" not in out


def test_progress_bar_with_and_without_tqdm(bar, capsys, monkeypatch):
    _, model, root = bar
    pytest.importorskip("tqdm")
    out = model.simulate(0.005, 1e-3, clamped_nodes=root, progress=True)
    assert out["status"] == "finished"
    assert "t = 0.005 / 0.005 s" in capsys.readouterr().err
    # without tqdm: one line saying so, the run goes on
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    out = model.simulate(0.002, 1e-3, clamped_nodes=root, progress=True)
    assert out["status"] == "finished"
    assert "needs tqdm" in capsys.readouterr().err


#: The keys every dynamic result has (series, final state, summary), whatever the path.
SERIES = {"t", "kinetic", "strain_energy", "external_work", "dissipated", "violation", "newton"}
SUMMARY = {"steps", "rejected_steps", "newton_iterations", "factorizations", "wall_time"}
SUMMARY |= {"t_final", "n_reduced", "status"}


def test_one_set_of_result_keys(bar):
    _, model, root = bar
    sim = model.simulate(0.002, 1e-3, clamped_nodes=root)
    assert SERIES | {"state", "velocity", "summary", "status"} <= set(sim)
    assert SUMMARY <= set(sim["summary"]) and SUMMARY <= set(sim)
    # the old names keep working
    np.testing.assert_array_equal(sim["strain"], sim["strain_energy"])

    scene = ancf.Scene.from_file(SCENES / "pendulum_bricks_plain.toml").with_dynamics(t_end=0.004)
    rows = []
    run = scene.run(callback=rows.append, states=True)
    assert SERIES | {"state", "states", "summary", "status"} <= set(run)
    assert SUMMARY <= set(run["summary"])
    assert run["summary"]["wall_time_s"] == run["summary"]["wall_time"]
    assert run["states"].shape == (len(run["t"]), len(run["state"]))
    np.testing.assert_array_equal(run["states"][-1], run["state"])
    assert [r["t"] for r in rows] == list(run["t"])
    assert rows[-1]["values"]["kinetic"] == run["kinetic"][-1]
    # issue 13: the wall time split by activity and the peak memory, in both summaries
    for summ in (sim["summary"], run["summary"]):
        split = summ["time_split_s"]
        assert set(split) == {
            "residual",
            "assembly",
            "factorization",
            "solve",
            "constraints",
            "output",
        }
        assert 0.0 <= sum(split.values()) <= summ["wall_time"] * (1 + 1e-9)
        assert summ["peak_memory_bytes"] is None or summ["peak_memory_bytes"] > 1e6

    static = ancf.Scene.from_file(SCENES / "cantilever.toml").run()
    summary = static["summary"]
    for key in ("n_dofs", "n_free", "load_steps", "newton_iterations", "residual", "probes"):
        assert key in summary
    assert summary["wall_time"] == summary["wall_time_s"] and summary["status"] == "finished"
    np.testing.assert_array_equal(static["state"], static["e"])


def test_scene_run_callback_stops_the_run():
    scene = ancf.Scene.from_file(SCENES / "pendulum_bricks_plain.toml").with_dynamics(
        t_end=1.0, output_every=1
    )
    out = scene.run(callback=lambda info: info["step"] >= 3)
    assert out["status"] == "stopped"
    assert len(out["t"]) == 4


def test_scene_run_out_dir_writes_the_cli_files(tmp_path):
    """Scene.run(out_dir=...) writes through the CLI's writer (ancf_core::output::run_files):
    probes.csv (a header and one line per row), VTU frames with series.pvd, summary.json with
    the status; a static scene summary.json, state.csv and deformed.vtu."""
    d = ancf.Scene.from_file(SCENES / "pendulum_bricks_plain.toml").to_dict()
    d["dynamics"].update(t_end=0.004, output_every=1)
    d["output"]["vtu_every"] = 2
    out = ancf.Scene.from_dict(d).run(out_dir=tmp_path / "dyn")
    files = {p.name for p in (tmp_path / "dyn").iterdir()}
    assert {"probes.csv", "summary.json", "series.pvd"} <= files, files
    lines = (tmp_path / "dyn" / "probes.csv").read_text().splitlines()
    assert len(lines) == 1 + len(out["t"])
    summary = json.loads((tmp_path / "dyn" / "summary.json").read_text())
    assert summary["status"] == "finished"
    assert summary["steps"] == out["summary"]["steps"]
    assert any((tmp_path / "dyn").rglob("*.vtu"))

    ancf.Scene.from_file(SCENES / "cantilever.toml").run(out_dir=tmp_path / "static")
    files = {p.name for p in (tmp_path / "static").iterdir()}
    assert {"summary.json", "state.csv", "deformed.vtu"} <= files, files


def test_scene_run_out_dir_records_a_stopped_or_failed_run(tmp_path):
    scene = ancf.Scene.from_file(SCENES / "pendulum_bricks_plain.toml").with_dynamics(
        t_end=1.0, output_every=1
    )
    out = scene.run(callback=lambda info: info["step"] >= 2, out_dir=tmp_path / "stopped")
    assert out["status"] == "stopped"
    summary = json.loads((tmp_path / "stopped" / "summary.json").read_text())
    # a callback stop is "stopped" (the new vocabulary; it was written "interrupted" before)
    assert summary["status"] == "stopped", summary

    def boom(info):
        raise ValueError("no")

    with pytest.raises(ValueError, match="no"):
        scene.run(callback=boom, out_dir=tmp_path / "failed")
    summary = json.loads((tmp_path / "failed" / "summary.json").read_text())
    assert summary["status"] == "failed" and "no" in summary["error"]
