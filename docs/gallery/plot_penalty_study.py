"""
The penalty study
=================

The sloshing cube with the plain penalty at several bulk moduli k (the paper's Figs. 22-23,
``ancf scan scenes/sloshing_bricks_plain.toml --set material.bulk_modulus=...``): the larger k,
the smaller the volume change, and the stiffer (locked) the coarse mesh.
"""

import os

import matplotlib.pyplot as plt
import numpy as np

import ancf

FAST = os.environ.get("ANCF_DOCS_FAST", "") not in ("", "0")
KS = [1e5, 1e6] if FAST else [1e5, 1e6, 1e7, 1e8]

base = ancf.scenes.load("sloshing_bricks_plain").to_dict()
base["dynamics"]["t_end"] = 0.5 if FAST else 5.0
base.pop("output", None)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.5))
for k in KS:
    scene = {**base, "material": {**base["material"], "bulk_modulus": k}}
    out = ancf.Scene.from_dict(scene).run()
    ax1.plot(out["t"], out["G_x"], label=f"k = {k:.0e}")
    ax2.semilogy(out["t"], np.abs(out["P_J"] - 1.0) + 1e-16, label=f"k = {k:.0e}")
    print(f"k = {k:.0e}: {out['summary']['newton_iterations']} Newton iterations")
ax1.set(xlabel="t (s)", ylabel="m", title="mass centre x")
ax2.set(xlabel="t (s)", ylabel="|J - 1| at the bottom", title="volume change")
ax1.legend()
fig.tight_layout()
