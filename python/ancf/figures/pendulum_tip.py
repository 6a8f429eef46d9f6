"""Figs. 5-8 of the paper: the X3 displacement and velocity of the tip point A of the soft
pendulum, bricks (Figs. 5-6) and tets (Figs. 7-8), without and with the curvature conditions.

Headline numbers: per run the extreme X3 displacement and velocity of A, and the largest
distance of A from the driven rigid rotation (the holder turns at phi' = 2 omega = 2 rad/s about
X2 through (0, *, 0.1); a rigid bar would put the tip at X3 = 0.1 - a sin(phi)), relative to the
bar length a; and per mesh the largest difference plain vs curvature of the X3 displacement
(the paper: the conditions change the tets' motion more than the bricks').
"""

from __future__ import annotations

import numpy as np

from . import _pendulum
from ._common import plot_u3_v3_grid

TITLE = r"Figs. 5-8: tip A, $X_3$ displacement and velocity (soft pendulum)"


def run(fast: bool = False) -> dict:
    """The four soft-pendulum runs (``fast``: 1 s instead of 2 s): ``series`` per
    ``<mesh>_<variant>`` (t, the X3 displacement u3 and velocity v3 of the tip A) and the
    headline numbers ``min_u3_<key>``, ``max_abs_v3_<key>``, ``max_rigid_deviation_<key>``
    (relative to the bar length a) and ``max_u3_difference_<mesh>`` (plain vs curvature,
    relative to a)."""
    runs = _pendulum.all_runs(fast)
    out: dict = {"series": {}}
    for (mesh, variant), r in runs.items():
        t, tip, v = r["t"], r["tip"], r["tip_v"]
        u3 = tip[:, 2] - tip[0, 2]
        a = _pendulum.LENGTH[mesh]
        phi = _pendulum.OMEGA * t
        rigid = np.stack([a * np.cos(phi), 0.1 + 0.0 * t, 0.1 - a * np.sin(phi)], axis=1)
        key = f"{mesh}_{variant}"
        out["series"][key] = dict(t=t, u3=u3, v3=v[:, 2])
        out[f"min_u3_{key}"] = float(u3.min())
        out[f"max_abs_v3_{key}"] = float(np.abs(v[:, 2]).max())
        dev = np.linalg.norm(tip[:, [0, 2]] - rigid[:, [0, 2]], axis=1)
        out[f"max_rigid_deviation_{key}"] = float(dev.max() / a)
    for mesh in _pendulum.MESHES:
        p, c = out["series"][f"{mesh}_plain"], out["series"][f"{mesh}_curvature"]
        a = _pendulum.LENGTH[mesh]
        out[f"max_u3_difference_{mesh}"] = float(np.abs(p["u3"] - c["u3"]).max() / a)
    return out


def plot(result: dict, path) -> None:
    """Figs. 5-8 as a 2 x 2 grid: u3 (top) and v3 (bottom) of the tip A against t, bricks left,
    tets right, plain solid, curvature dashed, from ``result`` of :func:`run`; a PNG at
    ``path``."""
    plot_u3_v3_grid(result["series"], _pendulum.MESHES, 5, "tip A", TITLE, path)
