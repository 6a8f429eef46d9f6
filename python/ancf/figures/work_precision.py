"""Beyond the paper: work-precision of the integrator on the soft pendulum (two bricks with
curvature conditions): the error of the tip A position at t_end against a reference run with a
much smaller step, against the wall time, per generalized-alpha setting (spectral radius
rho_inf; a line per setting, a point per step size). The runs are independent, so with a Dask
``client`` they run as a study (``ancf.study``); wall times are each run's own.

Headline numbers: the observed order of the error in dt per setting (generalized-alpha is
second order for every rho_inf, so the slope of log error against log dt should be about 2),
and the table of (rho_inf, dt, steps, Newton iterations, wall time, error).
Chrono's published point of this comparison is not included (we do not have its numbers).
"""

from __future__ import annotations

import numpy as np

from .._status import is_finished
from ..studies import Run
from ._common import execute, pyplot, save, scene_dict

TITLE = r"Work-precision: soft pendulum, tip A error at $t_{end}$ vs wall time"
SCENE = "pendulum_bricks_curvature"


def settings(fast: bool) -> dict:
    """The study's parameters: ``t_end``, the steps ``dts``, the ``rho_inf`` settings and the
    reference run's ``reference_dt``; fast 0.25 s, three steps, two settings; full 1 s, five
    steps, three settings."""
    if fast:
        return dict(t_end=0.25, dts=[4e-3, 2e-3, 1e-3], rho_inf=[0.8, 1.0], reference_dt=1.25e-4)
    return dict(
        t_end=1.0,
        dts=[8e-3, 4e-3, 2e-3, 1e-3, 5e-4],
        rho_inf=[0.5, 0.8, 1.0],
        reference_dt=6.25e-5,
    )


def runs(fast: bool) -> list:
    """The study: the reference run first, then every (rho_inf, dt)."""
    cfg = settings(fast)
    base = scene_dict(SCENE)
    base["dynamics"]["output_every"] = 1_000_000  # only the final values matter
    common = {"dynamics.t_end": cfg["t_end"]}
    out = [
        Run(
            base,
            {**common, "dynamics.dt": cfg["reference_dt"], "dynamics.rho_inf": 0.8},
            name="reference",
        )
    ]
    for rho in cfg["rho_inf"]:
        for dt in cfg["dts"]:
            out.append(
                Run(
                    base,
                    {**common, "dynamics.dt": dt, "dynamics.rho_inf": rho},
                    name=f"rho_inf={rho} dt={dt:g}",
                )
            )
    return out


def _tip(row: dict) -> np.ndarray:
    return np.array([row[f"final_A_{c}"] for c in "xyz"])


def run(fast: bool = False, client=None) -> dict:
    """Run the study of :func:`settings` (``fast``) on a Dask ``client`` if given: ``table``, a
    row per (rho_inf, dt) with steps, Newton iterations, wall time and the tip A error against
    the reference run;
    ``t_end``, ``reference_dt`` and the headline numbers ``order_rho_<rho_inf>`` (the slope of
    log error against log dt). A RuntimeError if any run failed."""
    cfg = settings(fast)
    rows = execute(runs(fast), client)
    failed = [r for r in rows if not is_finished(r["status"])]
    if failed:
        raise RuntimeError(f"work-precision run {failed[0]['name']} failed: {failed[0]['error']}")
    ref = _tip(rows[0])
    table = []
    for r in rows[1:]:
        table.append(
            dict(
                rho_inf=r["dynamics.rho_inf"],
                dt=r["dynamics.dt"],
                steps=int(r["steps"]),
                newton_iterations=int(r["newton_iterations"]),
                wall_time=float(r["run_time"]),
                error=float(np.abs(_tip(r) - ref).max()),
            )
        )
    out: dict = {"table": table, "t_end": cfg["t_end"], "reference_dt": cfg["reference_dt"]}
    for rho in cfg["rho_inf"]:
        pts = [t for t in table if t["rho_inf"] == rho]
        dt = np.log([p["dt"] for p in pts])
        err = np.log([max(p["error"], 1e-300) for p in pts])
        out[f"order_rho_{rho}"] = float(np.polyfit(dt, err, 1)[0])
    return out


def plot(result: dict, path) -> None:
    """The error against the wall time (left, the steps labelled for the first setting) and
    against the step (right), log-log, a line per rho_inf with its observed order, from
    ``result`` of :func:`run`; a PNG at ``path``."""
    plt = pyplot()
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter, NullLocator

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    rhos = sorted({t["rho_inf"] for t in result["table"]})
    for i, rho in enumerate(rhos):
        pts = [t for t in result["table"] if t["rho_inf"] == rho]
        w = [p["wall_time"] for p in pts]
        e = [p["error"] for p in pts]
        label = rf"$\rho_\infty$ = {rho} (order {result[f'order_rho_{rho}']:.2f})"
        axes[0].loglog(w, e, "o-", color=f"C{i}", label=label)
        if i == 0:
            # one label per step (the settings' points of a step lie close together), above
            # and right of its point: off the falling line, clear of the other labels
            for p in pts:
                axes[0].annotate(
                    f"h = {p['dt']:g}",
                    (p["wall_time"], p["error"]),
                    xytext=(6, 6),
                    textcoords="offset points",
                    fontsize=7,
                    color=f"C{i}",
                )
        axes[1].loglog([p["dt"] for p in pts], e, "o-", color=f"C{i}", label=label)
    # the step axis: a tick at each step, plainly labelled (log minor labels overlap there)
    dts = sorted({t["dt"] for t in result["table"]})
    axes[1].xaxis.set_major_locator(FixedLocator(dts))
    axes[1].xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
    axes[1].xaxis.set_minor_locator(NullLocator())
    # the wall-time axis spans less than a decade: a few plain ticks, no minor labels
    walls = [t["wall_time"] for t in result["table"] if t["wall_time"] > 0]
    if walls:
        ticks = np.geomspace(min(walls), max(walls), 4)
        axes[0].xaxis.set_major_locator(FixedLocator([float(f"{x:.2g}") for x in ticks]))
        axes[0].xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:.2g}"))
        axes[0].xaxis.set_minor_formatter(NullFormatter())
    axes[0].margins(x=0.12, y=0.12)  # room for the labels of the outer points
    axes[0].set_xlabel("wall time [s]")
    axes[0].set_ylabel(r"error of $\mathbf{r}_A(t_{end})$ [m]")
    axes[0].set_title("error vs wall time (labels: h [s])")
    axes[1].set_xlabel("step h [s]")
    axes[1].set_ylabel(r"error of $\mathbf{r}_A(t_{end})$ [m]")
    axes[1].set_title(rf"error vs step, $t_{{end}}$ = {result['t_end']} s")
    for ax in axes:
        ax.legend()
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(TITLE)
    save(fig, path)
