"""One status vocabulary (finished, stopped, interrupted, failed) with the old words as aliases,
the run warnings and the counters of unfinished runs, from Python."""

import json
import pickle
from pathlib import Path

import pytest

import ancf
from ancf._status import is_finished

SCENES = Path(__file__).resolve().parent.parent / "scenes"


def test_status_words_and_aliases():
    s = ancf.Status("completed")
    assert isinstance(s, str) and str(s) == "finished"
    assert s == "finished" and s == "ok" and s == "completed" and "ok" == s
    assert s != "failed" and not (s != "ok")
    assert ancf.Status("stopped") != "finished"
    assert json.dumps({"status": s}) == '{"status": "finished"}'
    assert pickle.loads(pickle.dumps(s)) == "ok"
    assert is_finished("ok") and is_finished("finished") and not is_finished("failed")
    with pytest.raises(ValueError, match="status must be one of finished, stopped"):
        ancf.Status("done")
    assert "Status" in ancf.__all__


@pytest.fixture(scope="module")
def bar():
    mesh = ancf.Mesh.box((1.0, 0.1, 0.1), (2, 1, 1))
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e6, 0.3, 1000.0))
    return model, mesh.nodes_on_plane(0, 0.0)


def test_simulate_status_is_a_status_with_warnings(bar):
    model, root = bar
    out = model.simulate(0.01, 1e-3, clamped_nodes=root, gravity=(0, 0, -9.81))
    assert isinstance(out["status"], ancf.Status)
    assert out["status"] == "finished" == out["summary"]["status"]
    assert out["status"] == "completed"  # an older script's test still holds
    assert out["warnings"] == [] and out["t_final"] == 0.01
    out = model.simulate(0.001, 0.002, clamped_nodes=root, gravity=(0, 0, -9.81))
    assert any("larger than t_end" in w for w in out["summary"]["warnings"]), out["warnings"]
    assert out["t_final"] == 0.001


def test_scene_run_statuses_and_counters(tmp_path):
    d = ancf.Scene.from_file(SCENES / "pendulum_bricks_plain.toml").to_dict()
    d["dynamics"].update(t_end=0.02, output_every=1)
    d["output"]["vtu_every"] = 0
    scene = ancf.Scene.from_dict(d)
    out = scene.run(out_dir=tmp_path / "ok")
    assert isinstance(out["status"], ancf.Status) and out["status"] == "finished"
    finished = json.loads((tmp_path / "ok" / "summary.json").read_text())
    assert finished["status"] == "finished" and finished["warnings"] == []
    assert finished["t_final"] == 0.02 == out["summary"]["t_final"]
    assert [c["name"] for c in finished["columns"]][0] == "t"
    # stopped by the callback: status "stopped" there and in summary.json, every counter kept
    out = scene.run(callback=lambda info: info["step"] >= 3, out_dir=tmp_path / "stop")
    assert out["status"] == "stopped" and out["summary"]["status"] == "stopped"
    stopped = json.loads((tmp_path / "stop" / "summary.json").read_text())
    assert stopped["status"] == "stopped"
    assert set(finished) <= set(stopped), set(finished) - set(stopped)
    assert set(k for k in finished if k not in ("scene", "columns", "probe_rows")) <= set(
        out["summary"]
    )
    assert out["summary"]["steps"] == 3


def test_a_failed_scene_run_keeps_the_counters(tmp_path):
    d = ancf.Scene.from_file(SCENES / "pendulum_bricks_curvature.toml").to_dict()
    d["material"]["young_modulus"] = 1.2e2
    d["joint"][0]["drive"]["rate"] = 400.0
    d["dynamics"].update(t_end=1.0, output_every=1)
    d["output"]["vtu_every"] = 0
    with pytest.raises(ancf.AncfError) as exc:
        ancf.Scene.from_dict(d).run(out_dir=tmp_path / "fail")
    partial = exc.value.partial
    assert partial["status"] == "failed"
    summ = partial["summary"]
    for k in ("steps", "rejected_steps", "newton_iterations", "factorizations", "wall_time_s"):
        assert k in summ, k
    assert summ["rejected_steps"] >= 1 and 0 < summ["t_final"] < 1.0
    on_disk = json.loads((tmp_path / "fail" / "summary.json").read_text())
    assert on_disk["status"] == "failed" and on_disk["steps"] == summ["steps"]
