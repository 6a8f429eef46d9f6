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
    """Why the group cannot run: the scene is not shipped yet (``docs/wip/``: it runs, but its
    tower is not tuned to the water's sloshing frequency)."""
    try:
        scene_dict("tuned_liquid_damper")
    except Unavailable as exc:
        return f"{exc}; it waits in docs/wip/ (issue 20)"
    return None


#: the rigid-tank run's ramp of the tank (m over s)
DELTA, TAU = 0.01, 0.1


def pencil(t, y, order: int) -> list[tuple[float, float, complex]]:
    """Matrix-pencil fit of ``y(t) = sum c_k exp(s_k t)`` (uniform steps): (omega, damping
    ratio, complex amplitude) of each oscillating pair, the largest amplitude first."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    h = t[1] - t[0]
    n = len(y)
    L = n // 3
    Y = np.array([y[i : i + L + 1] for i in range(n - L)])
    _, _, vt = np.linalg.svd(Y, full_matrices=False)
    v = vt[:order].T
    z = np.linalg.eigvals(np.linalg.pinv(v[:-1]) @ v[1:])
    s = np.log(z.astype(complex)) / h
    c = np.linalg.lstsq(np.exp(np.outer(t - t[0], s)), y.astype(complex), rcond=None)[0]
    out = [
        (float(abs(sk)), float(-sk.real / abs(sk)), 2 * ck)
        for sk, ck in zip(s, c)
        if sk.imag > 1e-9
    ]
    out.sort(key=lambda p: -abs(p[2]))
    return out


def variants(base: dict, extra_mass: float = 0.0) -> dict:
    """The scene dict ``base`` (the shipped scene) as the rigid-tank run (the water alone, the
    tank driven by a ramp of ``DELTA`` over ``TAU`` and held) and as the frozen run (the water
    replaced by its mass, centre and inertia on the tank body, plus ``extra_mass`` kg at the
    combined centre); also the water's mass ``m_f``."""
    water = next(p for p in base["part"] if p["name"] == "water")
    tank = base["body"][0]
    (lx, ly, lz), o = water["mesh"]["size"], water["mesh"]["origin"]
    m_f = water["material"]["density"] * lx * ly * lz
    c_f = np.array(o) + 0.5 * np.array([lx, ly, lz])

    rigid = copy.deepcopy(base)
    rigid["part"] = [copy.deepcopy(water)]
    for k in ("clamp", "joint"):
        rigid.pop(k, None)
    rigid["loads"] = {"gravity": base["loads"]["gravity"]}
    rigid["body"][0]["motion"] = {"x": {"table": {"t": [0.0, TAU], "v": [0.0, DELTA]}}}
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
    return {"rigid": rigid, "frozen": frozen, "m_f": m_f}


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
    keep = t > 0.3
    w = pencil(t[keep], x[keep] - x[keep].mean(), 2)[0][0]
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
DM = 100.0


def acceptance(base: dict | None = None) -> dict:
    """Issue 20, acceptance 3: the coupled run against the two-degree-of-freedom equivalent
    model built from the discretization's own numbers.

    1. *rigid tank* (the water alone, the tank body driven by a ramp of ``DELTA`` over ``TAU``
       and held): the water's first sloshing frequency ``w_f`` and its sloshing (modal) mass
       ``m1`` from the mass centre's free sloshing, ``x_G(t) = DELTA (1 - (m1 / m_f) s cos(w_f
       t + phi))`` after the ramp (``s = |sin(w_f TAU / 2) / (w_f TAU / 2)|``, the ramp's
       spectral factor; Housner's equivalent: the sloshing mass stays behind while ``m_f - m1``
       moves with the tank);
    2. *frozen* (the water's mass, centre and inertia on the tank body): the tower's frequency
       ``w_t``, and ``w_t2`` with ``DM`` more on the tank, which give that mode's modal mass
       ``M_tot = DM w_t2^2 / (w_t^2 - w_t2^2)`` and stiffness ``K = M_tot w_t^2``;
    3. *coupled* (the scene as shipped): the tower top's two frequencies (a matrix-pencil fit).

    The model (a mass ``m1`` on the spring ``m1 w_f^2`` on the tower mass ``M_tot - m1`` on
    ``K``) predicts two frequencies. Returns every number, ``relative_differences`` of the
    coupled frequencies against the model's, the sway amplitudes over the tenth tower period
    with the water and frozen, and ``passed`` (within 2 % and below the frozen sway)."""
    if base is None:
        base = scene_dict("tuned_liquid_damper")
    base = copy.deepcopy(base)
    base.setdefault("output", {})["vtu_every"] = 0
    v = variants(base)
    m_f = v["m_f"]
    res: dict = {"m_f": m_f}

    r = run_dict(v["rigid"])
    t, x = np.asarray(r["t"]), np.asarray(r["G_x"])
    keep = t > TAU + 0.2
    fit = pencil(t[keep], x[keep] - x[keep].mean(), 4)
    w_f = fit[0][0]
    s = abs(np.sin(w_f * TAU / 2) / (w_f * TAU / 2))
    res.update(w_f=w_f, m1=m_f * abs(fit[0][2]) / (DELTA * s))

    def tower(d: dict) -> tuple[float, dict]:
        r = run_dict(d)
        t, x = np.asarray(r["t"]), np.asarray(r["top_x"])
        keep = t > 0.3
        return pencil(t[keep], x[keep] - x[keep].mean(), 2)[0][0], r

    w_t, fr = tower(v["frozen"])
    w_t2, _ = tower(variants(base, DM)["frozen"])
    m_tot = DM * w_t2**2 / (w_t**2 - w_t2**2)
    k = m_tot * w_t**2
    res.update(w_t=w_t, w_t_dm=w_t2, M_tot=m_tot, K=k)

    m1 = res["m1"]
    k1 = m1 * w_f**2
    stiff = np.array([[k + k1, -k1], [-k1, k1]])
    mass = np.diag([m_tot - m1, m1])
    model = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(mass, stiff)).real))
    res["model_omegas"] = model.tolist()

    c = run_dict(base)
    t, x = np.asarray(c["t"]), np.asarray(c["top_x"])
    keep = t > 0.3
    fit = pencil(t[keep], x[keep] - x[keep].mean(), 4)
    pair = sorted(fit[:2])
    coupled = np.array([p[0] for p in pair])
    res["coupled_omegas"] = coupled.tolist()
    res["coupled_damping_ratios"] = [p[1] for p in pair]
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
