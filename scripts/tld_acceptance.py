"""Issue 20, acceptance 3: the tuned liquid damper against its two-degree-of-freedom equivalent.

Runs the shipped ``tuned_liquid_damper`` scene and three variants of it through the ``ancf`` CLI
(``target/release/ancf``, or ``ANCF=...``), each from the discretization's own numbers:

1. **rigid tank** (the water alone in the tank, the tank body driven by a quick ramp of
   ``DELTA`` along x over ``TAU`` and then held): the water's first sloshing frequency ``w_f``
   and its sloshing (modal) mass ``m1`` from the mass centre's free sloshing, ``x_G(t) = DELTA
   (1 - (m1 / m_f) s cos(w_f t + phi))`` after the ramp (``s = |sin(w_f TAU / 2) / (w_f TAU /
   2)|``, the ramp's spectral factor; Housner's equivalent: the sloshing mass left behind while
   the non-sloshing mass ``m0 = m_f - m1`` moves with the tank);
2. **frozen** (the water replaced by its mass, centre and inertia added to the tank body): the
   tower's frequency ``w_t`` with the tank and the water as a rigid mass, and with a further
   ``DM`` on the tank (``w_t2``), which gives the modal mass of that mode, ``M_tot = DM
   w_t2^2 / (w_t^2 - w_t2^2)``, and its stiffness ``K = M_tot w_t^2``;
3. **coupled** (the scene as shipped): the tower top's two frequencies.

The two-degree-of-freedom model (a sloshing mass ``m1`` on the spring ``k1 = m1 w_f^2`` on the
tower mass ``M = M_tot - m1`` on the spring ``K``) predicts two frequencies; the coupled run's
(a matrix-pencil fit of damped exponentials to the tower top's sway) must agree within 2 %, and
the sway amplitude over the tenth tower period with the fluid must be below the frozen one.

    python scripts/tld_acceptance.py [--out DIR] [--json FILE]

Exit code 1 when an acceptance fails.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np
import tomllib

from ancf.figures.tuned_liquid_damper import DELTA, TAU, pencil, sway_amplitude, variants

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENE = ROOT / "python" / "ancf" / "scenes" / "tuned_liquid_damper.toml"
ANCF = os.environ.get("ANCF", str(ROOT / "target" / "release" / "ancf"))
DM = 100.0


def toml_dumps(d: dict) -> str:
    """A minimal TOML writer for the scene dicts (tables, arrays of tables, inline values)."""

    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float)):
            return repr(float(v)) if isinstance(v, float) else str(v)
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {val(x)}" for k, x in v.items()) + " }"
        raise TypeError(v)

    out: list[str] = []

    def table(prefix: str, d: dict, array: bool = False):
        scalars = {k: v for k, v in d.items() if not _is_table(v)}
        head = f"[[{prefix}]]" if array else f"[{prefix}]"
        if prefix:
            out.append(head)
        for k, v in scalars.items():
            out.append(f"{k} = {val(v)}")
        out.append("")
        for k, v in d.items():
            name = f"{prefix}.{k}" if prefix else k
            if isinstance(v, dict) and _is_table(v):
                table(name, v)
            elif _is_table(v):
                for item in v:
                    table(name, item, array=True)

    table("", d)
    return "\n".join(out)


def _is_table(v) -> bool:
    if isinstance(v, dict):
        # sections, not inline values: those holding further tables or many keys
        return True
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def run(d: dict, out: pathlib.Path, name: str) -> dict:
    """Run scene dict ``d`` in ``out/name``: the probe columns and the wall time."""
    folder = out / name
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "scene.toml"
    path.write_text(toml_dumps(d))
    t0 = time.time()
    subprocess.run([ANCF, "run", str(path), "--out", str(folder), "-q"], check=True)
    wall = time.time() - t0
    with open(folder / "probes.csv") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    head, body = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    cols = {h: body[:, i] for i, h in enumerate(head)}
    cols["wall_time_s"] = wall
    return cols


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="out/tld_acceptance")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    base = tomllib.loads(SCENE.read_text())
    base.setdefault("output", {})["vtu_every"] = 0
    v = variants(base)
    m_f = v["m_f"]
    res: dict = {}

    r = run(v["rigid"], out, "rigid")
    t, x = r["t"], r["G_x"]
    keep = t > TAU + 0.2
    fit = pencil(t[keep], x[keep] - x[keep].mean(), 4)
    w_f = fit[0][0]
    s = abs(np.sin(w_f * TAU / 2) / (w_f * TAU / 2))
    m1 = m_f * abs(fit[0][2]) / (DELTA * s)
    res.update(w_f=w_f, m1=m1, m_f=m_f, rigid_wall_time_s=r["wall_time_s"])

    def tower(name: str, d: dict) -> tuple[float, dict]:
        r = run(d, out, name)
        t, x = r["t"], r["top_x"]
        keep = t > 0.3
        return pencil(t[keep], x[keep] - x[keep].mean(), 2)[0][0], r

    w_t, fr = tower("frozen", v["frozen"])
    w_t2, _ = tower("frozen_dm", variants(base, DM)["frozen"])
    m_tot = DM * w_t2**2 / (w_t**2 - w_t2**2)
    k = m_tot * w_t**2
    res.update(w_t=w_t, w_t_dm=w_t2, M_tot=m_tot, K=k, frozen_wall_time_s=fr["wall_time_s"])

    m = m_tot - m1
    k1 = m1 * w_f**2
    stiff = np.array([[k + k1, -k1], [-k1, k1]])
    mass = np.diag([m, m1])
    model = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(mass, stiff)).real))
    res["model_omegas"] = model.tolist()

    c = run(base, out, "coupled")
    t, x = c["t"], c["top_x"]
    keep = t > 0.3
    fit = pencil(t[keep], x[keep] - x[keep].mean(), 4)
    coupled = np.sort([p[0] for p in fit[:2]])
    res["coupled_omegas"] = coupled.tolist()
    res["coupled_damping_ratios"] = [p[1] for p in sorted(fit[:2])]
    res["coupled_wall_time_s"] = c["wall_time_s"]
    res["relative_differences"] = (coupled / model - 1).tolist()

    period = 2 * np.pi / w_t
    res["sway_10th_period_fluid"] = sway_amplitude(c["t"], c["top_x"], period)
    res["sway_10th_period_frozen"] = sway_amplitude(fr["t"], fr["top_x"], period)
    res["sway_first_period_frozen"] = sway_amplitude(fr["t"], fr["top_x"], period, 0)

    ok = all(abs(d) < 0.02 for d in res["relative_differences"]) and (
        res["sway_10th_period_fluid"] < res["sway_10th_period_frozen"]
    )
    res["passed"] = bool(ok)
    text = json.dumps(res, indent=2)
    print(text)
    if args.json:
        pathlib.Path(args.json).write_text(text)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
