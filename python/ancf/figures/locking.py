"""Beyond the paper: the locking study of the fluid. The first sloshing frequency omega_1 of the
1 m cube filled 1 m, against the penalty k, with the plain penalty and the locking-free option
(``material.incompressibility = "mixed"``, from the fluid work), against potential flow
``omega_1 = sqrt(g k1 tanh(k1 h))``, ``k1 = pi / L`` (5.538 rad/s for L = h = 1 m).

The free oscillation: the container (``sloshing_bricks_plain`` on a finer brick mesh) is moved
by a 1 cm smooth step in X1 over the first 0.3 s and then held; omega_1 from the zero crossings
of the mass centre's X1 about its mean after the push. The runs are a study.

Headline numbers: omega_1 and its relative error per (option, k). The issue's goal: the mixed
option within 0.5% from k = 1e6 to 1e9; the penalty drifts for k >= 1e7 (locking).
"""

from __future__ import annotations

import numpy as np

from ..studies import Run
from . import _sloshing
from ._common import execute_outputs, probe_of_kind, pyplot, save, scene_dict

TITLE = r"Locking study: first sloshing frequency $\omega_1$ vs penalty k"
G = 9.81
OMEGA_THEORY = float(np.sqrt(G * np.pi * np.tanh(np.pi)))
PUSH = {"x": {"table": {"t": [0.0, 0.1, 0.2, 0.3, 1e3], "v": [0.0, 0.002, 0.008, 0.01, 0.01]}}}


def unavailable() -> str | None:
    why = _sloshing.unavailable("mass_centre")
    if why:
        return why
    try:
        from .. import Scene

        d = scene_dict("sloshing_bricks_plain")
        d["material"]["incompressibility"] = "mixed"
        Scene.from_dict(d)
    except Exception as exc:
        return f"no locking-free option (material.incompressibility = 'mixed') here: {exc}"
    return None


def settings(fast: bool) -> dict:
    if fast:
        return dict(cells=[2, 2, 2], ks=[1e6, 1e8], t_end=3.0)
    return dict(cells=[4, 4, 4], ks=[1e5, 1e6, 1e7, 1e8, 1e9], t_end=6.0)


def frequency(t: np.ndarray, x: np.ndarray, after: float) -> float:
    """omega from the mean spacing of the zero crossings of x - mean(x) for t > after."""
    sel = t > after
    t, y = t[sel], x[sel] - x[sel].mean()
    s = np.signbit(y)
    idx = np.flatnonzero(s[1:] != s[:-1])
    if len(idx) < 3:
        return float("nan")
    tc = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return float(np.pi / np.mean(np.diff(tc)))


def runs(fast: bool) -> list:
    cfg = settings(fast)
    d = scene_dict("sloshing_bricks_plain")
    d["mesh"]["cells"] = cfg["cells"]
    d["dynamics"].update(t_end=cfg["t_end"], output_every=1)
    d["container"]["motion"] = PUSH
    out = []
    for option in ("penalty", "mixed"):
        for k in cfg["ks"]:
            over = {"material.bulk_modulus": k, "material.incompressibility": option}
            out.append(Run(d, over, name=f"{option} k={k:g}", series=True))
    return out


def run(fast: bool = False, client=None) -> dict:
    items = runs(fast)
    mc = probe_of_kind(items[0].scene, "mass_centre")
    rows, outs = execute_outputs(items, client)
    table = []
    for r, row, o in zip(items, rows, outs):
        w = frequency(np.asarray(o["t"]), np.asarray(o[f"{mc}_x"]), 0.5) if o else float("nan")
        table.append(
            dict(
                option=r.overrides["material.incompressibility"],
                k=r.overrides["material.bulk_modulus"],
                omega_1=w,
                relative_error=w / OMEGA_THEORY - 1.0,
                wall_time=row.get("wall_time"),
                status=row["status"],
                error=row.get("error", ""),
            )
        )
    return {"table": table, "omega_theory": OMEGA_THEORY}


def plot(result: dict, path) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, option in enumerate(("penalty", "mixed")):
        rows = [r for r in result["table"] if r["option"] == option and r["status"] == "ok"]
        ax.semilogx(
            [r["k"] for r in rows], [r["omega_1"] for r in rows], "o-", color=f"C{i}", label=option
        )
    ax.axhline(
        result["omega_theory"],
        color="k",
        ls=":",
        label=r"potential flow $\sqrt{g k_1 \tanh k_1 h}$",
    )
    ax.set_xlabel("penalty k [Pa]")
    ax.set_ylabel(r"$\omega_1$ [rad/s]")
    ax.set_title(TITLE)
    ax.legend()
    save(fig, path)
