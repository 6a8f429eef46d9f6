"""Figs. 22-23 of the paper: the gradient jump at B and the CPU time against the penalty
coefficient k (``material.bulk_modulus``) of the sloshing cube, bricks and tets without the
curvature conditions. The runs are a study (Dask tasks with a ``client``).

Headline numbers: per mesh and k the largest |Delta r_x1(1)| at B and the wall time. The paper:
the jump decreases as k grows (the penalty forces the fluid towards incompressible, smooth
motion) and the CPU time grows.
"""

from __future__ import annotations

from .._status import is_finished
from ..studies import Run
from . import _sloshing
from ._common import execute_outputs, pyplot, save

TITLE = r"Figs. 22-23: sloshing, jump $\Delta\mathbf{r}_{x_1}(1)$ at B and CPU time vs penalty k"


def unavailable() -> str | None:
    """None when this build ships the four sloshing scenes, else the reason (a missing scene)."""
    return _sloshing.unavailable()


def penalties(fast: bool) -> list[float]:
    """The penalties k (Pa), a decade apart: 1e5 .. 1e7 fast, 1e4 .. 1e8 full."""
    return [1e5, 1e6, 1e7] if fast else [1e4, 1e5, 1e6, 1e7, 1e8]


def runs(fast: bool) -> list:
    """The study (``ancf.Run``, ``series=True``): per mesh the plain sloshing scene once per k
    of :func:`penalties` (``material.bulk_modulus``)."""
    out = []
    for mesh in _sloshing.MESHES:
        d = _sloshing.scene(mesh, "plain", fast)
        d["dynamics"]["output_every"] = 1
        for k in penalties(fast):
            out.append(Run(d, {"material.bulk_modulus": k}, name=f"{mesh} k={k:g}", series=True))
    return out


def run(fast: bool = False, client=None) -> dict:
    """Run the study (on a Dask ``client`` if given; ``fast``: fewer k, 1 s instead of 5 s):
    ``table``, a row per (mesh, k) with status, ``max_jump_x1`` (the largest |Delta r_x1(1)| at
    B; nan for a failed run), wall_time and error."""
    import numpy as np

    items = runs(fast)
    rows, outs = execute_outputs(items, client)
    table = []
    for r, row, o in zip(items, rows, outs):
        mesh = r.name.split()[0]
        jump = float(np.abs(o["B_dF11"]).max()) if o is not None else float("nan")
        table.append(
            dict(
                mesh=mesh,
                k=r.overrides["material.bulk_modulus"],
                status=row["status"],
                max_jump_x1=jump,
                wall_time=row.get("wall_time"),
                error=row.get("error", ""),
            )
        )
    return {"table": table}


def plot(result: dict, path) -> None:
    """Fig. 22 (the jump at B) and Fig. 23 (the wall time) against k, log-log, a line per mesh
    (finished rows only), from ``result`` of :func:`run`; a PNG at ``path``."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for i, mesh in enumerate(_sloshing.MESHES):
        rows = [r for r in result["table"] if r["mesh"] == mesh and is_finished(r["status"])]
        k = [r["k"] for r in rows]
        axes[0].loglog(k, [r["max_jump_x1"] for r in rows], "o-", color=f"C{i}", label=mesh)
        axes[1].loglog(k, [r["wall_time"] for r in rows], "o-", color=f"C{i}", label=mesh)
    axes[0].set_ylabel(r"max $|\Delta\mathbf{r}_{x_1}(1)|$ at B [-]")
    axes[0].set_title("Fig. 22: jump at B vs k")
    axes[1].set_ylabel("wall time [s]")
    axes[1].set_title("Fig. 23: CPU time vs k")
    for ax in axes:
        ax.set_xlabel("penalty k [Pa]")
        ax.legend()
    fig.suptitle(TITLE)
    save(fig, path)
