"""Beyond the paper: the soft pendulum whose link is a water-filled sleeve (the shipped
``pendulum_water_link`` scene, issue 20): a Neo-Hookean sleeve (a grid with the bore cut out, 56
ANCF bricks) whose bore holds a water core of 8 ANCF bricks tied to it by the material
interface tie (no slip), on the paper's driven holder (phi = 2 t). The figure shows the tip's
X3 and the water's mass centre in X1 and X3 against time.

Headline numbers: the tip's largest distance from the pivot (m, the link stretches under the
spin) and the water mass centre's largest distance from the pivot (m).
``crates/ancf-core/tests/water_link.rs`` checks the energy budget of the free-swinging link
(1.4e-5 of the largest kinetic energy over 2 s at rho_inf = 1).
"""

from __future__ import annotations

import numpy as np

from ._common import pyplot, run_dict, save, scene_dict

TITLE = "Water-filled soft link: tip A and water mass centre G"


def run(fast: bool = False) -> dict:
    """The shipped run (2 s; ``fast``: 0.2 s): ``series`` (t, A_x, A_z, G_x, G_z) and the
    headline ``tip_reach`` and ``water_reach`` (m from the pivot (0, 0.1, 0.1))."""
    d = scene_dict("pendulum_water_link")
    if fast:
        d["dynamics"]["t_end"] = 0.2
    res = run_dict(d)
    s = {k: list(res[k]) for k in ("t", "A_x", "A_z", "G_x", "G_z")}

    def reach(x, z) -> float:
        return float(np.max(np.hypot(np.asarray(x), np.asarray(z) - 0.1)))

    return {
        "series": s,
        "tip_reach": reach(s["A_x"], s["A_z"]),
        "water_reach": reach(s["G_x"], s["G_z"]),
    }


def plot(result: dict, path) -> None:
    """X3 of the tip and X1, X3 of the water's mass centre against time; a PNG at ``path``."""
    plt = pyplot()
    s = result["series"]
    fig, ax = plt.subplots(figsize=(6.5, 3.5))
    ax.plot(s["t"], s["A_z"], label="tip A, X3")
    ax.plot(s["t"], s["G_x"], label="water G, X1")
    ax.plot(s["t"], s["G_z"], label="water G, X3")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("m")
    ax.set_title(TITLE, fontsize=9)
    ax.legend()
    save(fig, path)
