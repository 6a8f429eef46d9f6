"""
The locking study
=================

The first sloshing frequency omega_1 of the 1 m water cube against potential flow
(``sqrt(g k1 tanh(k1 h))``, 5.541 rad/s), for the plain penalty and the locking-free
``incompressibility = "mixed"`` option, as the penalty k grows. The free oscillation, its start
and the sine fit are those of ``ancf.figures.locking`` (the core's
``tests/sloshing.rs`` set-up through ``ancf.Model``). The full mode runs 4^3 bricks for
k = 1e5 ... 1e9; the fast mode 2^3 bricks at k = 1e6 and 1e8.
"""

import os

import matplotlib.pyplot as plt

from ancf.figures import locking

FAST = os.environ.get("ANCF_DOCS_FAST", "") not in ("", "0")
cells, ks = (2, [1e6, 1e8]) if FAST else (4, [1e5, 1e6, 1e7, 1e8, 1e9])

fig, ax = plt.subplots(figsize=(6, 4))
for option in ("penalty", "mixed"):
    rows = [locking.omega_1(cells, k, option) for k in ks]
    for r in rows:
        err = 100 * r["relative_error"]
        print(f"{option:8s} k = {r['k']:.0e}: omega_1 {r['omega_1']:.4f} ({err:+.2f} %)")
    ax.semilogx(ks, [100 * r["relative_error"] for r in rows], "o-", label=option)
ax.axhline(0.0, color="k", lw=0.5)
ax.set(xlabel="penalty k (Pa)", ylabel="omega_1 error (%)", title=f"{cells}^3 bricks")
ax.legend()
fig.tight_layout()
