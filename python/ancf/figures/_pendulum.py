"""The four soft-pendulum runs of Section 5.2 shared by the pendulum figure groups (Figs. 3-10):
bricks and tets, without ("plain") and with ("curvature") the curvature conditions. The shipped
scenes with two probes added where a scene lacks them (the tip velocity ``A_v`` and the strain
``B_strain`` at B) and the VTU output off; run once per (mode, scene) and cached."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ._common import add_probe, run_dict, scene_dict

MESHES = ("bricks", "tets")
VARIANTS = ("plain", "curvature")
#: Bar length a (m) per mesh: the tip A sits at X1 = a (two 1 m bricks, one 1 m tet block).
LENGTH = {"bricks": 2.0, "tets": 1.0}
#: The drive phi(t) = 2 omega t, omega = 1 rad/s: the holder turns at 2 rad/s.
OMEGA = 2.0


def t_end(fast: bool) -> float:
    """Simulated time: the paper's 2 s, half of it in fast mode (the runs are cheap either way,
    under a second each)."""
    return 1.0 if fast else 2.0


def scene(mesh: str, variant: str, fast: bool) -> dict:
    """The scene dict of one pendulum run."""
    d = scene_dict(f"pendulum_{mesh}_{variant}")
    points = {p["name"]: p["point"] for p in d.get("probe", [])}
    add_probe(d, {"name": "A_v", "kind": "velocity", "point": points["A"]})
    add_probe(d, {"name": "B_strain", "kind": "strain", "point": points["B"]})
    d["dynamics"]["t_end"] = t_end(fast)
    d["dynamics"]["output_every"] = 1
    return d


@lru_cache(maxsize=16)
def run(mesh: str, variant: str, fast: bool) -> dict:
    """Series of one run: t, the gradient jumps dF (n, 3, 3) at B, the tip A position (n, 3) and
    velocity (n, 3), the strain E11/E22/E33 at B (n, 3) and the summary."""
    res = run_dict(scene(mesh, variant, fast))
    jump = np.stack(
        [np.stack([res[f"B_dF{i}{j}"] for j in (1, 2, 3)], axis=-1) for i in (1, 2, 3)], axis=-2
    )
    return dict(
        t=np.asarray(res["t"]),
        jump=jump,
        tip=np.stack([res["A_x"], res["A_y"], res["A_z"]], axis=1),
        tip_v=np.stack([res["A_v_vx"], res["A_v_vy"], res["A_v_vz"]], axis=1),
        strain=np.stack([res[f"B_strain_E{k}{k}"] for k in (1, 2, 3)], axis=1),
        summary=dict(res["summary"]),
    )


def all_runs(fast: bool) -> dict:
    """``{(mesh, variant): run(...)}`` for the four runs."""
    return {(m, v): run(m, v, fast) for m in MESHES for v in VARIANTS}
