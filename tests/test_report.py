"""``ancf report --fast``: the CI smoke run of the report (every available figure present and
embedded, the scene table's numbers, the stability matrix all passing); without matplotlib one
message naming the extra, exit code 2, no work and no ``index.html``; the page's text is rendered
(no RST or mathtext markup) and its tables are labelled in words with units."""

from __future__ import annotations

import json
import re
import sys

import pytest

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::ResourceWarning")


def test_report_fast(tmp_path):
    from ancf import figures
    from ancf.__main__ import main

    pytest.importorskip("matplotlib")
    pytest.importorskip("distributed")
    out = tmp_path / "r"
    assert main(["report", "--fast", "--out", str(out), "--workers", "2"]) == 0
    page = (out / "index.html").read_text()
    data = json.loads((out / "report.json").read_text())
    for g in data["groups"]:
        if figures.unavailable(g["group"]) is None:
            assert g["status"] == "finished", g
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


def test_missing_matplotlib_is_one_message_exit_2_and_no_page(tmp_path, monkeypatch, capsys):
    """matplotlib made unimportable (``sys.modules[name] = None``): the report stops before any
    work (no run, no Dask cluster) with one line naming the extra, exit code 2, no index.html."""
    from ancf import report
    from ancf.__main__ import main

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert report.missing_dependencies() == [("matplotlib", "plot")]

    def no_work(*args, **kwargs):
        raise AssertionError("the report started work without its dependencies")

    monkeypatch.setattr(report, "build", no_work)
    monkeypatch.setattr(report, "client_from_args", no_work)
    out = tmp_path / "r"
    assert main(["report", "--fast", "--out", str(out), "--no-dask"]) == 2
    err = capsys.readouterr().err
    assert err.count('pip install "ancf[plot]"') == 1, err
    assert "Traceback" not in err and "ImportError" not in err, err
    assert not (out / "index.html").exists()


def _fake_report(tmp_path) -> dict:
    """The report's data for every figure group as if each had run (a 1-pixel PNG), with the
    headline numbers the groups produce."""
    from ancf import figures

    png = tmp_path / "x.png"
    png.write_bytes(b"\x89PNG\r\n\x1a\n")
    numbers = {
        "pendulum_tip": {"max_rigid_deviation_bricks_plain": 0.01, "min_u3_tets_curvature": -0.2},
        "work_precision": {
            "order_rho_0.8": 2.01,
            "t_end": 0.25,
            "table": [{"rho_inf": 0.8, "dt": 0.002, "steps": 125, "wall_time": 1.5, "error": 1e-5}],
        },
        "pendulum_jump": {"max_jump_x1_bricks_plain": 0.3, "max_jump_tets_curvature": 1e-12},
    }
    groups = []
    for name in figures.names():
        mod = figures.group(name)
        groups.append(
            dict(
                group=name,
                title=figures.GROUPS[name],
                status="ok",
                seconds=1.0,
                png=png.name,
                numbers=numbers.get(name, {"max_jump_bricks_plain": 0.1}),
                doc=(mod.__doc__ or "").strip().split("\n\n")[0],
            )
        )
    scenes = [dict(scene="cantilever", element="brick", dof=816, constraint_rows=0, reduced_dof=0)]
    return dict(fast=True, seconds=1.0, groups=groups, scenes=scenes, stability=[], environment={})


def test_page_text_is_rendered_not_markup(tmp_path):
    """Every group's description goes through the RST renderer: ``ancf.study`` becomes
    <code>ancf.study</code>; no double backquotes, roles or mathtext dollars are left."""
    from ancf import report

    page = report._html(_fake_report(tmp_path), tmp_path)
    text = re.sub(r"src='data:[^']*'", "", page)
    assert "``" not in text and "`" not in text, re.findall(r".{40}`.{40}", text)
    assert ":mod:" not in text and ":func:" not in text
    assert "$" not in text
    assert "<code>ancf.study</code>" in text  # work_precision's doc
    assert report._text("a ``x`` :mod:`ancf.report` `y` *z*") == (
        "a <code>x</code> <code>ancf.report</code> <code>y</code> <i>z</i>"
    )


def test_tables_are_labelled_in_words_with_units(tmp_path):
    """The number tables say what a number is and its unit, not the variable's name."""
    from ancf import figures, report

    label = report.number_label
    assert label("max_rigid_deviation_bricks_plain", "pendulum_tip") == (
        "largest deviation of the tip from the rigid circle, bricks, plain (fraction of the length)"
    )
    assert label("min_u3_tets_curvature", "pendulum_tip") == (
        "lowest tip X3 displacement, tetrahedra, curvature conditions (m)"
    )
    assert label("max_u3_difference_bricks", "sloshing_mass_centre").endswith("bricks (m)")
    assert label("order_rho_0.8") == "observed order of the error in dt, \u03c1\u221e = 0.8"
    assert report.column_label("wall_time") == "wall time (s)"
    assert report.column_label("error", "work_precision") == "tip A error (m)"
    page = report._html(_fake_report(tmp_path), tmp_path)
    cells = re.findall(r"<t[dh]>([^<]*)</t[dh]>", page)
    # (the groups' names are identifiers, `--groups` takes them)
    names = [
        c for c in cells if re.fullmatch(r"[a-z0-9]+(_[a-z0-9.]+)+", c) and c not in figures.names()
    ]
    assert not names, names
    assert "<th>step dt (s)</th>" in page and "<th>wall time (s)</th>" in page
