"""Shared pieces of the sloshing figure groups (Section 5.3, Figs. 12-26): the four scenes
``sloshing_{bricks,tets}_{plain,curvature}`` (the paper's 1 m cube filled to the top, rho = 1000,
mu = 1e-3, gravity, container x1_c = 0.3 sin(3 t)), their probes (the gradient jump "B", the
``mass_centre`` probe, the wall forces ``wall_<name>_fx``) and the check that this build has
them. Written against the scene and column names of the fluid work (issue 10); until those
scenes ship, every sloshing group reports itself as not run."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ._common import Unavailable, column, probe_of_kind, run_dict, scene_dict

MESHES = ("bricks", "tets")
VARIANTS = ("plain", "curvature")
SCENES = tuple(f"sloshing_{m}_{v}" for m in MESHES for v in VARIANTS)


def unavailable(*need: str) -> str | None:
    """Why the sloshing groups cannot run: a missing scene, or a scene without the probe kinds
    in ``need`` (e.g. "mass_centre")."""
    try:
        dicts = [scene_dict(n) for n in SCENES]
    except Unavailable as exc:
        return f"{exc}; the sloshing scenes come with the fluid work (issue 10)"
    for kind in need:
        if probe_of_kind(dicts[0], kind) is None:
            return f"{SCENES[0]} has no probe of kind {kind!r}"
    return None


def t_end(fast: bool) -> float:
    """The paper's sloshing runs are 5 s; fast mode 1 s."""
    return 1.0 if fast else 5.0


def scene(mesh: str, variant: str, fast: bool, vtu_every: int = 0) -> dict:
    d = scene_dict(f"sloshing_{mesh}_{variant}")
    d["dynamics"]["t_end"] = t_end(fast)
    d["output"]["vtu_every"] = vtu_every
    return d


@lru_cache(maxsize=8)
def run(mesh: str, variant: str, fast: bool) -> dict:
    """t, the jump dF (n, 3, 3) at B, the mass centre X3 position and velocity (n,) and the
    summary of one sloshing run."""
    d = scene(mesh, variant, fast)
    res = run_dict(d)
    jump = np.stack(
        [np.stack([res[f"B_dF{i}{j}"] for j in (1, 2, 3)], axis=-1) for i in (1, 2, 3)], axis=-2
    )
    mc = probe_of_kind(d, "mass_centre")
    t = np.asarray(res["t"])
    z = column(res, f"{mc}_z", f"{mc}_x3", f"{mc}_X3")
    try:
        vz = column(res, f"{mc}_vz", f"{mc}_v_z", f"{mc}_v3")
    except KeyError:  # no velocity column: central differences of the position
        vz = np.gradient(z, t)
    walls = {
        k: np.asarray(v) for k, v in res.items() if k.startswith("wall_") and k.endswith("_fx")
    }
    return dict(t=t, jump=jump, z=z, vz=vz, walls=walls, summary=dict(res["summary"]))
