"""
The curvature jump at an interface
==================================

The gradient of the position, ``F``, jumps across the interface B of the two bricks unless the
curvature conditions (Eqs. 9-13) make it continuous. The same pendulum, plain and with
``[constraints] curvature_on_interfaces = true``; the largest component of the jump at B.
"""

import os

import matplotlib.pyplot as plt
import numpy as np

import ancf

FAST = os.environ.get("ANCF_DOCS_FAST", "") not in ("", "0")
T_END = 0.4 if FAST else 2.0

fig, ax = plt.subplots(figsize=(6, 3.5))
for name in ("pendulum_bricks_plain", "pendulum_bricks_curvature"):
    scene = ancf.scenes.load(name).to_dict()
    scene["dynamics"]["t_end"] = T_END
    scene.pop("output", None)
    out = ancf.Scene.from_dict(scene).run()
    jump = np.max([np.abs(out[f"B_dF{i}{j}"]) for i in (1, 2, 3) for j in (1, 2, 3)], axis=0)
    print(name, "largest jump", jump.max())
    ax.semilogy(out["t"], np.maximum(jump, 1e-17), label=name.removeprefix("pendulum_bricks_"))
ax.set(xlabel="t (s)", ylabel="max |F_a - F_b| at B", title="gradient jump at the interface")
ax.legend()
fig.tight_layout()
