"""Figs. 3-4 of the paper: the gradient jump at the interface point B of the soft pendulum,
Delta r_x1(1) for the two bricks (Fig. 3) and Delta r_xj(j), j = 1, 2, 3 for the five
tetrahedra (Fig. 4), without and with the curvature conditions.

Headline numbers: the largest |jump| of each run. The paper: with curvature conditions the
bricks' jump is of order 1e-13 (round-off) and the tets' of order 1e-11; without them it is
visibly non-zero.

    python -m ancf.figures pendulum_jump [--fast] --out DIR
"""

from __future__ import annotations

from . import _pendulum
from ._common import finite_max, pyplot, save

TITLE = r"Figs. 3-4: gradient jump $\Delta\mathbf{r}_{x_j}(j)$ at B (soft pendulum)"


def run(fast: bool = False) -> dict:
    """The four soft-pendulum runs (``fast``: 1 s instead of 2 s): ``series`` per
    ``<mesh>_<variant>`` (t, the diagonal jumps Delta r_xj(j) at B, (n, 3)) and the headline
    numbers ``max_jump_x1_<mesh>_<variant>`` (Delta r_x1(1) alone) and
    ``max_jump_<mesh>_<variant>`` (all three)."""
    runs = _pendulum.all_runs(fast)
    out: dict = {"series": {}}
    for (mesh, variant), r in runs.items():
        diag = r["jump"][:, [0, 1, 2], [0, 1, 2]]  # Delta r_xj(j): column j, component j
        out["series"][f"{mesh}_{variant}"] = dict(t=r["t"], diag=diag)
        out[f"max_jump_x1_{mesh}_{variant}"] = finite_max(diag[:, 0])
        out[f"max_jump_{mesh}_{variant}"] = finite_max(diag)
    return out


def plot(result: dict, path) -> None:
    """Fig. 3 (bricks, Delta r_x1(1), its maximum in the legend) and Fig. 4 (tets, the three
    Delta r_xj(j)) side by side, plain solid, curvature dashed, from ``result`` of :func:`run`;
    a PNG at ``path``."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    s = result["series"]
    ax = axes[0]
    for variant, style in (("plain", "-"), ("curvature", "--")):
        v = s[f"bricks_{variant}"]
        ax.plot(
            v["t"],
            v["diag"][:, 0],
            style,
            label=f"{variant} (max {result[f'max_jump_x1_bricks_{variant}']:.1e})",
        )
    ax.set_title(r"Fig. 3: bricks, $\Delta\mathbf{r}_{x_1}(1)$ at B")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\Delta\mathbf{r}_{x_1}(1)$ [-]")
    ax.legend()
    ax = axes[1]
    for variant, style in (("plain", "-"), ("curvature", "--")):
        v = s[f"tets_{variant}"]
        for j in range(3):
            ax.plot(
                v["t"],
                v["diag"][:, j],
                style,
                color=f"C{j}",
                label=rf"{variant}: $\Delta\mathbf{{r}}_{{x_{j + 1}}}({j + 1})$",
            )
    ax.set_title(r"Fig. 4: tets, $\Delta\mathbf{r}_{x_j}(j)$ at B")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\Delta\mathbf{r}_{x_j}(j)$ [-]")
    ax.legend(fontsize=7, ncol=2)
    fig.suptitle(TITLE)
    save(fig, path)
