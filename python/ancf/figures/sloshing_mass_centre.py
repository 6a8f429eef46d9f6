"""Figs. 18-21 of the paper: the X3 displacement and velocity of the fluid's mass centre in the
sloshing cube, bricks (Figs. 18-19) and tets (Figs. 20-21), without and with the curvature
conditions (the ``mass_centre`` probe).

Headline numbers: per run the extreme X3 displacement and velocity of the mass centre, and per
mesh the largest difference plain vs curvature (the paper: larger for the tets). A physical
bound: the fluid cannot gain potential energy beyond the work of the walls, so the mass centre
rises by millimetres, far below the container amplitude 0.3 m.
"""

from __future__ import annotations

import numpy as np

from . import _sloshing
from ._common import plot_u3_v3_grid

TITLE = r"Figs. 18-21: sloshing, mass centre $X_3$ displacement and velocity"


def unavailable() -> str | None:
    """None when this build ships the sloshing scenes with a ``mass_centre`` probe, else the
    reason."""
    return _sloshing.unavailable("mass_centre")


def run(fast: bool = False) -> dict:
    """The four sloshing runs (``fast``: 1 s instead of 5 s): ``series`` per
    ``<mesh>_<variant>`` (t, the X3 displacement u3 and velocity v3 of the mass centre) and the
    headline numbers ``max_abs_u3_<key>``, ``max_abs_v3_<key>`` and ``max_u3_difference_<mesh>``
    (plain vs curvature)."""
    out: dict = {"series": {}}
    for mesh in _sloshing.MESHES:
        for variant in _sloshing.VARIANTS:
            r = _sloshing.run(mesh, variant, fast)
            key = f"{mesh}_{variant}"
            u3 = r["z"] - r["z"][0]
            out["series"][key] = dict(t=r["t"], u3=u3, v3=r["vz"])
            out[f"max_abs_u3_{key}"] = float(np.abs(u3).max())
            out[f"max_abs_v3_{key}"] = float(np.abs(r["vz"]).max())
        p, c = out["series"][f"{mesh}_plain"], out["series"][f"{mesh}_curvature"]
        n = min(len(p["u3"]), len(c["u3"]))
        out[f"max_u3_difference_{mesh}"] = float(np.abs(p["u3"][:n] - c["u3"][:n]).max())
    return out


def plot(result: dict, path) -> None:
    """Figs. 18-21 as a 2 x 2 grid: u3 (top) and v3 (bottom) of the mass centre against t,
    bricks left, tets right, plain solid, curvature dashed, from ``result`` of :func:`run`; a
    PNG at ``path``."""
    plot_u3_v3_grid(result["series"], _sloshing.MESHES, 18, "mass centre", TITLE, path)
