"""The ANCF-vs-conventional mesh ladder of issue 10 (benchmarks; the paper's Fig. 26 claim:
6^3 ANCF bricks against about 60^3 conventional 8-node bricks for the same sloshing).

Runs one scene (default: the sloshing cube, ``scenes/sloshing_bricks_plain.toml``) on a
reference mesh and on a ladder of meshes, each given as ``KIND:NX,NY,NZ`` (``brick:6,6,6``,
``hex8:24,24,24``, ``tet4:6,6,6``), and reports per mesh: DOF, wall time, Newton iterations and
the difference of the mass centre's X3 displacement history from the reference's,
``max_t |dX3_h(t) - dX3_ref(t)| / max_t |dX3_ref(t)|`` (the ``mass_centre`` probe when the
scene has one, else computed from the states: ``X3_G = g3 . e / m`` with ``g3`` the consistent
force of a unit vertical acceleration, which holds for any element kind).

Everything but the mesh is the scene's (gravity, fluid, container motion, time step); the
curvature conditions are switched off (a hex8 mesh has no gradients to join) unless
``--keep-curvature``, VTU output is dropped, and probes other than the mass centre are dropped
(a probe at a fixed element pair does not mean the same on another mesh). A hex8 fluid gets the
scene builder's hex8 defaults unless the scene sets them (``incompressibility = "mixed_constant"``,
``pressure_stabilization = 0``, ``hourglass_modulus = 0.2 rho g h``; scene/build.rs): the
full-rule hex8 fluid is locked.

    python scripts/hex8_ladder.py --reference brick:6,6,6 hex8:6,6,6 hex8:12,12,12 \\
        hex8:24,24,24 --t-end 5 --out hex8_ladder.json

Run it on a quiet machine: the wall times are the point.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

import ancf

DEFAULT_SCENE = Path(__file__).resolve().parents[1] / "scenes" / "sloshing_bricks_plain.toml"


def parse_mesh(text: str) -> tuple[str, list[int]]:
    """``KIND:NX,NY,NZ`` -> (kind, cells); a clear error naming the argument otherwise."""
    try:
        kind, cells = text.split(":")
        n = [int(c) for c in cells.split(",")]
    except ValueError:
        raise SystemExit(f"mesh {text!r}: expected KIND:NX,NY,NZ, e.g. hex8:12,12,12") from None
    if len(n) != 3 or min(n) < 1:
        raise SystemExit(f"mesh {text!r}: expected KIND:NX,NY,NZ, three cell counts >= 1")
    return kind, n


def load_sections(path: Path) -> dict:
    """The file's own sections, not ``Scene.to_dict``: a probe kind this build does not know
    (the mass centre) is then dropped by ``run_one`` instead of failing here."""
    try:
        import tomllib  # Python >= 3.11
    except ImportError:
        return ancf.Scene.from_file(path).to_dict()
    text = path.read_text()
    return tomllib.loads(text) if path.suffix == ".toml" else json.loads(text)


def scene_for(base: dict, kind: str, cells: list[int], keep_curvature: bool) -> dict:
    d = json.loads(json.dumps(base))  # deep copy
    d["mesh"]["element"] = kind
    d["mesh"]["cells"] = cells
    d.pop("output", None)
    if not keep_curvature and "constraints" in d:
        d["constraints"]["curvature_on_interfaces"] = False
    d["probe"] = [p for p in d.get("probe", []) if p.get("kind") == "mass_centre"]
    return d


def mass_centre_x3(scene: ancf.Scene, d: dict, result: dict) -> np.ndarray:
    """X3 of the mass centre per output row: the probe's column, else from the states."""
    probes = d.get("probe", [])
    if probes:
        return np.asarray(result[f"{probes[0]['name']}_z"])
    m = d["mesh"]
    mesh = ancf.Mesh.box(
        m["size"], m["cells"], element=m["element"], origin=m.get("origin", (0.0, 0.0, 0.0))
    )
    mat = d["material"]
    fluid = ancf.NewtonianFluid(
        mat["density"],
        mat["viscosity"],
        mat["bulk_modulus"],
        mat.get("bulk_viscosity", 0.0),
    )
    model = ancf.Model(mesh, fluid)
    g3 = model.gravity_forces((0.0, 0.0, 1.0))
    mass = g3.sum()  # sum_a int rho N_a dV = rho V (the functions sum to one)
    states = np.asarray(result["states"])[:, : mesh.n_dofs]
    return states @ g3 / mass


def run_one(base: dict, text: str, args) -> dict:
    kind, cells = parse_mesh(text)
    d = scene_for(base, kind, cells, args.keep_curvature)
    try:
        scene = ancf.Scene.from_dict(d)
    except ancf.AncfError:
        # a scene without the mass_centre probe kind: compute it from the states
        d["probe"] = []
        scene = ancf.Scene.from_dict(d)
    if args.t_end is not None or args.dt is not None:
        scene = scene.with_dynamics(t_end=args.t_end, dt=args.dt)
    wall = time.perf_counter()
    result = scene.run(states=not d["probe"])
    wall = time.perf_counter() - wall
    x3 = mass_centre_x3(scene, d, result)
    summary = result.get("summary", {})
    n_dofs = 3 * (cells[0] + 1) * (cells[1] + 1) * (cells[2] + 1)
    if kind in ("brick", "ancf_tet", "ancf_tet_qp"):
        n_dofs *= 4
    return {
        "mesh": text,
        "dofs": n_dofs,
        "wall_time_s": wall,
        "steps": summary.get("steps"),
        "newton_iterations": summary.get("newton_iterations", summary.get("iterations")),
        "t": np.asarray(result["t"]).tolist(),
        "dx3": (x3 - x3[0]).tolist(),
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("meshes", nargs="+", help="ladder meshes, KIND:NX,NY,NZ")
    p.add_argument("--scene", type=Path, default=DEFAULT_SCENE)
    p.add_argument("--reference", default="brick:6,6,6", help="KIND:NX,NY,NZ")
    p.add_argument("--t-end", type=float, default=None)
    p.add_argument("--dt", type=float, default=None)
    p.add_argument("--keep-curvature", action="store_true")
    p.add_argument("--out", type=Path, default=None, help="JSON with the histories")
    args = p.parse_args(argv)
    base = load_sections(args.scene)
    ref = run_one(base, args.reference, args)
    rows = [ref]
    for text in args.meshes:
        rows.append(run_one(base, text, args))
    t_ref, x_ref = np.asarray(ref["t"]), np.asarray(ref["dx3"])
    amp = np.abs(x_ref).max()
    print(f"scene {args.scene.name}, reference {args.reference}, max |dX3_ref| = {amp:.4e} m")
    print(f"{'mesh':>16} {'DOF':>8} {'wall s':>9} {'steps':>6} {'Newton':>7} {'dX3 diff':>10}")
    for r in rows:
        x = np.interp(t_ref, np.asarray(r["t"]), np.asarray(r["dx3"]))
        r["dx3_difference"] = float(np.abs(x - x_ref).max() / amp) if amp > 0 else float("nan")
        print(
            f"{r['mesh']:>16} {r['dofs']:>8} {r['wall_time_s']:>9.2f} {r['steps']!s:>6} "
            f"{r['newton_iterations']!s:>7} {r['dx3_difference']:>10.3e}"
        )
    if args.out:
        args.out.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
