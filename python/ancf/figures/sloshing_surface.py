"""Fig. 17 of the paper: free-surface snapshots of the sloshing cube (two bricks) without and
with the curvature conditions, read back from the run's VTU frames (``series.pvd``; meshio).

The surface is the line of VTU points on the top face (reference X3 = 1) nearest the mid-plane
X2 = 0.5, in the deformed configuration. Headline numbers: per variant the largest surface
elevation range and the largest slope jump across the element interface X1 = 0.5 (one-sided
differences of the subdivided surface points; the paper: smoother with the conditions).
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

import numpy as np

from . import _sloshing
from ._common import pyplot, save

TITLE = "Fig. 17: sloshing, free surface snapshots (two bricks)"


def unavailable() -> str | None:
    """None when this build ships the sloshing scenes and meshio is installed (it reads the VTU
    frames), else the reason."""
    why = _sloshing.unavailable()
    if why:
        return why
    try:
        import meshio  # noqa: F401
    except ImportError:
        return 'reading the VTU frames needs meshio (pip install "ancf[io]")'
    return None


def _frames(folder: Path) -> list[tuple[float, Path]]:
    text = (folder / "series.pvd").read_text()
    found = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)
    return [(float(t), folder / f) for t, f in found]


def surface(vtu: Path) -> tuple[np.ndarray, np.ndarray]:
    """Deformed (x1, x3) of the top surface's mid line, sorted by reference X1."""
    import meshio

    m = meshio.read(vtu)
    x = np.asarray(m.points)
    ref = x - np.asarray(m.point_data["displacement"])
    top = np.isclose(ref[:, 2], ref[:, 2].max(), atol=1e-9)
    x2 = ref[top, 1]
    mid = np.isclose(x2, x2[np.argmin(np.abs(x2 - 0.5))], atol=1e-9)
    sel = np.flatnonzero(top)[mid]
    order = np.argsort(ref[sel, 0])
    sel = sel[order]
    return ref[sel, 0], x[sel][:, [0, 2]]


def _slope_jump(ref_x1: np.ndarray, xz: np.ndarray, at: float = 0.5) -> float:
    i = int(np.argmin(np.abs(ref_x1 - at)))
    if i == 0 or i == len(ref_x1) - 1:
        return float("nan")
    left = (xz[i, 1] - xz[i - 1, 1]) / (xz[i, 0] - xz[i - 1, 0])
    right = (xz[i + 1, 1] - xz[i, 1]) / (xz[i + 1, 0] - xz[i, 0])
    return float(abs(right - left))


def run(fast: bool = False) -> dict:
    """The two-brick sloshing runs, plain and curvature (``fast``: 1 s instead of 5 s), each
    writing about eight VTU frames to a temporary folder: ``series`` per variant, a snapshot per
    frame (t, the surface line's x1 and x3, the slope jump at X1 = 0.5), and the headline
    numbers ``max_elevation_range_<variant>`` and ``max_slope_jump_<variant>``."""
    out: dict = {"series": {}}
    for variant in _sloshing.VARIANTS:
        d = _sloshing.scene("bricks", variant, fast)
        steps = int(round(d["dynamics"]["t_end"] / d["dynamics"]["dt"]))
        d["output"]["vtu_every"] = max(1, steps // 8)
        with tempfile.TemporaryDirectory() as tmp:
            run_dict_to(d, tmp)
            frames = _frames(Path(tmp))
            snaps = []
            for t, f in frames:
                ref_x1, xz = surface(f)
                snaps.append(dict(t=t, x1=xz[:, 0], x3=xz[:, 1], jump=_slope_jump(ref_x1, xz)))
        out["series"][variant] = snaps
        out[f"max_elevation_range_{variant}"] = max(float(np.ptp(s["x3"])) for s in snaps)
        out[f"max_slope_jump_{variant}"] = float(np.nanmax([s["jump"] for s in snaps]))
    return out


def run_dict_to(d: dict, folder) -> dict:
    """Run the scene dict ``d`` with its output files (the VTU frames, ``series.pvd``) in
    ``folder``; returns the run's result."""
    from .. import Scene

    return Scene.from_dict(d).run(out_dir=str(folder))


def plot(result: dict, path) -> None:
    """Fig. 17: the surface snapshots (x3 against x1, coloured by time), plain left, curvature
    right, from ``result`` of :func:`run`; a PNG at ``path``."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, variant in zip(axes, _sloshing.VARIANTS):
        snaps = result["series"][variant]
        for i, s in enumerate(snaps):
            ax.plot(
                s["x1"],
                s["x3"],
                color=pyplot().cm.viridis(i / max(1, len(snaps) - 1)),
                label=f"t = {s['t']:.2f} s",
            )
        ax.set_title(
            f"{variant} (max slope jump at X1 = 0.5: {result[f'max_slope_jump_{variant}']:.2e})"
        )
        ax.set_xlabel("$x_1$ [m]")
        ax.set_ylabel("$x_3$ [m]")
        ax.legend(fontsize=7)
    fig.suptitle(TITLE)
    save(fig, path)
