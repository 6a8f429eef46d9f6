"""Issue 10's sloshing benchmark: the paper's sloshing cube (Section 5.3, 5 s, x1_c = 0.3 sin 3t)
on 2 ANCF bricks, the 5-tetrahedron block and 6 x 6 x 6 bricks, with the plain penalty and the
locking-free "mixed" option, at k = 1e6 and 1e8. Prints per run: reduced DOF, wall time, steps
per simulated second, Newton iterations per step, linear solver, the final mass-centre height
and whether every output is finite.

    python scripts/bench_sloshing.py                 # everything (the 6^3 runs take minutes)
    python scripts/bench_sloshing.py --quick         # 2 bricks and 5 tets only
    python scripts/bench_sloshing.py --cells 6 --solver iterative --t-end 1

Run it on a quiet machine: the wall times are the point.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import ancf


def sloshing_dict(scene: str, cells, form: str, k: float, t_end: float) -> dict:
    """The scene as a dict on n^3 bricks (``cells``; None: its own mesh, curvature conditions
    and probes), without VTU output, with the fluid's k and volumetric form and ``t_end``
    (also used by scripts/mixed_weak_modes.py)."""
    d = ancf.scenes.load(scene).to_dict()
    if cells is not None:
        d["mesh"]["cells"] = [cells] * 3
        d["constraints"]["curvature_on_interfaces"] = False
        d["probe"] = [p for p in d["probe"] if p["kind"] == "mass_centre"]
    d.setdefault("output", {})["vtu_every"] = 0
    d["material"]["bulk_modulus"] = k
    d["material"]["incompressibility"] = form
    d["dynamics"]["t_end"] = t_end
    return d


def run(scene: str, cells, form: str, k: float, t_end: float, solver: str | None) -> dict:
    d = sloshing_dict(scene, cells, form, k, t_end)
    if solver is not None:
        d["dynamics"]["linear_solver"] = solver
    sc = ancf.Scene.from_dict(d)
    wall = time.perf_counter()
    out = sc.run()
    wall = time.perf_counter() - wall
    s = out["summary"]
    finite = all(
        math.isfinite(float(v)) for key, col in out.items() if key != "summary" for v in _flat(col)
    )
    return {
        "scene": scene if cells is None else f"{scene} {cells}^3",
        "form": form,
        "k": k,
        "n_reduced": s.get("n_reduced"),
        "wall_s": round(wall, 2),
        "steps_per_s": round(s["steps"] / t_end, 1),
        "newton_per_step": round(s["newton_iterations"] / max(s["steps"], 1), 2),
        "solver": s.get("linear_solver"),
        "G_z_final": float(out["G_z"][-1]) if "G_z" in out else None,
        "finite": finite,
    }


def _flat(col):
    try:
        return [float(x) for x in col]
    except (TypeError, ValueError):
        return []


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="2 bricks and 5 tets only")
    p.add_argument("--cells", type=int, default=None, help="only the n^3 brick mesh")
    p.add_argument("--t-end", type=float, default=5.0)
    p.add_argument("--solver", default=None, help="auto | direct | iterative")
    p.add_argument("--k", default="1e6,1e8")
    p.add_argument("--forms", default="penalty,mixed")
    args = p.parse_args(argv)
    ks = [float(x) for x in args.k.split(",")]
    forms = args.forms.split(",")
    cases = []
    if args.cells is None:
        cases += [("sloshing_bricks_plain", None), ("sloshing_tets_plain", None)]
        if not args.quick:
            cases.append(("sloshing_bricks_plain", 6))
    else:
        cases.append(("sloshing_bricks_plain", args.cells))
    for scene, cells in cases:
        for form in forms:
            for k in ks:
                r = run(scene, cells, form, k, args.t_end, args.solver)
                print(json.dumps(r), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
