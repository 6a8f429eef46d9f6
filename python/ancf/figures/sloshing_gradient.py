"""Figs. 12-16 of the paper: the position gradient at the interface point B of the sloshing
cube, from the two elements that share it (here their difference, the gradient-jump probe "B"):
bricks without (Figs. 12-13) and with (Fig. 14) the curvature conditions, tets without (Fig. 15)
and with (Fig. 16).

Headline numbers: the largest |Delta r_xj(j)| of each run. The paper: with the conditions the
bricks predict the same gradient at B (round-off) and the tets' differences shrink.
"""

from __future__ import annotations

from . import _sloshing
from ._common import finite_max, pyplot, save

TITLE = r"Figs. 12-16: sloshing, gradient jump $\Delta\mathbf{r}_{x_j}(j)$ at B"


def unavailable() -> str | None:
    """None when this build ships the four sloshing scenes, else the reason (a missing scene)."""
    return _sloshing.unavailable()


def run(fast: bool = False) -> dict:
    """The four sloshing runs (``fast``: 1 s instead of 5 s): ``series`` per
    ``<mesh>_<variant>`` (t, the diagonal jumps Delta r_xj(j) at B, (n, 3)) and the headline
    numbers ``max_jump_x1_<key>`` (Delta r_x1(1) alone) and ``max_jump_<key>`` (all three)."""
    out: dict = {"series": {}}
    for mesh in _sloshing.MESHES:
        for variant in _sloshing.VARIANTS:
            r = _sloshing.run(mesh, variant, fast)
            diag = r["jump"][:, [0, 1, 2], [0, 1, 2]]
            key = f"{mesh}_{variant}"
            out["series"][key] = dict(t=r["t"], diag=diag)
            out[f"max_jump_x1_{key}"] = finite_max(diag[:, 0])
            out[f"max_jump_{key}"] = finite_max(diag)
    return out


def plot(result: dict, path) -> None:
    """Figs. 12-16 as a 2 x 2 grid (bricks top, tets bottom; plain left, curvature right): the
    three Delta r_xj(j) at B against t, from ``result`` of :func:`run`; a PNG at ``path``."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    figs = {
        ("bricks", "plain"): "12-13",
        ("bricks", "curvature"): "14",
        ("tets", "plain"): "15",
        ("tets", "curvature"): "16",
    }
    for row, mesh in enumerate(_sloshing.MESHES):
        for col, variant in enumerate(_sloshing.VARIANTS):
            ax = axes[row, col]
            v = result["series"][f"{mesh}_{variant}"]
            for j in range(3):
                ax.plot(
                    v["t"], v["diag"][:, j], label=rf"$\Delta\mathbf{{r}}_{{x_{j + 1}}}({j + 1})$"
                )
            ax.set_title(f"Fig. {figs[(mesh, variant)]}: {mesh}, {variant}")
            ax.set_ylabel(r"$\Delta\mathbf{r}_{x_j}(j)$ [-]")
            ax.legend(fontsize=8)
            if row == 1:
                ax.set_xlabel("t [s]")
    fig.suptitle(TITLE)
    save(fig, path)
