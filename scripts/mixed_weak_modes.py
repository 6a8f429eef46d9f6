"""Issue 21 point 4: do the locking-free fluid's weakly unstable modes grow on long runs?

The linearized hydrostatic state of the mixed form (``incompressibility = "mixed"``, k = 1e8,
4^3 bricks) has 12 modes with omega^2 < 0, the lowest about -0.06 s^-2: an e-folding time of
about 4 s for a mode that grew as the linearization says. This script runs the paper's sloshing
cube (``scenes/sloshing_bricks_plain.toml``: 1 m tank of water, gravity, rho_inf = 0.8) with the
mixed form at k = 1e8 on n^3 bricks

- at rest (no tank motion) for ``--rest`` seconds (default 60): the gravity settling excites every
  mode at t = 0; a growing mode shows as a kinetic energy that stops decaying and rises (by
  e^(2 t / 4 s), a factor 1e12 over 55 s, for the linearization's lowest mode), and
- forced (the paper's x1_c = 0.3 sin 3t) for ``--forced`` seconds (default 20): a growing mode
  shows as a kinetic energy that drifts up from period to period, and as a mass-centre history
  that departs from the stable penalty run's (k = 1e6, ``--reference``).

Per run it prints the largest kinetic energy in windows of the run and the fitted rate
``d ln KE / dt`` over the second half (negative: decaying; a growing mode of e-folding time tau
gives +2 / tau = +0.5 s^-1), and writes everything to ``--out`` (JSON).

    python scripts/mixed_weak_modes.py                       # 4^3 and 6^3, 60 s / 20 s (hours)
    python scripts/mixed_weak_modes.py --cells 4 --rest 60 --forced 0
    python scripts/mixed_weak_modes.py --cells 2 --rest 20 --forced 0 --rho-inf 1.0

A study, not a test (the 6^3 60 s run takes tens of minutes).
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np
from bench_sloshing import sloshing_dict  # scripts/ is on sys.path when run as a script

import ancf


def scene(cells: int, form: str, k: float, t_end: float, forced: bool, rho_inf: float | None):
    d = sloshing_dict("sloshing_bricks_plain", cells, form, k, t_end)
    d["dynamics"]["output_every"] = 2 if forced else 10
    if rho_inf is not None:
        d["dynamics"]["rho_inf"] = rho_inf
    if not forced:
        del d["container"]["motion"]
    return ancf.Scene.from_dict(d)


def windows(t: np.ndarray, ke: np.ndarray, t_end: float) -> list[dict]:
    edges = [0.0, 5.0, 10.0, 20.0, 40.0, 60.0, math.inf]
    out = []
    for a, b in zip(edges, edges[1:]):
        m = (t >= a) & (t < min(b, t_end + 1e-9))
        if a < t_end and m.any():
            out.append({"from": a, "to": min(b, t_end), "ke_max": float(ke[m].max())})
    return out


def rate(t: np.ndarray, ke: np.ndarray) -> float:
    """d ln KE / dt fitted over the second half of the run (least squares on the log)."""
    m = (t >= t[-1] / 2) & (ke > 0)
    return float(np.polyfit(t[m], np.log(ke[m]), 1)[0])


def study(cells: int, kind: str, t_end: float, form: str, k: float, rho_inf) -> dict:
    sc = scene(cells, form, k, t_end, kind == "forced", rho_inf)
    wall = time.perf_counter()
    out = sc.run()
    wall = time.perf_counter() - wall
    t = np.asarray(out["t"], dtype=float)
    ke = np.asarray(out["kinetic"], dtype=float)
    row = {
        "cells": cells,
        "kind": kind,
        "form": form,
        "k": k,
        "t_end": t_end,
        "status": str(out["summary"]["status"]),
        "wall_s": round(wall, 1),
        "windows": windows(t, ke, t_end),
        "rate_second_half": rate(t, ke),
        "G_z": np.asarray(out["G_z"], dtype=float).tolist(),
        "t": t.tolist(),
    }
    print(
        f"{cells}^3 {kind:6} {form:7} k={k:.0e} {t_end:g} s: {row['status']}, {wall:.0f} s wall, "
        f"d ln KE/dt (2nd half) = {row['rate_second_half']:+.3f} 1/s; KE max per window: "
        + ", ".join(f"[{w['from']:g},{w['to']:g}) {w['ke_max']:.2e} J" for w in row["windows"]),
        flush=True,
    )
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, nargs="+", default=[4, 6])
    ap.add_argument("--rest", type=float, default=60.0, help="the run at rest (s; 0: none)")
    ap.add_argument("--forced", type=float, default=20.0, help="the forced run (s; 0: none)")
    ap.add_argument("--k", type=float, default=1e8)
    ap.add_argument("--rho-inf", type=float, default=None)
    ap.add_argument(
        "--reference",
        action="store_true",
        help="also the penalty at k = 1e6, forced (the stable reference)",
    )
    ap.add_argument("--out", default="mixed_weak_modes.json")
    a = ap.parse_args(argv)
    rows = []
    for n in a.cells:
        if a.rest > 0:
            rows.append(study(n, "rest", a.rest, "mixed", a.k, a.rho_inf))
        if a.forced > 0:
            rows.append(study(n, "forced", a.forced, "mixed", a.k, a.rho_inf))
            if a.reference:
                ref = study(n, "forced", a.forced, "penalty", 1e6, a.rho_inf)
                rows.append(ref)
                g, gr = np.asarray(rows[-2]["G_z"]), np.asarray(ref["G_z"])
                span = gr.max() - gr.min()
                d = np.abs(g - gr).max() / span
                print(f"  {n}^3 forced: max |G_z(mixed) - G_z(penalty 1e6)| = {d:.2%} of its range")
    with open(a.out, "w") as f:
        json.dump(rows, f)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
