"""Scene.run(out_dir=..., resume=True): a run stopped by its callback continues from the
checkpoint it left, to files bitwise the uninterrupted run's; a changed scene is refused naming
the field (issue 21 point 2; the CLI's tests are crates/ancf-cli/tests/restart.rs)."""

from pathlib import Path

import pytest

import ancf

SCENES = Path(__file__).resolve().parents[1] / "python" / "ancf" / "scenes"


def _scene(**dynamics):
    d = ancf.Scene.from_file(SCENES / "pendulum_bricks_plain.toml").to_dict()
    d["dynamics"].update(t_end=0.03, output_every=4, **dynamics)
    d["output"]["vtu_every"] = 0
    d["output"]["checkpoint_every"] = 5
    return ancf.Scene.from_dict(d)


# a 2^3-brick fluid cube in a tank shaken along x (wall forces and wall work): 30 steps
FLUID = (Path(__file__).parent / "data" / "restart_fluid.toml").read_text()

# the summary's counters and energies a resumed run must reproduce (shared with the CLI's test)
COUNTERS = tuple((Path(__file__).parent / "data" / "resume_counters.txt").read_text().split())


def _stopped_twice(scene, tmp_path, k1, k2):
    """The uninterrupted run in a; in b stopped by the callback at the rows of steps k1 and k2
    (output steps, not checkpoint steps), resumed twice to the end: the same run."""
    whole = scene.run(out_dir=tmp_path / "a")
    assert whole["status"] == "finished"
    b = tmp_path / "b"
    out = scene.run(callback=lambda info: info["step"] >= k1, out_dir=b)
    assert out["status"] == "stopped"
    assert out["summary"]["steps"] == k1
    assert (b / "checkpoint.bin").exists()
    mid = scene.run(callback=lambda info: info["step"] >= k2, out_dir=b, resume=True)
    assert mid["status"] == "stopped"
    assert mid["summary"]["steps"] == k2
    # the resumed call's rows: those after the checkpoint
    assert mid["t"][0] > out["t"][-1]
    rest = scene.run(out_dir=b, resume=True)
    assert rest["status"] == "finished"
    pa = (tmp_path / "a" / "probes.csv").read_text()
    pb = (b / "probes.csv").read_text()
    assert pa == pb
    for k in COUNTERS:
        assert rest["summary"][k] == whole["summary"][k], k
    assert rest["t"][-1] == whole["t"][-1]
    assert rest["state"].tobytes() == whole["state"].tobytes()
    # every row of the three calls is the uninterrupted run's row, bitwise
    t = list(out["t"]) + list(mid["t"]) + list(rest["t"])
    assert t == list(whole["t"])
    for c in whole:
        if c not in ("t", "state", "summary", "status"):
            assert list(out[c]) + list(mid[c]) + list(rest[c]) == list(whole[c]), c
    # a finished run is not resumed
    with pytest.raises(ancf.AncfError, match=r"finished \(summary\.json\)"):
        scene.run(out_dir=b, resume=True)
    return whole


def test_bodies_and_joints_stopped_twice_resume_bitwise(tmp_path):
    # the paper's pendulum (bricks, a body, joints): 15 steps, rows every 4, checkpoints
    # every 5: stops at the rows of steps 4 and 8
    _stopped_twice(_scene(), tmp_path, 4, 8)


def test_a_fluid_with_walls_stopped_twice_resumes_bitwise(tmp_path):
    whole = _stopped_twice(ancf.Scene.from_toml(FLUID), tmp_path, 8, 16)
    assert whole["wall_work"][-1] != 0.0


def test_resume_refuses_a_changed_scene_and_a_folder_without_checkpoint(tmp_path):
    scene = _scene()
    scene.run(callback=lambda info: info["step"] >= 4, out_dir=tmp_path / "b")
    with pytest.raises(ancf.AncfError, match=r"dynamics\.dt: 0\.002 -> 0\.001"):
        _scene(dt=1e-3).run(out_dir=tmp_path / "b", resume=True)
    with pytest.raises(ancf.AncfError, match="checkpoint.bin"):
        scene.run(out_dir=tmp_path / "empty", resume=True)
    with pytest.raises(ValueError, match="out_dir"):
        scene.run(resume=True)
