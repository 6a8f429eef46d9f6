"""
The soft pendulum
=================

The paper's soft pendulum (Sections 2.1, 5.2): two Neo-Hookean ANCF bricks held by a rigid body
on a revolute joint, driven at ``phi(t) = 2 t``. The shipped scene
``pendulum_bricks_curvature`` runs here from Python; the tip A's path is plotted.
"""

import os

import matplotlib.pyplot as plt

import ancf

FAST = os.environ.get("ANCF_DOCS_FAST", "") not in ("", "0")

scene = ancf.scenes.load("pendulum_bricks_curvature").to_dict()
scene["dynamics"]["t_end"] = 0.5 if FAST else 2.0
scene.pop("output", None)  # no VTU frames: this run keeps its results in memory
out = ancf.Scene.from_dict(scene).run()
print(out["status"], out["summary"]["steps"], "steps")

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.5))
ax1.plot(out["A_x"], out["A_z"])
ax1.set(xlabel="x (m)", ylabel="z (m)", title="tip A", aspect="equal")
ax2.plot(out["t"], out["kinetic"], label="kinetic")
ax2.plot(out["t"], out["strain_energy"], label="strain")
ax2.set(xlabel="t (s)", ylabel="J", title="energies")
ax2.legend()
fig.tight_layout()
