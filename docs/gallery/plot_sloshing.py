"""
Sloshing in a moving tank
=========================

The paper's sloshing cube (Section 5.3): 1 m of water on two ANCF bricks in a container of slip
walls moved by ``x_c = 0.3 sin 3t``. The mass centre G and the force of the fluid on the bottom.
"""

import os

import matplotlib.pyplot as plt

import ancf

FAST = os.environ.get("ANCF_DOCS_FAST", "") not in ("", "0")

scene = ancf.scenes.load("sloshing_bricks_plain").to_dict()
scene["dynamics"]["t_end"] = 1.0 if FAST else 5.0
scene.pop("output", None)
out = ancf.Scene.from_dict(scene).run()

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.5))
ax1.plot(out["t"], out["G_x"], label="x")
ax1.plot(out["t"], out["G_z"], label="z")
ax1.set(xlabel="t (s)", ylabel="m", title="mass centre G")
ax1.legend()
ax2.plot(out["t"], out["wall_bottom_fz"])
ax2.axhline(1000.0 * 9.81, color="k", lw=0.5, ls="--", label="weight")
ax2.set(xlabel="t (s)", ylabel="N", title="bottom wall force")
ax2.legend()
fig.tight_layout()
