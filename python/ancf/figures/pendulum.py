"""The paper's Fig. 3 analogue: the r_X1 jump at the interface centre B of the two-brick soft
pendulum with and without curvature conditions, and the work-precision of the integrator.

    python -m ancf.figures.pendulum [--t-end 2.0] [--plot out.png]

Returns (and prints) the headline numbers; plots only when matplotlib is installed (the
``plot`` extra). The scenes come from :mod:`ancf.scenes`, so this runs from an installed wheel
as well as from a checkout.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import ancf


def run(t_end: float = 2.0) -> dict:
    """The plain and the curvature two-brick pendulum runs to ``t_end`` (s): ``series`` per
    variant (t, the jump dF11 at B, the tip A's (x, z)) and the largest |jump| of each,
    ``max_jump_plain`` and ``max_jump_curvature``."""
    out = {}
    for variant in ("plain", "curvature"):
        scene = ancf.scenes.load(f"pendulum_bricks_{variant}").with_dynamics(t_end=t_end)
        res = scene.run()
        out[variant] = dict(
            t=res["t"], jump=res["B_dF11"], tip=np.stack([res["A_x"], res["A_z"]], axis=1)
        )
    return dict(
        series=out,
        max_jump_plain=float(np.abs(out["plain"]["jump"]).max()),
        max_jump_curvature=float(np.abs(out["curvature"]["jump"]).max()),
    )


def main(argv=None) -> dict:
    """The command line (``argv``, default ``sys.argv[1:]``): run to ``--t-end``, print the two
    largest jumps and, with ``--plot``, plot the jumps there (needs matplotlib); returns
    :func:`run`'s dict."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--t-end", type=float, default=2.0)
    p.add_argument("--plot", type=Path)
    a = p.parse_args(argv)
    r = run(a.t_end)
    print(
        f"max |delta r_X1(1)| at B: {r['max_jump_plain']:.3e} without, "
        f"{r['max_jump_curvature']:.3e} with curvature conditions"
    )
    if a.plot:
        import matplotlib.pyplot as plt  # optional

        fig, ax = plt.subplots()
        for k, v in r["series"].items():
            ax.plot(v["t"], v["jump"], label=k)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("delta r_X1(1) at B")
        ax.legend()
        fig.savefig(a.plot)
    return r


if __name__ == "__main__":
    main()
