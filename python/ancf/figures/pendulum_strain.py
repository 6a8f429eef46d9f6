"""Figs. 9-10 of the paper: the normal strain at the interface point B of the soft pendulum,
bricks (Fig. 9) and tets (Fig. 10), without and with the curvature conditions.

Headline numbers: per run the mean and the largest Green-Lagrange strain E11 at B, and the
centrifugal estimate it should oscillate about: a bar turning at Omega = 2 rad/s carries the
axial stress sigma(X1) = rho Omega^2 (a^2 - X1^2) / 2, so E11 ~ sigma / E at B (uniaxial, small
strain): 7.5e-3 for the bricks (a = 2, X1 = 1), 1.39e-3 for the tets (a = 1, X1 = 2/3).
"""

from __future__ import annotations

from . import _pendulum
from ._common import pyplot, save

TITLE = r"Figs. 9-10: normal strain $E_{11}$ at B (soft pendulum)"
#: rho, E of the pendulum scenes.
DENSITY, YOUNG = 1500.0, 1.2e6


def centrifugal_strain(mesh: str, x1: float) -> float:
    """The centrifugal estimate rho Omega^2 (a^2 - x1^2) / (2 E) of E11 at the reference X1 =
    ``x1`` of the bar of ``mesh`` ("bricks": a = 2 m, "tets": a = 1 m)."""
    a = _pendulum.LENGTH[mesh]
    return DENSITY * _pendulum.OMEGA**2 * (a**2 - x1**2) / 2.0 / YOUNG


def run(fast: bool = False) -> dict:
    """The four soft-pendulum runs (``fast``: 1 s instead of 2 s): ``series`` per
    ``<mesh>_<variant>`` (t, E11 at B) and the headline numbers ``centrifugal_E11_<mesh>``,
    ``mean_E11_<mesh>_<variant>`` and ``max_E11_<mesh>_<variant>``."""
    runs = _pendulum.all_runs(fast)
    out: dict = {"series": {}}
    x1_b = {"bricks": 1.0, "tets": 2.0 / 3.0}
    for mesh in _pendulum.MESHES:
        out[f"centrifugal_E11_{mesh}"] = centrifugal_strain(mesh, x1_b[mesh])
    for (mesh, variant), r in runs.items():
        key = f"{mesh}_{variant}"
        e11 = r["strain"][:, 0]
        out["series"][key] = dict(t=r["t"], E11=e11)
        out[f"mean_E11_{key}"] = float(e11.mean())
        out[f"max_E11_{key}"] = float(e11.max())
    return out


def plot(result: dict, path) -> None:
    """Fig. 9 (bricks) and Fig. 10 (tets): E11 at B against t, plain solid, curvature dashed,
    the centrifugal estimate dotted, from ``result`` of :func:`run`; a PNG at ``path``."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    s = result["series"]
    for col, mesh in enumerate(_pendulum.MESHES):
        ax = axes[col]
        for variant, style in (("plain", "-"), ("curvature", "--")):
            v = s[f"{mesh}_{variant}"]
            ax.plot(v["t"], v["E11"], style, label=variant)
        ax.axhline(
            result[f"centrifugal_E11_{mesh}"],
            color="k",
            lw=0.8,
            ls=":",
            label=r"$\rho\Omega^2(a^2-X_1^2)/(2E)$",
        )
        ax.set_title(f"Fig. {9 + col}: {mesh}, normal strain $E_{{11}}$ at B")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("$E_{11}$ [-]")
        ax.legend()
    fig.suptitle(TITLE)
    save(fig, path)
