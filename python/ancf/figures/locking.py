"""Beyond the paper: the locking study of the fluid. The first sloshing frequency omega_1 of the
1 m cube filled 1 m, against the penalty k, with the plain penalty and the locking-free option
(``incompressibility = "mixed"``, the element pressure), against potential flow
``omega_1 = sqrt(g k1 tanh(k1 h))``, ``k1 = pi / L`` (5.5411 rad/s for L = h = 1 m).

The free oscillation is the core's (crates/ancf-core/tests/sloshing.rs
``free_sloshing_first_mode_frequency`` and tests/common/slosh.rs), through the public API:
``ancf.Model`` of ``cells^3`` ANCF bricks, slip planes on x-, x+, y-, y+ and the bottom (top
open), rho 1000, mu 1e-3, gravity. The start is the compressed hydrostatic column of the penalty
continuum, ``x3 = X3 - (rho g / k) (h X3 - X3^2 / 2)`` (quadratic: the cubic brick holds it
exactly, so nothing else is excited), plus the potential-flow first mode's velocity
``u = grad phi``, ``phi = A cos(pi X1) cosh(pi X3)``, A = 1e-4 m^2/s (surface amplitude
~6.6e-4 m: linear). The signal is the first surface mode's amplitude
``s(t) = sum_n w_n cos(pi X1_n) x3_n(t)`` over the surface nodes (trapezoid weights in X1: it
filters the other standing waves and the compression ripple); omega_1 is the least-squares fit
of ``a sin(w t) + b cos(w t) + c`` over two periods. dt = 0.01 (omega dt = 0.055: the integrator's
period error is ~3e-4), rho_inf = 0.5 (damps the compression modes, omega dt >> 1).

(The first version pushed the container by 1 cm and took zero crossings of the mass centre's X1:
that signal is dominated by the compression modes, not the sloshing mode, and gave +122%.)

Headline numbers: omega_1 and its relative error per (option, k). The issue's goal: the mixed
option within 0.5% from k = 1e6 to 1e9; the penalty drifts for k >= 1e7 (locking). Measured by
the core on 4^3 bricks: penalty +0.16 / +0.50 / +2.80 / -1.37 / -1.06 % and mixed
+0.16 / +0.50 / +0.49 / +0.48 / +0.48 % for k = 1e5 .. 1e9 (``crates/ancf-core/tests/sloshing.rs``
and ``crates/ancf-core/tests/mixed.rs`` hold the core's own checks).
"""

from __future__ import annotations

import time

import numpy as np

from .._status import Status, is_finished
from ._common import pyplot, save

TITLE = r"Locking study: first sloshing frequency $\omega_1$ vs penalty k"
G = 9.81
RHO = 1000.0
MU = 1.0e-3
H = 1.0
#: the first mode's velocity potential amplitude (m^2/s)
A = 1.0e-4
DT = 0.01
RHO_INF = 0.5
OPTIONS = ("penalty", "mixed")
OMEGA_THEORY = float(np.sqrt(G * np.pi * np.tanh(np.pi * H)))


def unavailable() -> str | None:
    """None when this build has the locking-free option (a ``NewtonianFluid`` with
    ``incompressibility = "mixed"`` can be made), else the reason."""
    try:
        from .. import NewtonianFluid

        NewtonianFluid(RHO, MU, 1e8, incompressibility="mixed")
    except Exception as exc:
        return f"no locking-free option (incompressibility = 'mixed') here: {exc}"
    return None


def settings(fast: bool) -> dict:
    """Fast: 2^3 bricks (the core measures -0.20% penalty k 1e6, +0.33% mixed k 1e8 there; 3^3 is
    the odd-cell outlier, +2.3..2.6% for both forms). Full: 4^3, k 1e5 .. 1e9."""
    if fast:
        return dict(cells=2, ks=[1e6, 1e8])
    return dict(cells=4, ks=[1e5, 1e6, 1e7, 1e8, 1e9])


def tank(cells: int, k: float, option: str):
    """(model, constraints) of the open tank on cells^3 bricks."""
    import ancf

    mesh = ancf.Mesh.box([1.0, 1.0, 1.0], (cells, cells, cells), "brick")
    fluid = ancf.NewtonianFluid(RHO, MU, k, incompressibility=option)
    model = ancf.Model(mesh, fluid)
    c = ancf.Constraints(mesh)
    c.slip_plane(mesh.nodes_on_plane(2, 0.0), [0.0, 0.0, 1.0], 0.0)
    for axis in (0, 1):
        for side in (0.0, 1.0):
            n = [0.0, 0.0, 0.0]
            n[axis] = 1.0
            c.slip_plane(mesh.nodes_on_plane(axis, side), n, side)
    return model, mesh, c


def hydrostatic_state(mesh, k: float) -> np.ndarray:
    """The penalty continuum's hydrostatic state ``p = rho g (h - X3) = -k (J - 1)``: x3 and
    r_X3 = (0, 0, J) per node (the brick's DOF order r, r_X1, r_X2, r_X3)."""
    e = np.array(mesh.reference_state(), dtype=float)
    z = np.asarray(mesh.nodes)[:, 2]
    c = RHO * G / k
    e4 = e.reshape(-1, 12)
    e4[:, 2] = z - c * (H * z - 0.5 * z * z)
    e4[:, 11] = 1.0 - c * (H - z)
    return e


def mode_velocity(mesh, a: float = A) -> np.ndarray:
    """``u = grad phi``, ``phi = a cos(pi X1) cosh(pi X3)``, with the nodal gradients' rates (it
    satisfies every wall: ``u . n = 0`` and ``d u_n / d X_t = 0``)."""
    x = np.asarray(mesh.nodes)
    k = np.pi
    s, c = np.sin(k * x[:, 0]), np.cos(k * x[:, 0])
    sh, ch = np.sinh(k * x[:, 2]), np.cosh(k * x[:, 2])
    v = np.zeros((len(x), 12))
    v[:, 0] = -a * k * s * ch
    v[:, 2] = a * k * c * sh
    kk = a * k * k
    v[:, 3] = -kk * c * ch  # du1/dX1
    v[:, 5] = -kk * s * sh  # du3/dX1
    v[:, 9] = -kk * s * sh  # du1/dX3
    v[:, 11] = kk * c * ch  # du3/dX3
    return v.ravel()


def surface_weights(mesh) -> tuple[np.ndarray, np.ndarray]:
    """(surface nodes, ``cos(pi X1)`` times the trapezoid weight in X1)."""
    x = np.asarray(mesh.nodes)
    top = np.flatnonzero(np.abs(x[:, 2] - H) < 1e-12)
    edge = (np.abs(x[top, 0]) < 1e-12) | (np.abs(x[top, 0] - 1.0) < 1e-12)
    return top, np.cos(np.pi * x[top, 0]) * np.where(edge, 0.5, 1.0)


def fit_sine(t, s, w_lo: float, w_hi: float) -> tuple[float, float, float]:
    """Least-squares fit of ``a sin(w t) + b cos(w t) + c`` over w (a scan, then golden section
    on the residual): (w, amplitude, relative rms residual)."""
    t, s = np.asarray(t, float), np.asarray(s, float)

    def resid(w: float) -> tuple[float, float]:
        m = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
        x, *_ = np.linalg.lstsq(m, s, rcond=None)
        return float(np.sum((s - m @ x) ** 2)), float(np.hypot(x[0], x[1]))

    ws = np.linspace(w_lo, w_hi, 401)
    best = ws[int(np.argmin([resid(w)[0] for w in ws]))]
    dw = ws[1] - ws[0]
    lo, hi = best - dw, best + dw
    gr = 0.5 * (np.sqrt(5.0) - 1.0)
    for _ in range(80):
        x1, x2 = hi - gr * (hi - lo), lo + gr * (hi - lo)
        if resid(x1)[0] < resid(x2)[0]:
            hi = x2
        else:
            lo = x1
    w = 0.5 * (lo + hi)
    r, amp = resid(w)
    var = float(np.sum((s - s.mean()) ** 2))
    return float(w), amp, float(np.sqrt(r / var))


def omega_1(cells: int, k: float, option: str) -> dict:
    """One free-sloshing run (two periods): a row of the table. Never raises (a failure is a
    row with status "failed" and the error)."""
    row = dict(option=option, k=k, cells=cells, omega_1=float("nan"))
    t0 = time.perf_counter()
    try:
        model, mesh, c = tank(cells, k, option)
        out = model.simulate(
            2.0 * 2.0 * np.pi / OMEGA_THEORY,
            DT,
            constraints=c,
            initial_state=hydrostatic_state(mesh, k),
            initial_velocity=mode_velocity(mesh),
            gravity=[0.0, 0.0, -G],
            rho_inf=RHO_INF,
            max_iterations=20,
            states_every=1,
        )
        top, w = surface_weights(mesh)
        states = np.asarray(out["states"])
        s = states[:, 12 * top + 2] @ w
        omega, _, rel = fit_sine(out["states_t"], s, 0.8 * OMEGA_THEORY, 1.2 * OMEGA_THEORY)
        row.update(
            omega_1=omega,
            fit_rms=rel,
            steps=int(out["steps"]),
            newton_iterations=int(out["newton_iterations"]),
            status=Status("finished"),
            error="",
        )
    except Exception as exc:
        row.update(status="failed", error=f"{type(exc).__name__}: {exc}")
    row["relative_error"] = row["omega_1"] / OMEGA_THEORY - 1.0
    row["wall_time"] = time.perf_counter() - t0
    return row


def run(fast: bool = False, client=None) -> dict:
    """The table over (option, k); with a Dask ``client`` the runs are its tasks."""
    cfg = settings(fast)
    args = [(cfg["cells"], k, option) for option in OPTIONS for k in cfg["ks"]]
    if client is None:
        table = [omega_1(*a) for a in args]
    else:
        futures = [client.submit(omega_1, *a, pure=False) for a in args]
        table = client.gather(futures)
    return {"table": table, "omega_theory": OMEGA_THEORY, "cells": cfg["cells"]}


def plot(result: dict, path) -> None:
    """omega_1 (left, the potential-flow value dotted) and its relative error in % (right, the
    0.5% goal dotted) against k, a line per option (finished rows only), from ``result`` of
    :func:`run`; a PNG at ``path``."""
    plt = pyplot()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    for i, option in enumerate(OPTIONS):
        rows = [r for r in result["table"] if r["option"] == option and is_finished(r["status"])]
        ks = [r["k"] for r in rows]
        ax.semilogx(ks, [r["omega_1"] for r in rows], "o-", color=f"C{i}", label=option)
        ax2.semilogx(
            ks, [100 * r["relative_error"] for r in rows], "o-", color=f"C{i}", label=option
        )
    ax.axhline(
        result["omega_theory"],
        color="k",
        ls=":",
        label=r"potential flow $\sqrt{g k_1 \tanh k_1 h}$",
    )
    n = result.get("cells")
    ax.set_xlabel("penalty k [Pa]")
    ax.set_ylabel(r"$\omega_1$ [rad/s]")
    ax.set_title(f"free sloshing, first mode, {n}$^3$ bricks", fontsize=10)
    ax.legend()
    for y in (-0.5, 0.5):
        ax2.axhline(y, color="k", ls=":", lw=0.8)
    ax2.set_xlabel("penalty k [Pa]")
    ax2.set_ylabel(r"$\omega_1 / \omega_{theory} - 1$ [%]")
    ax2.set_title("relative error (dotted: the 0.5% goal)", fontsize=10)
    ax2.legend()
    fig.suptitle(TITLE)
    save(fig, path)
