"""Figs. 24-25 of the paper: the gradient jump against the number of elements, without the
curvature conditions: at C = (0.5, 0.25, 0.5) on brick meshes (Fig. 24) and at D = (0.75, 0.25,
0) on tet meshes (Fig. 25). The runs are a study (Dask tasks with a ``client``); a mesh on which
the point is not on an element interface is a failed row with the probe's error.

Headline numbers: per mesh the element count, DOF and the largest |Delta r_x1(1)| over the run.
The paper: refinement shrinks the jump but does not remove it.
"""

from __future__ import annotations

from ..studies import Run
from . import _sloshing
from ._common import execute_outputs, finite_max, pyplot, save

TITLE = r"Figs. 24-25: sloshing, gradient jump at C (bricks) and D (tets) vs elements"
POINTS = {"bricks": ("C", [0.5, 0.25, 0.5]), "tets": ("D", [0.75, 0.25, 0.0])}


def unavailable() -> str | None:
    return _sloshing.unavailable()


def ladders(fast: bool) -> dict:
    """The meshes (``mesh.cells``; tets: 5 per cell). C lies on an edge of the n^3 brick meshes
    and D on the bottom face of the 5-tet block (a failed row there until the probe resolves
    edges)."""
    if fast:
        return {"bricks": [[2, 1, 1], [4, 1, 1], [6, 1, 1]], "tets": [[1, 1, 1], [2, 2, 2]]}
    return {
        "bricks": [[2, 1, 1], [4, 1, 1], [6, 1, 1], [4, 4, 4], [6, 6, 6]],
        "tets": [[1, 1, 1], [2, 2, 2], [4, 4, 4]],
    }


def runs(fast: bool) -> list:
    out = []
    for mesh, ladder in ladders(fast).items():
        name, point = POINTS[mesh]
        d = _sloshing.scene(mesh, "plain", fast)
        d["dynamics"]["output_every"] = 1
        # the direction picks the pair across X1 where the point lies on an edge (C on n^3)
        d["probe"] = [
            {"name": name, "kind": "gradient_jump", "point": point, "direction": [1.0, 0.0, 0.0]}
        ]
        for cells in ladder:
            tag = "x".join(map(str, cells))
            out.append(Run(d, {"mesh.cells": cells}, name=f"{mesh} {tag}", series=True))
    return out


def run(fast: bool = False, client=None) -> dict:
    rows, outs = execute_outputs(runs(fast), client)
    table = []
    for r, o in zip(rows, outs):
        mesh, cells = r["name"].split()
        n = 1
        for c in cells.split("x"):
            n *= int(c)
        name = POINTS[mesh][0]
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
    return {"table": table}


def plot(result: dict, path) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, mesh, fig_no in zip(axes, _sloshing.MESHES, (24, 25)):
        rows = [r for r in result["table"] if r["mesh"] == mesh and r["status"] == "ok"]
        ax.loglog([r["elements"] for r in rows], [r["max_jump_x1"] for r in rows], "o-")
        name = POINTS[mesh][0]
        ax.set_title(f"Fig. {fig_no}: {mesh}, jump at {name}")
        ax.set_xlabel("number of elements")
        ax.set_ylabel(rf"max $|\Delta\mathbf{{r}}_{{x_1}}(1)|$ at {name} [-]")
    fig.suptitle(TITLE)
    save(fig, path)
