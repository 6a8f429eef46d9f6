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

With ``--jmin`` every output row's state is read back (a step callback) and the table gets the
smallest corner Jacobian ratio ``det(dx/dxi) / det(dX/dxi)`` over the hex8 elements and the
run (``J_min``; 1 = undistorted, <= 0 = an element folded) and the time it was reached; a run
that fails (a folded element stops it) is reported with its last time instead of ending the
ladder, its difference measured up to there. ``--set key=value`` overrides one
``[material]`` field of the hex8 meshes (e.g. ``--set hourglass=linear`` for the control
before issue 21, ``--set hourglass_modulus=3924``).

    python scripts/hex8_ladder.py --reference brick:6,6,6 hex8:6,6,6 hex8:12,12,12 \\
        hex8:16,16,16 --t-end 2 --jmin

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


# the hex8 element's corner parameters (crates/ancf-core/src/element/hex8.rs, NODES)
HEX8_CORNERS = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
)
# HEX8_NEIGHBOURS[a, j]: the corner that differs from corner a in parameter j only
HEX8_NEIGHBOURS = np.array(
    [
        [
            next(b for b in range(8) if (HEX8_CORNERS[b] != HEX8_CORNERS[a]).tolist() == e)
            for e in ([True, False, False], [False, True, False], [False, False, True])
        ]
        for a in range(8)
    ]
)


def corner_jacobians(x: np.ndarray, elements: np.ndarray) -> np.ndarray:
    """``det(dx/dxi)`` at the 8 corners of every hex8 element (n_elements, 8), up to the
    corner's sign: the trilinear map's edge vectors from the corner."""
    xa = x[elements]  # (n_el, 8, 3)
    edges = xa[:, HEX8_NEIGHBOURS, :] - xa[:, :, None, :]  # (n_el, 8, 3 params, 3)
    return np.linalg.det(edges)


class JacobianWatch:
    """The smallest corner Jacobian ratio over the elements and the output rows (a step
    callback reading ``info["state"]``)."""

    def __init__(self, mesh: ancf.Mesh):
        self.elements = np.asarray(mesh.elements, dtype=np.int64)
        self.n = mesh.n_nodes
        x0 = np.asarray(mesh.nodes, dtype=float)
        self.j0 = corner_jacobians(x0, self.elements)
        self.jmin, self.t_jmin, self.t_last = 1.0, 0.0, 0.0

    def __call__(self, info: dict) -> bool:
        x = np.asarray(info["state"])[: 3 * self.n].reshape(-1, 3)
        j = float((corner_jacobians(x, self.elements) / self.j0).min())
        self.t_last = float(info["t"])
        if j < self.jmin:
            self.jmin, self.t_jmin = j, self.t_last
        return False


def scene_for(
    base: dict, kind: str, cells: list[int], keep_curvature: bool, sets: list[str]
) -> dict:
    d = json.loads(json.dumps(base))  # deep copy
    d["mesh"]["element"] = kind
    d["mesh"]["cells"] = cells
    if kind == "hex8":
        for item in sets:
            key, _, value = item.partition("=")
            if not key or not value:
                raise SystemExit(f"--set {item!r}: expected KEY=VALUE, e.g. hourglass=linear")
            try:
                d["material"][key.strip()] = json.loads(value)
            except json.JSONDecodeError:
                d["material"][key.strip()] = value.strip()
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
    d = scene_for(base, kind, cells, args.keep_curvature, args.set)
    try:
        scene = ancf.Scene.from_dict(d)
    except ancf.AncfError:
        # a scene without the mass_centre probe kind: compute it from the states
        d["probe"] = []
        scene = ancf.Scene.from_dict(d)
    if args.t_end is not None or args.dt is not None:
        scene = scene.with_dynamics(t_end=args.t_end, dt=args.dt)
    watch = None
    if args.jmin and kind == "hex8":
        m = d["mesh"]
        watch = JacobianWatch(
            ancf.Mesh.box(m["size"], cells, element=kind, origin=m.get("origin", (0.0, 0.0, 0.0)))
        )
    wall = time.perf_counter()
    status = "finished"
    try:
        result = scene.run(callback=watch, states=not d["probe"])
    except ancf.AncfError as err:
        partial = getattr(err, "partial", None)
        if watch is None or not partial or not d["probe"]:
            raise
        result, status = partial, f"failed at t = {watch.t_last:.3f}"
        print(f"{text}: {str(err).splitlines()[0][:160]}", file=sys.stderr)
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
        "status": status,
        "j_min": None if watch is None else watch.jmin,
        "t_j_min": None if watch is None else watch.t_jmin,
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
    p.add_argument(
        "--jmin", action="store_true", help="report the smallest corner Jacobian ratio (hex8)"
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a [material] field of the hex8 meshes (repeatable)",
    )
    args = p.parse_args(argv)
    base = load_sections(args.scene)
    ref = run_one(base, args.reference, args)
    rows = [ref]
    for text in args.meshes:
        rows.append(run_one(base, text, args))
    t_ref, x_ref = np.asarray(ref["t"]), np.asarray(ref["dx3"])
    amp = np.abs(x_ref).max()
    print(f"scene {args.scene.name}, reference {args.reference}, max |dX3_ref| = {amp:.4e} m")
    if args.set:
        print(f"hex8 [material] overrides: {', '.join(args.set)}")
    head = f"{'mesh':>16} {'DOF':>8} {'wall s':>9} {'steps':>6} {'Newton':>7} {'dX3 diff':>10}"
    if args.jmin:
        head += f" {'J_min':>7} {'at t':>6}  status"
    print(head)
    for r in rows:
        t = np.asarray(r["t"])
        upto = t_ref <= t[-1] + 1e-12  # a failed run: compared up to its last row
        x = np.interp(t_ref[upto], t, np.asarray(r["dx3"]))
        r["dx3_difference"] = (
            float(np.abs(x - x_ref[upto]).max() / amp) if amp > 0 else float("nan")
        )
        line = (
            f"{r['mesh']:>16} {r['dofs']:>8} {r['wall_time_s']:>9.2f} {r['steps']!s:>6} "
            f"{r['newton_iterations']!s:>7} {r['dx3_difference']:>10.3e}"
        )
        if args.jmin:
            jm = "-" if r["j_min"] is None else f"{r['j_min']:.3f}"
            tj = "-" if r["t_j_min"] is None else f"{r['t_j_min']:.2f}"
            line += f" {jm:>7} {tj:>6}  {r['status']}"
        print(line)
    if args.out:
        args.out.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
