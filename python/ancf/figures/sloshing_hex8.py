"""Fig. 26 of the paper: ANCF against the conventional 8-node brick (the paper: LS-DYNA's
Lagrangian hex8, here this code's ``element = "hex8"``) on the sloshing cube without curvature
conditions: the X3 displacement of the surface corner (1, 1, 1) (the scenes' probe "S")
for the ANCF 6 x 6 x 6 brick mesh and a ladder of hex8 meshes. The runs are a study.

Headline numbers: per mesh the DOF, the wall time and the largest difference of the history
from the ANCF one, relative to the ANCF amplitude. The paper's claim: 6^3 ANCF bricks converge
where the conventional element needs about 60^3.
"""

from __future__ import annotations

import numpy as np

from ..studies import Run
from . import _sloshing
from ._common import execute_outputs, pyplot, save, scene_dict

TITLE = "Fig. 26: sloshing, ANCF bricks vs hex8 meshes, X3 displacement of the corner (1, 1, 1)"
POINT = [1.0, 1.0, 1.0]


def unavailable() -> str | None:
    """None when this build ships the sloshing scenes and has the hex8 element, else the reason."""
    why = _sloshing.unavailable()
    if why:
        return why
    try:
        from .. import Scene

        d = scene_dict("sloshing_bricks_plain")
        d["mesh"] = dict(d["mesh"], element="hex8", cells=[2, 2, 2])
        Scene.from_dict(d)
    except Exception as exc:  # no hex8 element in this build
        return f"the hex8 element is not available here: {exc}"
    return None


def ladder(fast: bool) -> dict:
    """The meshes (``mesh.cells``), ``{"ancf": cells, "hex8": [cells, ...]}``: fast 2^3 ANCF
    bricks against hex8 4^3 and 8^3, full 6^3 against 6^3 and 12^3."""
    if fast:
        return {"ancf": [2, 2, 2], "hex8": [[4, 4, 4], [8, 8, 8]]}
    # 16^3 for 5 s alone takes about 20 min on 2 cores, 24^3 (the paper goes to 60^3) most of an
    # hour: the report stops at 12^3; the longer ladder is scripts/hex8_ladder.py (measured to 20^3
    # for 2 s: differences 0.48, 0.15, 0.091, 0.060 at 6^3, 12^3, 16^3, 20^3)
    return {"ancf": [6, 6, 6], "hex8": [[6, 6, 6], [12, 12, 12]]}


def runs(fast: bool) -> list:
    """The study (``ancf.Run``, ``series=True``): the ANCF run first, then one per hex8 mesh of
    :func:`ladder`, on ``sloshing_bricks_plain`` without curvature conditions and with the
    single position probe "P" at the corner (1, 1, 1)."""
    base = _sloshing.scene("bricks", "plain", fast)
    base["dynamics"]["output_every"] = 1
    base["probe"] = [{"name": "P", "kind": "position", "point": POINT}]
    base.get("constraints", {})["curvature_on_interfaces"] = False
    cfg = ladder(fast)
    tag = "x".join(map(str, cfg["ancf"]))
    out = [Run(base, {"mesh.cells": cfg["ancf"]}, name=f"ancf {tag}", series=True)]
    for cells in cfg["hex8"]:
        out.append(
            Run(
                base,
                {"mesh.element": "hex8", "mesh.cells": cells},
                name=f"hex8 {'x'.join(map(str, cells))}",
                series=True,
            )
        )
    return out


def run(fast: bool = False, client=None) -> dict:
    """Run the study (on a Dask ``client`` if given; ``fast``: the short ladder, 1 s instead of
    5 s): ``series`` per mesh name (t, u3 of the corner) and ``table``, a row per mesh (mesh,
    dof, wall_time, status, error and, where both histories exist, ``max_difference_to_ancf``
    relative to the ANCF amplitude)."""
    items = runs(fast)
    rows, outs = execute_outputs(items, client)
    series, table = {}, []
    for r, o in zip(items, outs):
        if o is not None:
            series[r.name] = dict(t=np.asarray(o["t"]), u3=np.asarray(o["P_z"]) - o["P_z"][0])
    ref = series.get(items[0].name)
    for r, row in zip(items, rows):
        rec = dict(
            mesh=r.name,
            dof=row.get("n_dofs"),
            wall_time=row.get("wall_time"),
            status=row["status"],
            error=row.get("error", ""),
        )
        s = series.get(r.name)
        if s is not None and ref is not None:
            n = min(len(s["u3"]), len(ref["u3"]))
            amp = max(float(np.abs(ref["u3"]).max()), 1e-300)
            rec["max_difference_to_ancf"] = float(np.abs(s["u3"][:n] - ref["u3"][:n]).max()) / amp
        table.append(rec)
    return {"series": series, "table": table}


def plot(result: dict, path) -> None:
    """Fig. 26: u3 of the corner (1, 1, 1) against t, ANCF solid, hex8 dashed, from ``result``
    of :func:`run`; a PNG at ``path``."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, s in result["series"].items():
        ax.plot(s["t"], s["u3"], "-" if name.startswith("ancf") else "--", label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("$u_3$ at $X = (1, 1, 1)$ [m]")
    ax.legend()
    ax.set_title(TITLE, fontsize=10)
    save(fig, path)
