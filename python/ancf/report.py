"""``ancf report [--fast] --out DIR`` (also ``python -m ancf.report``): run every available figure
group, the stability matrix and the scene table, and write one self-contained ``DIR/index.html``
(figures embedded as base64 PNG) with ``DIR/<group>.png``, ``DIR/report.json`` (every headline
number) and the study tables as CSV.

The independent runs (work-precision ladder, stability matrix, scene table) are Dask tasks on
``--scheduler ADDRESS`` or, by default, on an in-process local cluster of single-threaded
workers (``--workers N``, default the core count); ``--no-dask`` runs everything here, one after
the other (also the fallback when dask is not installed). Groups whose inputs this build lacks
(the sloshing scenes before the fluid work) are listed as not run, with the reason.
Needs matplotlib (``pip install "ancf[plot]"``); dask and pandas for the studies (``ancf[dask]``).
"""

from __future__ import annotations

import argparse
import base64
import html
import inspect
import json
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

from ._status import Status, is_finished

__all__ = ["main", "build", "environment", "scene_table"]


def environment(client=None) -> dict:
    """Versions, CPU, thread settings, the git commit and the Dask workers."""
    import numpy
    import scipy

    import ancf

    env = {
        "ancf": ancf.__version__,
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "RAYON_NUM_THREADS (this process; Dask workers: 1)": os.environ.get(
            "RAYON_NUM_THREADS", "(unset: all cores)"
        ),
        "git commit": _git_commit(),
        "load average": " ".join(f"{x:.2f}" for x in os.getloadavg()),
    }
    for mod in ("matplotlib", "dask", "distributed", "pandas"):
        try:
            env[mod] = __import__(mod).__version__
        except ImportError:
            env[mod] = "not installed"
    if client is not None:
        info = client.scheduler_info()
        workers = info.get("workers", {})
        env["dask scheduler"] = info.get("address", "?")
        env["dask workers"] = (
            f"{len(workers)} x {sorted({w.get('nthreads') for w in workers.values()})} threads"
        )
    else:
        env["dask"] = env["dask"] + " (runs here, in sequence)"
    return env


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _git_commit() -> str:
    """The checkout's commit (with "+ changes" when the tree is dirty), or what is known."""
    here = Path(__file__).resolve().parent
    try:
        sha = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        return sha + (" + uncommitted changes" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown (not a git checkout: an installed wheel)"


def scene_table(client=None) -> list[dict]:
    """DOF, constraint rows, constraint rank, reduced DOF and bodies of every shipped scene,
    from a one-step run (a static scene: its solve)."""
    from . import scenes, studies

    runs = []
    for name in scenes.names():
        d = scenes.load(name).to_dict()
        d.setdefault("output", {})["vtu_every"] = 0
        over = {}
        if d.get("dynamics"):
            over = {"dynamics.t_end": d["dynamics"]["dt"], "dynamics.output_every": 1}
        runs.append(studies.Run(d, over, name=name))
    if client is not None:
        rows = studies.study(runs, client=client, progress=False).to_dict("records")
    else:
        rows = [{"name": r.name, **studies.run_one(r.scene, r.overrides)} for r in runs]
    out = []
    for r, run in zip(rows, runs):
        n = _num(r.get("n_dofs"))
        rows_c = _num(r.get("constraint_rows"))
        red = _num(r.get("redundant_constraints"))
        reduced = _num(r.get("n_reduced"))
        if reduced is None and _num(r.get("n_free")) is not None and n is not None:
            # a static scene: the clamps are its constraint rows (all independent)
            reduced = _num(r.get("n_free"))
            rows_c, red = n - reduced, 0
        out.append(
            dict(
                scene=run.name,
                element=r.get("element", ""),
                dof=n,
                bodies=len(run.scene.get("body") or []),
                constraint_rows=rows_c,
                constraint_rank=None if rows_c is None or red is None else rows_c - red,
                reduced_dof=reduced,
                status=r.get("status"),
                error=r.get("error", ""),
            )
        )
    return out


def _num(v):
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return None if f != f else int(f)


def _run_group(name: str, fast: bool, client, out: Path) -> dict:
    from . import figures

    rec = {"group": name, "title": figures.GROUPS[name]}
    why = figures.unavailable(name)
    if why:
        rec.update(status="not run", reason=why)
        return rec
    mod = figures.group(name)
    t0 = time.perf_counter()
    try:
        kwargs = {"client": client} if "client" in inspect.signature(mod.run).parameters else {}
        res = mod.run(fast, **kwargs)
        png = out / f"{name}.png"
        mod.plot(res, png)
    except Exception as exc:  # one failing group is a row of the report, not its end
        rec.update(status="failed", reason=f"{type(exc).__name__}: {exc}")
        return rec
    from .figures.__main__ import headline

    rec.update(
        status=Status("finished"),
        seconds=time.perf_counter() - t0,
        png=png.name,
        numbers=headline(res),
        doc=(mod.__doc__ or "").strip().split("\n\n")[0],
    )
    return rec


def build(out, fast: bool = False, client=None, groups=None) -> dict:
    """Run everything and write ``out/index.html``; returns the report's data (also written to
    ``out/report.json``)."""
    from . import figures, stability

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    # a report that fails leaves no index.html (not even an older run's)
    (out / "index.html").unlink(missing_ok=True)
    t0 = time.perf_counter()
    data: dict = {"fast": fast, "environment": environment(client)}
    data["scenes"] = scene_table(client)
    data["stability"] = stability.outcomes(fast, client)
    data["groups"] = [_run_group(g, fast, client, out) for g in (groups or figures.names())]
    data["seconds"] = time.perf_counter() - t0
    (out / "report.json").write_text(json.dumps(data, indent=1, default=str) + "\n")
    (out / "index.html").write_text(_html(data, out))
    return data


# ---- HTML ----------------------------------------------------------------------------------

_CSS = """
body { font-family: sans-serif; max-width: 1200px; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
td, th { border: 1px solid #bbb; padding: 3px 8px; text-align: left; }
th { background: #eee; } .ok { color: #060; } .bad { color: #a00; } .skip { color: #777; }
img { max-width: 100%; border: 1px solid #ddd; } h2 { border-bottom: 1px solid #ccc; }
"""


# ---- text and labels ------------------------------------------------------------------------

_ROLE = re.compile(r":[a-z]+(?::[a-z]+)?:`~?([^`]+)`")
_LITERAL = re.compile(r"``([^`]+)``")
_INTERPRETED = re.compile(r"`([^`]+)`")
_EMPHASIS = re.compile(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])")
_MATH = {
    r"\rho_\infty": "\u03c1\u221e",
    r"\omega_1": "\u03c9\u2081",
    r"\omega": "\u03c9",
    r"\Delta": "\u0394",
    r"\mathbf": "",
    "omega_1": "\u03c9\u2081",
}


def _text(doc: str) -> str:
    """A docstring paragraph as HTML: RST roles (``:mod:`x```), literals (````x````) and
    interpreted text as ``<code>``, ``*x*`` as ``<i>``, line breaks joined; no markup left."""
    out = html.escape(" ".join(doc.split()), quote=False)
    out = _ROLE.sub(lambda m: f"<code>{m.group(1)}</code>", out)
    out = _LITERAL.sub(lambda m: f"<code>{m.group(1)}</code>", out)
    out = _INTERPRETED.sub(lambda m: f"<code>{m.group(1)}</code>", out)
    return _EMPHASIS.sub(lambda m: f"<i>{m.group(1)}</i>", out)


def _plain(title: str) -> str:
    """A matplotlib title (mathtext in ``$...$``) as plain HTML text."""
    out = title
    for k, v in _MATH.items():
        out = out.replace(k, v)
    out = re.sub(r"_\{([^}]*)\}", r"\1", out)
    out = out.replace("{", "").replace("}", "").replace("$", "")
    return html.escape(out, quote=False)


#: What the mesh / variant parts of a headline number's name mean.
_VARIANTS = {
    "bricks": "bricks",
    "tets": "tetrahedra",
    "plain": "plain",
    "curvature": "curvature conditions",
}

#: Headline numbers by the start of their name: (label, unit); the rest of the name (the mesh
#: and variant, or rho_inf) goes in parentheses. Per group first, then for every group.
_NUMBERS: dict[tuple[str | None, str], tuple[str, str]] = {
    (None, "max_jump_x1"): ("largest gradient jump across the interface, X1 direction", "-"),
    (None, "max_jump"): ("largest gradient jump across the interface, any direction", "-"),
    (None, "centrifugal_E11"): ("centrifugal strain E11 (theory)", "-"),
    (None, "mean_E11"): ("mean normal strain E11 at B", "-"),
    (None, "max_E11"): ("largest normal strain E11 at B", "-"),
    (None, "min_u3"): ("lowest tip X3 displacement", "m"),
    (None, "max_abs_v3"): ("largest |X3 velocity|", "m/s"),
    (None, "max_abs_u3"): ("largest |X3 displacement| of the mass centre", "m"),
    ("pendulum_tip", "max_rigid_deviation"): (
        "largest deviation of the tip from the rigid circle",
        "fraction of the length",
    ),
    ("pendulum_tip", "max_u3_difference"): (
        "largest X3 difference, plain against curvature conditions",
        "fraction of the length",
    ),
    ("sloshing_mass_centre", "max_u3_difference"): (
        "largest X3 difference, plain against curvature conditions",
        "m",
    ),
    (None, "max_elevation_range"): ("largest free-surface elevation range", "m"),
    (None, "max_slope_jump"): ("largest free-surface slope jump", "-"),
    (None, "order_rho"): ("observed order of the error in dt", ""),
    (None, "t_end"): ("end time", "s"),
    (None, "reference_dt"): ("reference run's step", "s"),
    (None, "omega_theory"): ("\u03c9\u2081 of potential flow (theory)", "rad/s"),
    (None, "cells"): ("cells per direction", ""),
}

#: Table columns: (label, unit).
_COLUMNS: dict[str, tuple[str, str]] = {
    "rho_inf": ("\u03c1\u221e", ""),
    "dt": ("step dt", "s"),
    "steps": ("steps", ""),
    "newton_iterations": ("Newton iterations", ""),
    "wall_time": ("wall time", "s"),
    "error": ("error", ""),
    "option": ("option", ""),
    "k": ("bulk modulus k", "Pa"),
    "cells": ("cells", ""),
    "omega_1": ("\u03c9\u2081", "rad/s"),
    "fit_rms": ("sine fit rms", "relative"),
    "relative_error": ("\u03c9\u2081 error", "relative"),
    "status": ("status", ""),
    "mesh": ("mesh", ""),
    "max_jump_x1": ("largest gradient jump, X1 direction", "-"),
    "elements": ("elements", ""),
    "dof": ("DOF", ""),
    "max_difference_to_ancf": ("largest difference to ANCF", "fraction of the amplitude"),
    "scene": ("scene", ""),
    "element": ("element", ""),
    "bodies": ("bodies", ""),
    "constraint_rows": ("constraint rows", ""),
    "constraint_rank": ("constraint rank", ""),
    "reduced_dof": ("reduced DOF", ""),
}

#: The work-precision table's error is a length.
_GROUP_COLUMNS = {("work_precision", "error"): ("tip A error", "m")}


def _with_unit(label: str, unit: str) -> str:
    """``label (unit)``; ``-`` is a dimensionless quantity, ``""`` a count or a name."""
    if unit == "-":
        unit = "dimensionless"
    return f"{label} ({unit})" if unit else label


def number_label(name: str, group: str | None = None) -> str:
    """A headline number's name as words with its unit, e.g. ``max_rigid_deviation_bricks_plain``
    -> "largest deviation of the tip from the rigid circle, bricks, plain (fraction of the
    length)"."""
    for key in sorted(_NUMBERS, key=lambda k: (k[0] is None, -len(k[1]))):
        g, start = key
        if g not in (None, group) or not (name == start or name.startswith(start + "_")):
            continue
        label, unit = _NUMBERS[key]
        rest = name[len(start) :].strip("_")
        if start == "order_rho":
            label += f", \u03c1\u221e = {rest}"
        elif rest:
            label += ", " + ", ".join(_VARIANTS.get(p, p) for p in rest.split("_"))
        return _with_unit(label, unit)
    return name.replace("_", " ")


def column_label(name: str, group: str | None = None) -> str:
    """A table column's name as words with its unit (``wall_time`` -> "wall time (s)")."""
    label, unit = _GROUP_COLUMNS.get((group, name)) or _COLUMNS.get(name) or (name, "")
    return _with_unit(label.replace("_", " "), unit)


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return html.escape("" if v is None else str(v))


def _table(rows: list[dict], cols: list[str] | None = None, labels=None) -> str:
    """An HTML table; ``labels(column) -> header text`` (default: the column's name)."""
    if not rows:
        return "<p>(none)</p>"
    cols = cols or list(dict.fromkeys(k for r in rows for k in r))
    label = labels or (lambda c: c)
    head = "".join(f"<th>{html.escape(label(c))}</th>" for c in cols)
    body = "".join(
        "<tr>" + "".join(f"<td>{_fmt(r.get(c))}</td>" for c in cols) + "</tr>" for r in rows
    )
    return f"<table><tr>{head}</tr>{body}</table>"


def _html(data: dict, out: Path) -> str:
    groups = data["groups"]
    ran = sum(is_finished(g["status"]) for g in groups)
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>ancf report</title>",
        f"<style>{_CSS}</style></head><body>",
        "<h1>ancf: the paper's figures, stability and work-precision</h1>",
        f"<p>{'Fast' if data['fast'] else 'Full'} mode, {data['seconds']:.0f} s; "
        f"{ran} of {len(groups)} figure groups ran.</p>",
        "<h2>Figure groups</h2>",
        _table(
            [
                {
                    "group": g["group"],
                    "shows": g["title"],
                    "status": g["status"],
                    "time (s)": g.get("seconds"),
                    "why not": g.get("reason", ""),
                }
                for g in groups
            ]
        ),
    ]
    for g in groups:
        if not is_finished(g["status"]):
            continue
        img = base64.b64encode((out / g["png"]).read_bytes()).decode("ascii")
        nums = {k: v for k, v in g["numbers"].items() if not isinstance(v, list)}
        name = g["group"]
        parts += [
            f"<h2 id='{name}'>{_plain(g['title'])}</h2>",
            f"<p>{_text(g['doc'])}</p>",
            f"<img alt='{name}' src='data:image/png;base64,{img}'>",
        ]
        if nums:
            rows = [{"quantity": number_label(k, name), "value": v} for k, v in nums.items()]
            parts.append(_table(rows))
        for k, v in g["numbers"].items():
            if isinstance(v, list):
                parts += [
                    f"<h3>{_plain(g['title'])}: {html.escape(k.replace('_', ' '))}</h3>",
                    _table(v, labels=lambda c, name=name: column_label(c, name)),
                ]
    parts += [
        "<h2>Scenes: DOF, constraint rank, reduced DOF</h2>",
        _table(data["scenes"], labels=column_label),
        "<h2>Stability matrix: stiff and extreme cases</h2>",
        "<p>Each case must finish with bounded energy (the energy gained since t = 0, kinetic + "
        "strain + dissipated, over the work done since then by gravity and the walls: "
        "<i>excess</i>, within 1% for the solids, 5% for the step of T1/11 and the fluid) or "
        "stop with a clear error (expected <i>either</i>: the fluid cases); never NaN.</p>",
        _table(data["stability"], labels=column_label),
        "<h2>Environment</h2>",
        _table([{"item": k, "value": v} for k, v in data["environment"].items()]),
        "</body></html>",
    ]
    return "\n".join(parts)


# ---- command line --------------------------------------------------------------------------


def client_from_args(a) -> tuple:
    """``(client, close)`` from ``--scheduler`` / ``--workers`` / ``--no-dask``: None when
    the runs stay here (``--no-dask``, or dask not installed: said on stderr)."""
    if getattr(a, "no_dask", False):
        return None, lambda: None
    from . import studies

    try:
        studies._require_dask()
    except ImportError as exc:
        if a.scheduler and a.scheduler != "local":
            raise
        print(f"ancf: {exc}; running in sequence", file=sys.stderr)
        return None, lambda: None
    if a.scheduler and a.scheduler != "local":
        from distributed import Client

        client = Client(a.scheduler)
        return client, client.close
    client = studies.local_client(a.workers)

    def close():
        cluster = client.cluster
        client.close()
        cluster.close()

    return client, close


#: The modules the report cannot do without, with the extra that installs each.
REQUIRED = {"matplotlib": "plot"}


def missing_dependencies() -> list[tuple[str, str]]:
    """``(module, extra)`` of every required module that does not import (the report checks
    before any work: without matplotlib no figure could be drawn)."""
    import importlib.util

    out = []
    for mod, extra in REQUIRED.items():
        try:
            found = importlib.util.find_spec(mod) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            out.append((mod, extra))
    return out


def main(argv: list[str] | None = None) -> int:
    """``ancf report [--fast] --out DIR [--scheduler ADDRESS]``; returns the exit code."""
    p = argparse.ArgumentParser(prog="ancf report", description=__doc__.split("\n\n")[0])
    p.add_argument("--fast", action="store_true", help="short runs (CI smoke test, minutes)")
    p.add_argument("--out", type=Path, default=Path("report"), help="output folder")
    p.add_argument("--scheduler", help="Dask scheduler address (default: a local cluster)")
    p.add_argument("--workers", type=int, help="local cluster size (default: the cores)")
    p.add_argument("--no-dask", action="store_true", help="run everything in this process")
    p.add_argument("--groups", nargs="+", help="only these figure groups")
    a = p.parse_args(argv)
    from . import figures

    for g in a.groups or []:
        if g not in figures.GROUPS:
            p.error(f"--groups: no figure group {g!r}; groups: {', '.join(figures.GROUPS)}")
    missing = missing_dependencies()
    if missing:
        mods = ", ".join(m for m, _ in missing)
        extras = ",".join(sorted({x for _, x in missing}))
        print(
            f'ancf report: needs {mods}, not installed: pip install "ancf[{extras}]"'
            f" (nothing was run, no {a.out / 'index.html'} written)",
            file=sys.stderr,
        )
        return 2
    client, close = client_from_args(a)
    try:
        data = build(a.out, a.fast, client, a.groups)
    finally:
        close()
    for g in data["groups"]:
        print(f"{g['group']}: {g['status']}" + (f" ({g['reason']})" if g.get("reason") else ""))
    bad = [g for g in data["groups"] if g["status"] == "failed"]
    unstable = [s for s in data["stability"] if not s["pass"]]
    print(f"wrote {a.out / 'index.html'} in {data['seconds']:.0f} s")
    return 1 if bad or unstable else 0


if __name__ == "__main__":
    sys.exit(main())
