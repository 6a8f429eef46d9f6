"""``ancf sweep SCENE.toml ... --scheduler ADDRESS|local [--workers N]``: the work-precision
sweep of ``ancf sweep`` (the same flags and the same ``work_precision.csv`` columns) with its
runs as Dask tasks (:func:`ancf.study`): on the scheduler at ADDRESS, or with ``local`` on an
in-process cluster of N single-threaded workers (default the core count). Also writes
``study.csv`` (one row per run: wall time, worker, status, error).
Without ``--scheduler`` ``ancf sweep`` is the Rust sweep."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ._status import is_finished


def _floats(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def _cells(text: str) -> list[list[int]]:
    out = []
    for c in text.split(","):
        parts = c.strip().split("x")
        if len(parts) != 3 or not all(p.isdigit() and int(p) > 0 for p in parts):
            raise argparse.ArgumentTypeError(f"{c!r} is not of the form NXxNYxNZ (e.g. 4x1x1)")
        out.append([int(p) for p in parts])
    return out


def parser() -> argparse.ArgumentParser:
    """The argument parser of ``ancf sweep ... --scheduler ADDRESS|local``."""
    p = argparse.ArgumentParser(prog="ancf sweep", description=__doc__.split("\n\n")[0])
    p.add_argument("scene", type=Path)
    p.add_argument("--dt", type=_floats, default=[4e-3, 2e-3, 1e-3])
    p.add_argument("--reference-dt", type=float, default=1.25e-4)
    p.add_argument("--rho-inf", type=_floats, default=[0.8])
    p.add_argument("--cells", type=_cells)
    p.add_argument("--t-end", type=float)
    p.add_argument("--out", type=Path, default=Path("out/sweep"))
    p.add_argument("--scheduler", required=True, help="Dask scheduler address, or 'local'")
    p.add_argument("--workers", type=int, help="size of the local cluster (default the cores)")
    return p


def runs(scene: dict, a) -> list:
    """The reference run on the last mesh, then every (mesh, rho_inf, dt)."""
    from . import Scene
    from .studies import Run

    base = dict(scene)
    base["output"] = dict(base.get("output") or {}, vtu_every=0)
    base["dynamics"] = dict(base["dynamics"], output_every=1_000_000)
    if a.t_end is not None:
        base["dynamics"]["t_end"] = a.t_end
    meshes = a.cells or [list(base["mesh"]["cells"])]

    def over(cells, dt, rho):
        o = {"mesh.cells": cells, "dynamics.dt": dt, "dynamics.rho_inf": rho}
        if list(cells) != list(base["mesh"]["cells"]):
            # the probes as the core puts them on another mesh (jumps found from their point)
            o["probe"] = Scene.from_dict(base).on_cells(cells).to_dict()["probe"]
        return o

    out = [Run(base, over(meshes[-1], a.reference_dt, a.rho_inf[0]), name="reference")]
    for cells in meshes:
        tag = "x".join(map(str, cells))
        for rho in a.rho_inf:
            for dt in a.dt:
                out.append(Run(base, over(cells, dt, rho), name=f"{tag} rho_inf={rho} dt={dt:g}"))
    return out


def main(argv: list[str] | None = None) -> int:
    """``ancf sweep ... --scheduler``: the sweep's runs as Dask tasks; returns the exit code."""
    a = parser().parse_args(argv)
    import numpy as np

    from . import Scene, studies
    from .report import client_from_args

    for dt in [*a.dt, a.reference_dt]:
        if not (dt > 0 and np.isfinite(dt)):
            print(
                f"ancf: error: --dt / --reference-dt: {dt} is not a positive step", file=sys.stderr
            )
            return 2
    try:
        scene = Scene.from_file(a.scene).to_dict()
    except Exception as exc:
        print(f"ancf: error: {exc}", file=sys.stderr)
        return 1
    if not scene.get("dynamics"):
        print("ancf: error: the scene has no [dynamics] section", file=sys.stderr)
        return 1
    items = runs(scene, a)
    a.no_dask = False
    client, close = client_from_args(a)
    try:
        table = studies.study(items, client=client, csv=a.out / "study.csv")
    finally:
        close()
    rows = table.to_dict("records")
    probes = [c for c in table.columns if c.startswith("final_")]
    if not is_finished(rows[0]["status"]):
        print(f"ancf: error: the reference run failed: {rows[0]['error']}", file=sys.stderr)
        return 1
    ref = np.array([rows[0][c] for c in probes], dtype=float)
    lines = ["cells,rho_inf,dt,steps,newton_iterations,wall_time_s,error"]
    failed = 0
    for r, row in zip(items[1:], rows[1:]):
        cells = "x".join(map(str, r.overrides["mesh.cells"]))
        if not is_finished(row["status"]):
            failed += 1
            print(f"{r.name}: failed: {row['error']}", file=sys.stderr)
            continue
        err = float(np.abs(np.array([row[c] for c in probes], dtype=float) - ref).max())
        lines.append(
            f"{cells},{r.overrides['dynamics.rho_inf']},{r.overrides['dynamics.dt']:e},"
            f"{int(row['steps'])},{int(row['newton_iterations'])},{row['run_time']:.6f},{err:e}"
        )
        print(
            f"{r.name}: {int(row['steps'])} steps, {row['wall_time']:.3f} s on "
            f"{row['worker']}, error {err:.3e}"
        )
    (a.out / "work_precision.csv").write_text("\n".join(lines) + "\n")
    (a.out / "summary.json").write_text(
        json.dumps(
            {"status": "failed" if failed else "finished", "runs": len(rows), "failed": failed}
        )
        + "\n"
    )
    print(f"wrote {a.out / 'work_precision.csv'} and {a.out / 'study.csv'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
