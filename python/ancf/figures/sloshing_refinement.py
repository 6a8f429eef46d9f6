"""Figs. 24-25 of the paper: the gradient jump against the number of elements, without the
curvature conditions: at C = (0.5, 0.25, 0.5) on brick meshes (Fig. 24) and at D on tet meshes
(Fig. 25). The paper's D = (0.75, 0.25, 0) lies on the bottom face's diagonal; our five-tet block's
bottom diagonal is the other one, (0,0,0)-(1,1,0), so the paper's point is inside a boundary face
(no interface there). The probes are the scenes' own: D is the mirror image (0.25, 0.25, 0)
(X1 -> 1 - X1), the jump taken across the diagonal (direction (1, -1, 0)), as in
``sloshing_tets_plain``. The runs are a study (Dask tasks with a ``client``); a mesh on which the
point is not on an element interface is a failed row with the probe's error.

Headline numbers: per mesh the element count, DOF and the largest |Delta r_x1(1)| over the run.
The paper: refinement shrinks the jump but does not remove it.
"""

from __future__ import annotations

from .._status import is_finished
from ..studies import Run
from . import _sloshing
from ._common import execute_outputs, finite_max, pyplot, save

TITLE = r"Figs. 24-25: sloshing, gradient jump at C (bricks) and D (tets) vs elements"
#: the probe of each mesh's scene (``sloshing_<mesh>_plain``) whose jump is plotted
PROBES = {"bricks": "C", "tets": "D"}
#: the paper's points; ours are the scenes' (D mirrored: see the module doc)
PAPER_POINTS = {"C": (0.5, 0.25, 0.5), "D": (0.75, 0.25, 0.0)}


def probe(mesh: str, d: dict) -> dict:
    """The scene's jump probe for ``mesh`` (C on bricks, D on tets)."""
    name = PROBES[mesh]
    for p in d.get("probe", []) or []:
        if p.get("name") == name:
            return dict(p)
    raise KeyError(f"scene sloshing_{mesh}_plain has no probe {name!r}")


def unavailable() -> str | None:
    """None when this build ships the four sloshing scenes, else the reason (a missing scene)."""
    return _sloshing.unavailable()


def ladders(fast: bool) -> dict:
    """The meshes (``mesh.cells``; tets: 5 per cell). C lies on an edge of the n^3 brick meshes
    (the probe's direction picks the pair across X1)."""
    if fast:
        return {"bricks": [[2, 1, 1], [4, 1, 1], [6, 1, 1]], "tets": [[1, 1, 1], [2, 2, 2]]}
    return {
        "bricks": [[2, 1, 1], [4, 1, 1], [6, 1, 1], [4, 4, 4], [6, 6, 6]],
        "tets": [[1, 1, 1], [2, 2, 2], [4, 4, 4]],
    }


def runs(fast: bool) -> list:
    """The study (``ancf.Run``, ``series=True``): per mesh the plain sloshing scene with only
    its jump probe (:func:`probe`), once per ``mesh.cells`` of :func:`ladders`."""
    out = []
    for mesh, ladder in ladders(fast).items():
        d = _sloshing.scene(mesh, "plain", fast)
        d["dynamics"]["output_every"] = 1
        d["probe"] = [probe(mesh, d)]
        for cells in ladder:
            tag = "x".join(map(str, cells))
            out.append(Run(d, {"mesh.cells": cells}, name=f"{mesh} {tag}", series=True))
    return out


def run(fast: bool = False, client=None) -> dict:
    """Run the study (on a Dask ``client`` if given; ``fast``: the shorter ladders, 1 s instead
    of 5 s): ``table``, a row per mesh (mesh, cells, elements, dof, status, error,
    ``max_jump_x1`` at its probe, nan for a failed run, wall_time) and ``points``, probe name ->
    point."""
    items = runs(fast)
    rows, outs = execute_outputs(items, client)
    points = {}
    for r in items:
        p = r.scene["probe"][0]
        points[p["name"]] = [float(x) for x in p["point"]]
    table = []
    for r, o in zip(rows, outs):
        mesh, cells = r["name"].split()
        n = 1
        for c in cells.split("x"):
            n *= int(c)
        name = PROBES[mesh]
        table.append(
            dict(
                mesh=mesh,
                cells=cells,
                elements=n * (5 if mesh == "tets" else 1),
                dof=r.get("n_dofs"),
                status=r["status"],
                error=r.get("error", ""),
                max_jump_x1=finite_max(o[f"{name}_dF11"]) if o is not None else float("nan"),
                wall_time=r.get("wall_time"),
            )
        )
    return {"table": table, "points": points}


def plot(result: dict, path) -> None:
    """Fig. 24 (bricks, at C) and Fig. 25 (tets, at D): the largest jump against the number of
    elements, log-log (finished rows only), noting a point that differs from the paper's, from
    ``result`` of :func:`run`; a PNG at ``path``."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, mesh, fig_no in zip(axes, _sloshing.MESHES, (24, 25)):
        rows = [r for r in result["table"] if r["mesh"] == mesh and is_finished(r["status"])]
        ax.loglog([r["elements"] for r in rows], [r["max_jump_x1"] for r in rows], "o-")
        name = PROBES[mesh]
        x = result.get("points", {}).get(name, PAPER_POINTS[name])
        at = f"{name} = ({', '.join(f'{v:g}' for v in x)})"
        if tuple(x) != PAPER_POINTS[name]:
            at += f"\n(the paper's {name} = {PAPER_POINTS[name]} is inside a boundary face here)"
        ax.set_title(f"Fig. {fig_no}: {mesh}, jump at {at}", fontsize=9)
        ax.set_xlabel("number of elements")
        ax.set_ylabel(rf"max $|\Delta\mathbf{{r}}_{{x_1}}(1)|$ at {name} [-]")
    fig.suptitle(TITLE)
    save(fig, path)
