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
import subprocess
import sys
import time
from pathlib import Path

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
        status="ok",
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


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return html.escape("" if v is None else str(v))


def _table(rows: list[dict], cols: list[str] | None = None) -> str:
    if not rows:
        return "<p>(none)</p>"
    cols = cols or list(dict.fromkeys(k for r in rows for k in r))
    head = "".join(f"<th>{html.escape(c)}</th>" for c in cols)
    body = "".join(
        "<tr>" + "".join(f"<td>{_fmt(r.get(c))}</td>" for c in cols) + "</tr>" for r in rows
    )
    return f"<table><tr>{head}</tr>{body}</table>"


def _html(data: dict, out: Path) -> str:
    groups = data["groups"]
    ran = sum(g["status"] == "ok" for g in groups)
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
                    "s": g.get("seconds"),
                    "why not": g.get("reason", ""),
                }
                for g in groups
            ]
        ),
    ]
    for g in groups:
        if g["status"] != "ok":
            continue
        img = base64.b64encode((out / g["png"]).read_bytes()).decode("ascii")
        nums = {k: v for k, v in g["numbers"].items() if not isinstance(v, list)}
        parts += [
            f"<h2 id='{g['group']}'>{html.escape(g['title'])}</h2>",
            f"<p>{html.escape(g['doc'])}</p>",
            f"<img alt='{g['group']}' src='data:image/png;base64,{img}'>",
        ]
        if nums:
            parts.append(_table([{"number": k, "value": v} for k, v in nums.items()]))
        for k, v in g["numbers"].items():
            if isinstance(v, list):
                parts += [f"<h3>{html.escape(g['group'])}: {html.escape(k)}</h3>", _table(v)]
    parts += [
        "<h2>Scenes: DOF, constraint rank, reduced DOF</h2>",
        _table(data["scenes"]),
        "<h2>Stability matrix: stiff and extreme cases</h2>",
        "<p>Each case must finish with bounded energy (the energy gained since t = 0, kinetic + "
        "strain + dissipated, over the work done since then by gravity and the walls: "
        "<i>excess</i>, within 1% for the solids, 5% for the step of T1/11 and the fluid) or "
        "stop with a clear error (expected <i>either</i>: the fluid cases); never NaN.</p>",
        _table(data["stability"]),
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
