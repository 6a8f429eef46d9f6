"""``ancf report --fast``: the CI smoke run of the report (every available figure present and
embedded, the scene table's numbers, the stability matrix all passing)."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("matplotlib")

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::ResourceWarning")


def test_report_fast(tmp_path):
    from ancf import figures
    from ancf.__main__ import main

    pytest.importorskip("distributed")
    out = tmp_path / "r"
    assert main(["report", "--fast", "--out", str(out), "--workers", "2"]) == 0
    page = (out / "index.html").read_text()
    data = json.loads((out / "report.json").read_text())
    for g in data["groups"]:
        if figures.unavailable(g["group"]) is None:
            assert g["status"] == "ok", g
            assert f"alt='{g['group']}' src='data:image/png;base64," in page
        else:
            assert g["status"] == "not run" and g["reason"]
    scenes = {s["scene"]: s for s in data["scenes"]}
    # the paper's two bricks: 144 DOF; with the holder body and its joints the README's
    # pendulum keeps 115 coordinates of the augmented system, 41 rows of full rank
    b = scenes["pendulum_bricks_curvature"]
    assert (b["dof"], b["constraint_rows"], b["constraint_rank"]) == (144, 41, 41)
    assert b["reduced_dof"] == 115
    assert scenes["cantilever"]["dof"] == 816
    assert all(s["pass"] for s in data["stability"]), data["stability"]
    assert "git commit" in data["environment"] and "Stability matrix" in page
