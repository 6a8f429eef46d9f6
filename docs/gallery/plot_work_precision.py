"""
Work-precision of the integrator
================================

The error of the soft pendulum's probes at ``t_end`` against a reference run with a small
step, per step size and spectral radius (``ancf.work_precision``, the Python twin of
``ancf sweep``): generalized-alpha is second order.
"""

import os

import matplotlib.pyplot as plt

import ancf

FAST = os.environ.get("ANCF_DOCS_FAST", "") not in ("", "0")

scene = ancf.scenes.load("pendulum_bricks_curvature").to_dict()
scene["dynamics"]["t_end"] = 0.1 if FAST else 0.5
scene.pop("output", None)
dts = [4e-3, 2e-3, 1e-3] if FAST else [8e-3, 4e-3, 2e-3, 1e-3]
rows = ancf.work_precision(ancf.Scene.from_dict(scene), dts, dts[-1] / 4, rho_inf=(0.8, 1.0))
for row in rows:
    print(f"rho_inf {row['rho_inf']}, dt {row['dt']:.0e}: error {row['error']:.2e}")

fig, ax = plt.subplots(figsize=(6, 4))
for rho in (0.8, 1.0):
    mine = [r for r in rows if r["rho_inf"] == rho]
    ax.loglog([r["dt"] for r in mine], [r["error"] for r in mine], "o-", label=f"rho_inf = {rho}")
ax.set(xlabel="dt (s)", ylabel="error at t_end (m)", title="work-precision")
ax.legend()
fig.tight_layout()
