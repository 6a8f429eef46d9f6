"""Shared pieces of the figure scripts: the lazy matplotlib import, shipped scenes as dicts,
runs executed here or on a Dask client, and the "this group cannot run yet" signal."""

from __future__ import annotations

from typing import Any

import numpy as np


class Unavailable(RuntimeError):
    """A figure group whose inputs do not exist in this build (e.g. the sloshing scenes before
    the fluid work has landed); the message says what is missing. The report lists it as not
    run instead of failing."""


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend (files only, no display), or an ImportError
    saying how to get it."""
    try:
        import matplotlib
    except ImportError:
        raise ImportError(
            'the figure scripts plot with matplotlib: pip install "ancf[plot]" (or matplotlib)'
        ) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig, path) -> None:
    """Write ``fig`` as a PNG at ``path`` and close it."""
    from pathlib import Path

    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(p, dpi=110)
    pyplot().close(fig)


def scene_dict(name: str) -> dict:
    """The shipped scene ``name`` as a dict, VTU output off; :class:`Unavailable` if this build
    does not ship it."""
    from .. import scenes

    if name not in scenes.names():
        raise Unavailable(f"scene {name!r} is not shipped in this build (ancf.scenes.names())")
    d = scenes.load(name).to_dict()
    d.setdefault("output", {})["vtu_every"] = 0
    return d


def require_scenes(*names: str) -> None:
    """:class:`Unavailable` unless every scene in ``names`` is shipped."""
    for n in names:
        scene_dict(n)


def run_dict(d: dict) -> dict:
    """``Scene.from_dict(d).run()``."""
    from .. import Scene

    return Scene.from_dict(d).run()


def execute(runs: list, client=None) -> list[dict]:
    """Rows (dicts, as :func:`ancf.studies.run_one` makes them) of ``runs`` (``ancf.Run``), on
    ``client`` as a Dask study when one is given, else one after the other here (no dask or
    pandas needed then)."""
    from .. import studies

    if client is not None:
        table = studies.study(runs, client=client, progress=False)
        return table.to_dict("records")
    return [
        {"name": r.name, **r.overrides, **studies.run_one(r.scene_dict(), r.overrides, r.series)}
        for r in studies._normalize(runs)
    ]


def add_probe(d: dict, probe: dict) -> dict:
    """``d`` with ``probe`` appended unless a probe of that name exists already."""
    probes = d.setdefault("probe", [])
    if all(p.get("name") != probe["name"] for p in probes):
        probes.append(probe)
    return d


def column(res: dict, *names: str) -> np.ndarray:
    """The first of the result columns ``names`` that exists (probe column names differ
    between kinds), or a KeyError listing what there is."""
    for n in names:
        if n in res:
            return np.asarray(res[n])
    raise KeyError(f"none of the columns {names} in the result (has {sorted(res)})")


def probe_of_kind(d: dict, kind: str) -> str | None:
    """The name of the first probe of ``kind`` in the scene dict ``d``."""
    for p in d.get("probe", []) or []:
        if p.get("kind") == kind:
            return p.get("name")
    return None


def finite_max(a) -> float:
    a = np.asarray(a, dtype=float)
    return float(np.max(np.abs(a))) if a.size else float("nan")


Result = dict[str, Any]


def execute_outputs(runs: list, client=None) -> tuple[list[dict], list]:
    """Like :func:`execute`, also returning each run's full output (``series=True`` runs; None
    for the others and for failed runs)."""
    from .. import studies

    if client is not None:
        table, outs = studies.study(runs, client=client, progress=False, outputs=True)
        return table.to_dict("records"), outs
    rows, outs = [], []
    for r in studies._normalize(runs):
        row = {
            "name": r.name,
            **r.overrides,
            **studies.run_one(r.scene_dict(), r.overrides, r.series),
        }
        outs.append(row.pop("output", None))
        rows.append(row)
    return rows, outs


def plot_u3_v3_grid(series: dict, meshes, first_figure: int, what: str, title: str, path) -> None:
    """The paper's 2 x 2 figure groups: u3 (top) and v3 (bottom) of a point against t, one mesh
    a column, plain solid and curvature dashed (``series[f"{mesh}_{variant}"]`` with ``t``, ``u3``
    and ``v3``); the panels are Figs. ``first_figure + 2 col + row``; a PNG at ``path``."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    labels = {"u3": ("displacement", "$u_3$ [m]"), "v3": ("velocity", "$v_3$ [m/s]")}
    for col, mesh in enumerate(meshes):
        for row, q in enumerate(("u3", "v3")):
            ax = axes[row, col]
            for variant, style in (("plain", "-"), ("curvature", "--")):
                v = series[f"{mesh}_{variant}"]
                ax.plot(v["t"], v[q], style, label=variant)
            n = first_figure + 2 * col + row
            ax.set_title(f"Fig. {n}: {mesh}, {what} $X_3$ {labels[q][0]}")
            ax.set_ylabel(labels[q][1])
            ax.legend()
            if row == 1:
                ax.set_xlabel("t [s]")
    fig.suptitle(title)
    save(fig, path)
