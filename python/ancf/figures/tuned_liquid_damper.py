"""Beyond the paper: a tuned liquid damper (the shipped ``tuned_liquid_damper`` scene, issue 20).
A flexible brick tower clamped at its base carries a rigid tank (a body welded to the tower's
top) of water in a body-carried container; the water's first sloshing frequency is tuned to the
tower's. After a short push the sway's energy goes back and forth between the tower and the
water. The figure shows the tower top's sway with the water and with the water frozen (its mass,
centre and inertia added to the tank body).

Headline numbers: the sway amplitude over the tenth tower period with the water and frozen.
``scripts/tld_acceptance.py`` adds the rigid-tank run (the sloshing frequency and mass) and
the two-degree-of-freedom equivalent model (issue 20, acceptance 3).
"""

from __future__ import annotations

import copy

import numpy as np

from ._common import Unavailable, pyplot, run_dict, save, scene_dict

TITLE = "Tuned liquid damper: tower top sway, water against water frozen"


def unavailable() -> str | None:
    """Why the group cannot run: the scene ``tuned_liquid_damper`` is not in this build."""
    try:
        scene_dict("tuned_liquid_damper")
    except Unavailable as exc:
        return str(exc)
    return None


#: the rigid-tank run's drive: the tank's x = ``DELTA sin(OMEGA_RATIO w1 t)`` (m), ``w1`` the
#: potential-flow first sloshing frequency of the water's box (:func:`potential_flow`); half of it
#: keeps the forced response clear of the sloshing modes (a smooth drive: a motion table's ramp
#: puts no consistent-mass inertia on the water next to the walls, docs/limits.md, and gave a
#: sloshing mass 11 % short)
DELTA, OMEGA_RATIO = 0.01, 0.5


def potential_flow(length: float, depth: float, g: float = 9.81) -> tuple[float, float]:
    """Linear potential flow's first sloshing mode of a rectangular tank (``length`` along the
    sway, water ``depth``): the frequency ``w1`` (rad/s) and the sloshing mass over the water's
    mass (Housner's equivalent, ``8 tanh(pi h / L) / (pi^3 h / L)``)."""
    a = np.pi * depth / length
    return float(np.sqrt(g * np.pi / length * np.tanh(a))), float(8 * np.tanh(a) / (np.pi**2 * a))


def spectrum_peaks(t, y, n: int, w_lo: float = 0.0, w_hi: float = np.inf) -> list[float]:
    """The ``n`` largest local maxima (rad/s, ascending) between ``w_lo`` and ``w_hi`` of the
    Hann-windowed, eightfold zero-padded spectrum of ``y(t)`` (resampled on its median step, a
    straight line removed): the start values of :func:`damped_sines`."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    h = float(np.median(np.diff(t)))
    tu = np.arange(t[0], t[-1], h)
    yu = np.interp(tu, t, y)
    yu = yu - np.polyval(np.polyfit(tu, yu, 1), tu)
    a = np.abs(np.fft.rfft(yu * np.hanning(len(yu)), 8 * len(yu)))
    w = 2 * np.pi * np.fft.rfftfreq(8 * len(yu), h)
    j = np.arange(1, len(a) - 1)
    j = j[(a[j] > a[j - 1]) & (a[j] >= a[j + 1]) & (w[j] >= w_lo) & (w[j] <= w_hi)]
    return sorted(float(w[k]) for k in j[np.argsort(-a[j])][:n])


def damped_sines(t, y, omegas, known=(), t_ref: float | None = None) -> dict:
    """Least-squares fit of ``y(t) = a + b tau + sum_k e^(-sigma_k tau) (A_k cos(wd_k tau) +
    B_k sin(wd_k tau)) + sum_j (C_j cos(W_j tau) + D_j sin(W_j tau))``, ``tau = t - t_ref``
    (``t[0]`` unless given), to samples at any times (a run's steps are not uniform where its
    Newton iteration halved them). ``omegas``: start values of the damped components' frequencies
    (:func:`spectrum_peaks`); ``known``: undamped components of given frequencies ``W_j`` (a
    forced response). The amplitudes enter linearly (variable projection: a linear least-squares
    solve inside the residual), ``sigma_k`` and ``wd_k`` by ``scipy.optimize.least_squares``.

    Returns ``modes``: (omega = |sigma + i wd| (rad/s), damping ratio sigma / omega, amplitude
    at ``t_ref``) per damped component, ascending in omega; ``known``: the amplitude per known
    frequency; ``rms``: the residual's root mean square."""
    from scipy.optimize import least_squares

    t, y = np.asarray(t, float), np.asarray(y, float)
    tau = t - (t[0] if t_ref is None else t_ref)
    n = len(omegas)

    def basis(p):
        cols = [np.ones_like(tau), tau]
        for w in known:
            cols += [np.cos(w * tau), np.sin(w * tau)]
        for k in range(n):
            e = np.exp(-p[2 * k] * tau)
            cols += [e * np.cos(p[2 * k + 1] * tau), e * np.sin(p[2 * k + 1] * tau)]
        return np.column_stack(cols)

    def amplitudes(p):
        b = basis(p)
        return b, np.linalg.lstsq(b, y, rcond=None)[0]

    def residual(p):
        b, c = amplitudes(p)
        return b @ c - y

    p0 = np.ravel([[0.01 * w, w] for w in omegas])
    p = least_squares(residual, p0, x_scale=np.ravel([[0.1, 1.0]] * n)).x if n else p0
    _, c = amplitudes(p)
    m = len(known)
    modes = []
    for k in range(n):
        w = float(np.hypot(p[2 * k], p[2 * k + 1]))
        i = 2 + 2 * m + 2 * k
        modes.append((w, float(p[2 * k] / w), float(np.hypot(c[i], c[i + 1]))))
    return {
        "modes": sorted(modes),
        "known": [float(np.hypot(c[2 + 2 * j], c[3 + 2 * j])) for j in range(m)],
        "rms": float(np.sqrt(np.mean(residual(p) ** 2))),
    }


def variants(base: dict, extra_mass: float = 0.0) -> dict:
    """The scene dict ``base`` (the shipped scene) as the rigid-tank run (the water alone, the
    tank driven by ``x = DELTA sin(omega_drive t)``, ``omega_drive = OMEGA_RATIO w1``) and as the
    frozen run (the water replaced by its mass, centre and inertia on the tank body, plus
    ``extra_mass`` kg at the combined centre); also the water's mass ``m_f``, ``omega_drive``
    and the potential-flow ``w1`` and sloshing-mass ratio ``m1_ratio`` of the water's box
    (:func:`potential_flow`, the sway along x)."""
    water = next(p for p in base["part"] if p["name"] == "water")
    tank = base["body"][0]
    (lx, ly, lz), o = water["mesh"]["size"], water["mesh"]["origin"]
    m_f = water["material"]["density"] * lx * ly * lz
    c_f = np.array(o) + 0.5 * np.array([lx, ly, lz])
    w1, m1_ratio = potential_flow(lx, lz, -base["loads"]["gravity"][2])
    w_drive = OMEGA_RATIO * w1

    rigid = copy.deepcopy(base)
    rigid["part"] = [copy.deepcopy(water)]
    for k in ("clamp", "joint"):
        rigid.pop(k, None)
    rigid["loads"] = {"gravity": base["loads"]["gravity"]}
    rigid["body"][0]["motion"] = {"x": {"harmonic": {"amplitude": DELTA, "omega": w_drive}}}
    rigid["probe"] = [p for p in base["probe"] if p["kind"] == "mass_centre"]

    frozen = copy.deepcopy(base)
    frozen["part"] = [p for p in frozen["part"] if p["name"] != "water"]
    frozen.pop("container", None)
    frozen["probe"] = [p for p in frozen["probe"] if p["kind"] == "body"]
    m_t, c_t = tank["mass"], np.array(tank["position"])
    a, b, c = tank["size"]
    i_t = m_t / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    i_f = m_f / 12 * np.array([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])
    c_all = (m_t * c_t + m_f * c_f) / (m_t + m_f)
    inertia = np.diag(i_t + i_f)
    for mi, ci in ((m_t, c_t), (m_f, c_f)):
        r = ci - c_all
        inertia += mi * (r @ r * np.eye(3) - np.outer(r, r))
    body = frozen["body"][0]
    body.update(mass=float(m_t + m_f + extra_mass), position=[float(x) for x in c_all])
    body["inertia"] = [[float(x) for x in row] for row in inertia]
    body.pop("size", None)
    return {
        "rigid": rigid,
        "frozen": frozen,
        "m_f": m_f,
        "omega_drive": w_drive,
        "w1": w1,
        "m1_ratio": m1_ratio,
    }


def sway_amplitude(t, x, period: float, k: int = 10) -> float:
    """Half the peak-to-peak sway over the ``k``-th period (from ``k period``)."""
    t, x = np.asarray(t), np.asarray(x)
    w = (t >= k * period) & (t < (k + 1) * period)
    return float(np.ptp(x[w]) / 2)


def run(fast: bool = False) -> dict:
    """The tower top's sway with the water and frozen (``fast``: 6 s instead of 15 s):
    ``series`` per case (t, x) and the headline ``sway_10th_period_<case>`` (m) and the frozen
    tower's ``omega_frozen`` (rad/s)."""
    base = scene_dict("tuned_liquid_damper")
    if fast:
        base["dynamics"]["t_end"] = 6.0
    cases = {"water": base, "frozen": variants(base)["frozen"]}
    out: dict = {"series": {}}
    for name, d in cases.items():
        res = run_dict(d)
        t, x = np.asarray(res["t"]), np.asarray(res["top_x"])
        out["series"][name] = dict(t=t.tolist(), x=(x - x[0]).tolist())
    t, x = (np.asarray(out["series"]["frozen"][k]) for k in ("t", "x"))
    w = tower_frequency(t, x)
    out["omega_frozen"] = w
    k = 10 if not fast else 3
    for name, s in out["series"].items():
        out[f"sway_{k}th_period_{name}"] = sway_amplitude(s["t"], s["x"], 2 * np.pi / w, k)
    return out


def plot(result: dict, path) -> None:
    """The tower top's x displacement against time, with the water and frozen; a PNG at
    ``path``."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.5, 3.5))
    for name, s in result["series"].items():
        ax.plot(s["t"], s["x"], label=f"{name}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("tower top x displacement (m)")
    ax.set_title(TITLE, fontsize=9)
    ax.legend()
    save(fig, path)


#: the extra tank mass (kg) of the frozen run that measures the tower mode's modal mass
DM = 25.0

#: the tower's fits start after the push (s); their frequency band (rad/s) holds the tower's
#: first bending mode, not the higher ones nor the water's acoustic mode (about 95 rad/s)
T_FIT, BAND = 0.3, (1.0, 20.0)


def tower_frequency(t, x) -> float:
    """The tower's first bending frequency (rad/s) in its sway ``x(t)`` after ``T_FIT``: one
    damped sine (:func:`damped_sines`) started from the largest spectral peak in ``BAND``."""
    t, x = np.asarray(t), np.asarray(x)
    keep = t > T_FIT
    w0 = spectrum_peaks(t[keep], x[keep], 1, *BAND)
    return damped_sines(t[keep], x[keep], w0)["modes"][0][0]


def acceptance(base: dict | None = None) -> dict:
    """Issue 20, acceptance 3: the coupled run against the two-degree-of-freedom equivalent
    model built from the discretization's own numbers.

    1. *rigid tank* (the water alone, the tank body driven by ``x_t = DELTA sin(W t)``, ``W``
       half the potential-flow sloshing frequency): the water's mass centre is ``x_G = DELTA
       (1 + (m1 / m_f) W^2 / (w_f^2 - W^2)) sin(W t)`` plus free sloshing at ``w_f`` (Housner's
       equivalent: a sloshing mass ``m1`` on the spring ``m1 w_f^2`` to the tank, ``m_f - m1``
       moving with it). A fit of the forced component (frequency ``W``) and one damped sine
       gives ``w_f`` and ``m1``;
    2. *frozen* (the water's mass, centre and inertia on the tank body): the tower's frequency
       ``w_t``; without gravity ``w_t_g0`` and ``w_t_g0_dm`` with ``DM`` more on the tank (at
       the combined centre), which give that mode's modal mass ``M_tot = DM w_t_g0_dm^2 /
       (w_t_g0^2 - w_t_g0_dm^2)`` (referred to the combined centre's sway, where the water's
       force acts), and the stiffness ``K = M_tot w_t^2`` (gravity's softening included). With
       gravity the added mass's weight softens the tower as well and the same formula
       underestimates the modal mass (by 8 % on the shipped tower); ``M_tot_gravity`` is that
       estimate, for comparison;
    3. *coupled* (the scene as shipped): the tower top's two frequencies, two damped sines
       started from the spectrum's two largest peaks (:func:`spectrum_peaks`,
       :func:`damped_sines`: the steps are not uniform, a beating signal over 15 s).

    The model (a mass ``m1`` on the spring ``m1 w_f^2`` on the tower mass ``M_tot - m1`` on
    ``K``) predicts two frequencies. Returns every number, ``relative_differences`` of the
    coupled frequencies against the model's, the sway amplitudes over the tenth tower period
    with the water and frozen, and ``passed`` (within 2 % and below the frozen sway)."""
    if base is None:
        base = scene_dict("tuned_liquid_damper")
    base = copy.deepcopy(base)
    base.setdefault("output", {})["vtu_every"] = 0
    v = variants(base)
    m_f, w_drive = v["m_f"], v["omega_drive"]
    res: dict = {"m_f": m_f, "omega_drive": w_drive, "w1_potential_flow": v["w1"]}
    res["m1_potential_flow"] = v["m1_ratio"] * m_f

    r = run_dict(v["rigid"])
    t, x = np.asarray(r["t"]), np.asarray(r["G_x"])
    fit = damped_sines(t, x, [v["w1"]], known=[w_drive])
    w_f = fit["modes"][0][0]
    gain = fit["known"][0] / DELTA
    res.update(w_f=w_f, m1=m_f * (gain - 1) * (w_f**2 - w_drive**2) / w_drive**2)
    res["rigid_fit_rms"] = fit["rms"]

    def tower(d: dict) -> tuple[float, dict]:
        r = run_dict(d)
        return tower_frequency(r["t"], r["top_x"]), r

    def weightless(d: dict) -> dict:
        d["loads"]["gravity"] = [0.0, 0.0, 0.0]
        return d

    w_t, fr = tower(v["frozen"])
    w_t_dm, _ = tower(variants(base, DM)["frozen"])
    w0, _ = tower(weightless(v["frozen"]))
    w0_dm, _ = tower(weightless(variants(base, DM)["frozen"]))
    m_tot = DM * w0_dm**2 / (w0**2 - w0_dm**2)
    k = m_tot * w_t**2
    res.update(w_t=w_t, w_t_g0=w0, w_t_g0_dm=w0_dm, M_tot=m_tot, K=k)
    res["M_tot_gravity"] = DM * w_t_dm**2 / (w_t**2 - w_t_dm**2)

    m1 = res["m1"]
    k1 = m1 * w_f**2
    stiff = np.array([[k + k1, -k1], [-k1, k1]])
    mass = np.diag([m_tot - m1, m1])
    model = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(mass, stiff)).real))
    res["model_omegas"] = model.tolist()

    c = run_dict(base)
    t, x = np.asarray(c["t"]), np.asarray(c["top_x"])
    keep = t > T_FIT
    fit = damped_sines(t[keep], x[keep], spectrum_peaks(t[keep], x[keep], 2, *BAND))
    coupled = np.array([m[0] for m in fit["modes"]])
    res["coupled_omegas"] = coupled.tolist()
    res["coupled_damping_ratios"] = [m[1] for m in fit["modes"]]
    res["coupled_fit_rms"] = fit["rms"]
    res["relative_differences"] = (coupled / model - 1).tolist()

    period = 2 * np.pi / w_t
    res["sway_10th_period_fluid"] = sway_amplitude(c["t"], c["top_x"], period)
    res["sway_10th_period_frozen"] = sway_amplitude(fr["t"], fr["top_x"], period)
    res["sway_first_period_frozen"] = sway_amplitude(fr["t"], fr["top_x"], period, 0)
    res["passed"] = bool(
        all(abs(d) < 0.02 for d in res["relative_differences"])
        and res["sway_10th_period_fluid"] < res["sway_10th_period_frozen"]
    )
    return res
