"""Beyond the paper: water in a soft-walled tank (the shipped ``soft_tank`` scene, issue 20). The
paper's sloshing cube (two ANCF bricks of water) slips along the inner faces of a Neo-Hookean
tank of 22 bricks (a grid with the water's box cut out, ``kind = "slip"`` tie) whose base is
shaken as the sloshing scenes shake their container, ``0.3 sin(3 t)``. The figure shows the
water's mass centre along the shake in the soft tank and in the rigid container
(``sloshing_bricks_plain``), and how far the top of the x+ wall bends away from the base.

Headline numbers: the largest difference of the mass centre's X1 between the soft tank and the
rigid container (m), and the largest bending of the wall's top (m). ``crates/ancf-core/tests/
soft_tank.rs`` shows the convergence to the rigid container as the modulus grows (sloshing
frequency and base force: 1.0e-3 and 2.9e-3 at 1e8 Pa, 1e-6 and 3e-5 at 1e10 Pa).
"""

from __future__ import annotations

import numpy as np

from ._common import pyplot, run_dict, save, scene_dict

TITLE = "Soft tank: water mass centre X1, soft walls (E = 1e7 Pa) against the rigid container"


def run(fast: bool = False) -> dict:
    """Both runs to 5 s (``fast``: 1.5 s): ``series`` per case (t, G_x) and the wall top's
    bending (t, W_x - 1.1 - 0.3 sin 3t), headline ``mass_centre_difference`` and
    ``wall_bending`` (m)."""
    t_end = 1.5 if fast else 5.0
    out: dict = {"series": {}}
    for case, name in (("soft tank", "soft_tank"), ("rigid container", "sloshing_bricks_plain")):
        d = scene_dict(name)
        d["dynamics"]["t_end"] = t_end
        res = run_dict(d)
        out["series"][case] = dict(t=list(res["t"]), x=list(res["G_x"]))
        if name == "soft_tank":
            t = np.asarray(res["t"])
            bend = np.asarray(res["W_x"]) - 1.1 - 0.3 * np.sin(3.0 * t)
            out["bending"] = dict(t=t.tolist(), x=bend.tolist())
    a, b = (np.asarray(out["series"][c]["x"]) for c in ("soft tank", "rigid container"))
    n = min(len(a), len(b))
    out["mass_centre_difference"] = float(np.max(np.abs(a[:n] - b[:n])))
    out["wall_bending"] = float(np.max(np.abs(out["bending"]["x"])))
    return out


def plot(result: dict, path) -> None:
    """The mass centre's X1 in both tanks (top) and the wall top's bending (bottom); a PNG at
    ``path``."""
    plt = pyplot()
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(6.5, 5), sharex=True)
    for case, s in result["series"].items():
        ax.plot(s["t"], s["x"], label=case)
    ax.set_ylabel("water mass centre X1 (m)")
    ax.set_title(TITLE, fontsize=9)
    ax.legend()
    b = result["bending"]
    bx.plot(b["t"], np.asarray(b["x"]) * 1e3)
    bx.set_xlabel("t (s)")
    bx.set_ylabel("x+ wall top bending (mm)")
    save(fig, path)
