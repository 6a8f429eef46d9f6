"""The stability matrix of the stiff and extreme cases: each case is a run that must either
finish with bounded energy or stop with a clear error naming the cause, never hand out NaN.

The solid cases are those of ``crates/ancf-core/tests/extreme.rs`` as scenes: a soft
cantilever 1 x 0.2 x 0.2 m (root clamped) falling under gravity, with a 1000x stiffer material,
a nearly incompressible one, a very large and a very small step, a long run, and an impossible
load (1e6 g on the softest bar: must stop with "time step rejected"). The fluid cases (the
penalty k from 1e5 to 1e9, the container amplitude x3, the step from 1e-4 to 2e-2, a 20 s run)
join once the sloshing scenes are shipped.

Energy bound (as in extreme.rs): with rho_inf < 1, the energy (kinetic + strain + dissipated)
gained since t = 0 never exceeds the work done on the body since then (gravity, and the walls
of a container) by more than ``tol`` of the energy scale (the largest work, or the initial
kinetic energy of a tank that starts moving): 1% for the solids (5% for the step of T1/11),
5% for the fluid. A fluid case passes with bounded energy or with a clear error.
"""

from __future__ import annotations

import numpy as np

from ._status import is_finished
from .studies import Run

__all__ = ["cases", "outcomes"]


def _cantilever(material: dict, cells, dt: float, t_end: float, g: float) -> dict:
    return {
        "mesh": {"element": "brick", "size": [1.0, 0.2, 0.2], "cells": list(cells)},
        "material": material,
        "clamp": [{"axis": 0, "value": 0.0}],
        "loads": {"gravity": [0.0, 0.0, -g]},
        "dynamics": {"t_end": t_end, "dt": dt, "rho_inf": 0.8, "output_every": 1},
        "output": {"vtu_every": 0},
    }


def _nh(e: float, nu: float) -> dict:
    return {"model": "neo_hookean", "young_modulus": e, "poisson_ratio": nu, "density": 1500.0}


def cases(fast: bool = False) -> list[tuple[Run, str, float]]:
    """``(run, expected, tol)``: expected "bounded" (energy within ``tol`` of the work),
    "error" (a clear error) or "either" (the fluid cases). Fast mode shortens the long run
    (20 s -> 4 s) and the large-step run (1 s -> 0.5 s)."""
    svk = {
        "model": "saint_venant_kirchhoff",
        "young_modulus": 1.2e9,
        "poisson_ratio": 0.3,
        "density": 1500.0,
    }
    out = [
        (Run(_cantilever(svk, (8, 1, 1), 1e-3, 0.2, 9.81), name="stiff E x 1000"), "bounded", 1e-2),
        (
            Run(_cantilever(_nh(1.2e6, 0.49), (8, 1, 1), 1e-3, 0.2, 9.81), name="nu = 0.49"),
            "bounded",
            1e-2,
        ),
        (
            Run(
                _cantilever(_nh(1.2e6, 0.3), (4, 1, 1), 0.1, 0.5 if fast else 1.0, 9.81),
                name="large step h = 0.1 s",
            ),
            "bounded",
            5e-2,
        ),
        (
            Run(_cantilever(_nh(1.2e6, 0.3), (4, 1, 1), 1e-6, 1e-4, 9.81), name="small step 1e-6"),
            "bounded",
            1e-2,
        ),
        (
            Run(
                _cantilever(_nh(1.2e6, 0.3), (4, 1, 1), 1e-2, 4.0 if fast else 20.0, 9.81),
                name="long run",
            ),
            "bounded",
            1e-2,
        ),
        (
            Run(_cantilever(_nh(1.2e3, 0.3), (4, 1, 1), 1e-2, 1.0, 9.81e6), name="1e6 g"),
            "error",
            0.0,
        ),
    ]
    out += fluid_cases(fast)
    return [(Run(r.scene, r.overrides, r.name, series=True), e, tol) for r, e, tol in out]


def fluid_cases(fast: bool = False) -> list[tuple[Run, str, float]]:
    """The sloshing cube's stiff and extreme cases (issue 10), when the scenes are shipped:
    the penalty k = 1e5 and 1e9, the container amplitude x3, the steps 1e-4 and 2e-2, a 20 s run
    (fast mode: shorter runs). Expected: bounded energy or a clear error ("either")."""
    from . import scenes

    if "sloshing_bricks_plain" not in scenes.names():
        return []
    d = scenes.load("sloshing_bricks_plain").to_dict()
    d["output"]["vtu_every"] = 0
    d["dynamics"]["output_every"] = 1
    t = 0.5 if fast else 5.0
    amp = "container.motion.x.harmonic.amplitude"
    cases = [
        ("fluid k = 1e5", {"material.bulk_modulus": 1e5, "dynamics.t_end": t}),
        ("fluid k = 1e9", {"material.bulk_modulus": 1e9, "dynamics.t_end": t}),
        ("fluid amplitude x3", {amp: 0.9, "dynamics.t_end": t}),
        ("fluid dt = 1e-4", {"dynamics.dt": 1e-4, "dynamics.t_end": 0.05 if fast else 0.5}),
        ("fluid dt = 2e-2", {"dynamics.dt": 2e-2, "dynamics.t_end": 2 * t}),
        ("fluid 20 s", {"dynamics.t_end": 5.0 if fast else 20.0}),
    ]
    return [(Run(d, o, name=n), "either", 5e-2) for n, o in cases]


def outcomes(fast: bool = False, client=None) -> list[dict]:
    """Run every case (as a Dask study on ``client``, else here) and return one row per case:
    name, expected, outcome ("bounded", "unbounded", "error", "NaN"), the energy excess ratio,
    wall time, error text, and ``pass`` (outcome == expected; an error must name its cause)."""
    from . import studies

    items = cases(fast)
    runs = [r for r, _, _ in items]
    if client is not None:
        df, outs = studies.study(runs, client=client, progress=False, outputs=True)
        rows = df.to_dict("records")
    else:
        rows = [studies.run_one(r.scene_dict(), r.overrides, True) for r in runs]
        outs = [row.pop("output", None) for row in rows]
    result = []
    for (run, expected, tol), row, out in zip(items, rows, outs):
        rec = dict(name=run.name, expected=expected, wall_time=row.get("wall_time"))
        if not is_finished(row.get("status")) or out is None:
            err = str(row.get("error", ""))
            rec.update(outcome="error", error=err, excess=None)
            clear = bool(err) and "nan" not in err.lower().split()
            rec["pass"] = expected in ("error", "either") and clear
        else:
            kin = np.asarray(out["kinetic"])
            energy = kin + np.asarray(out["strain_energy"]) + np.asarray(out["dissipated"])
            work = np.asarray(out["external_work"]) + np.asarray(out.get("wall_work", 0.0 * kin))
            finite = bool(np.isfinite(energy).all() and np.isfinite(out["state"]).all())
            gain = (energy - energy[0]) - (work - work[0])
            scale = max(float(np.max(np.abs(work - work[0]))), float(kin[0]), 1e-300)
            excess = float(np.max(gain)) / scale
            ok = finite and excess <= tol
            rec.update(
                outcome="bounded" if ok else ("unbounded" if finite else "NaN"),
                error="",
                excess=excess,
            )
            rec["pass"] = expected in ("bounded", "either") and ok
        result.append(rec)
    return result
