"""Studies: lists of independent scene runs executed as ``dask.distributed`` tasks.

A *run* is a scene (its dict, ``Scene.to_dict()``, so a worker needs only the installed
package) plus overrides::

    import ancf
    base = ancf.scenes.load("pendulum_bricks_curvature").to_dict()
    runs = [ancf.Run(base, {"dynamics.dt": dt, "dynamics.t_end": 0.5}, name=f"dt={dt}")
            for dt in (4e-3, 2e-3, 1e-3)]
    table = ancf.study(runs)                 # a pandas DataFrame, one row per run
    table = ancf.study(runs, scheduler="tcp://10.0.0.5:8786", csv="study.csv")

Each row has ``name``, ``status`` (an :class:`ancf.Status`: "finished" or "failed"; "ok" is
accepted as an alias), ``error`` (the exception text of a failed
run, empty otherwise), ``wall_time`` (s, the task around the run on its worker), ``worker`` (the
worker's address), the summary numbers (``steps``, ``newton_iterations``, ``n_dofs``,
``n_reduced``, ...), the overrides as columns and the last value of every probe column as
``final_<column>``. A run that raises stays a row with its error; the study goes on.

Without ``client`` or ``scheduler`` a local cluster is started in-process (one single-threaded
worker process per core, ``RAYON_NUM_THREADS=1`` in each so two runs do not fight over the
cores) and closed at the end. Workers of an existing cluster should be started single-threaded
the same way: ``RAYON_NUM_THREADS=1 dask worker ADDRESS --nthreads 1``.
Needs the ``dask`` extra: ``pip install "ancf[dask]"`` (dask[distributed] and pandas).
"""

from __future__ import annotations

import copy
import os
import sys
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._columns import NOT_PROBES
from ._status import Status, is_finished

__all__ = ["Run", "study", "sequential", "run_one", "apply_overrides", "local_client"]

#: Summary fields copied into the table (when the run has them).
_SUMMARY = (
    "element",
    "n_dofs",
    "n_reduced",
    "n_free",
    "constraint_rows",
    "redundant_constraints",
    "steps",
    "rejected_steps",
    "newton_iterations",
    "factorizations",
    "t_final",
    "max_constraint_violation",
    "final_kinetic",
    "final_strain",
    "peak_memory_bytes",
)


@dataclass
class Run:
    """One run of a study: ``scene`` (a dict as ``Scene.to_dict`` gives it, an ``ancf.Scene``
    or the name of a shipped scene), ``overrides`` (``{"dynamics.dt": 1e-3, "mesh.cells": [4, 1,
    1]}``: dotted paths into the scene dict; a value of a nested dict is merged) and a ``name``
    for the table (default ``run<i>``). ``series=True`` keeps the run's full output (all probe
    series) for ``study(..., outputs=True)``."""

    scene: Any
    overrides: dict = field(default_factory=dict)
    name: str | None = None
    series: bool = False

    def scene_dict(self) -> dict:
        """The scene as a plain dict (resolving a name or a Scene)."""
        s = self.scene
        if isinstance(s, str):
            from . import scenes

            s = scenes.load(s)
        if hasattr(s, "to_dict"):
            s = s.to_dict()
        if not isinstance(s, dict):
            raise TypeError(f"Run.scene must be a dict, an ancf.Scene or a scene name, got {s!r}")
        return s


def apply_overrides(scene: dict, overrides: dict) -> dict:
    """A copy of ``scene`` with ``overrides`` applied: keys are dotted paths
    (``"dynamics.dt"``; ``"probe.0.point"`` indexes a list), values replace what is there, except
    that a dict value is merged into a dict. A path through a missing section creates it."""
    out = copy.deepcopy(scene)
    for key, value in overrides.items():
        if not isinstance(key, str) or not key:
            raise KeyError(f"override key must be a dotted path string, got {key!r}")
        parts = key.split(".")
        node = out
        for i, part in enumerate(parts[:-1]):
            where = ".".join(parts[: i + 1])
            if isinstance(node, list):
                node = node[_index(part, where, len(node))]
            else:
                if node.get(part) is None:
                    node[part] = {}
                node = node[part]
            if not isinstance(node, (dict, list)):
                raise KeyError(f"override {key!r}: {where} is not a section")
        last = parts[-1]
        if isinstance(node, list):
            node[_index(last, key, len(node))] = copy.deepcopy(value)
        elif isinstance(value, dict) and isinstance(node.get(last), dict):
            node[last] = {**node[last], **copy.deepcopy(value)}
        else:
            node[last] = copy.deepcopy(value)
    return out


def _index(part: str, where: str, n: int) -> int:
    try:
        i = int(part)
    except ValueError:
        raise KeyError(f"override path {where!r}: a list index must be an integer") from None
    if not -n <= i < n:
        raise KeyError(f"override path {where!r}: index {i} out of range (length {n})")
    return i


def run_one(scene: dict, overrides: dict | None = None, series: bool = False) -> dict:
    """Run one scene dict with overrides and return a row (a dict): status, error, wall_time,
    worker, the summary numbers and the final probe values; with ``series`` also ``output``
    (the whole result of ``Scene.run``). Never raises for a failing run: that is a row with
    ``status = "failed"`` and the error. This is the task a study sends to its workers."""
    import numpy as np

    from . import Scene

    row: dict[str, Any] = {
        "status": Status("finished"),
        "error": "",
        "worker": _worker_name(),
        "pid": os.getpid(),
    }
    t0 = time.perf_counter()
    try:
        d = apply_overrides(scene, overrides or {})
        out = Scene.from_dict(d).run()
    except Exception as exc:  # a failed run is a row, not a failed study
        row.update(status=Status("failed"), error=f"{type(exc).__name__}: {exc}")
        row["wall_time"] = time.perf_counter() - t0
        return row
    row["wall_time"] = time.perf_counter() - t0
    summary = out.get("summary", {})
    for k in _SUMMARY:
        if k in summary:
            row[k] = summary[k]
    row["run_time"] = summary.get("wall_time")
    for k, v in out.items():
        if k in NOT_PROBES:
            continue
        a = np.asarray(v)
        if a.ndim == 1 and a.size:
            row[f"final_{k}"] = float(a[-1])
        elif a.ndim == 0:
            row[f"final_{k}"] = float(a)
    if series:
        row["output"] = out
    return row


def _worker_name() -> str:
    # a Dask worker has imported distributed; a sequence in this process need not pay for the
    # import (0.5-1 s, once) just to learn that it is not on one
    dist = sys.modules.get("distributed")
    if dist is None:
        return "local"
    try:
        return str(dist.get_worker().address)
    except (AttributeError, ValueError):
        return "local"


def _require_dask():
    try:
        import distributed  # noqa: F401
        import pandas  # noqa: F401
    except ImportError as exc:
        raise ImportError(
            'ancf.study needs dask.distributed and pandas: pip install "ancf[dask]" '
            f"(missing: {exc.name})"
        ) from None


def local_client(n_workers: int | None = None):
    """An in-process ``LocalCluster`` client: ``n_workers`` (default the core count)
    single-threaded worker processes with ``RAYON_NUM_THREADS=1``, no dashboard. Close it with
    ``client.close(); client.cluster.close()`` (``study`` does that for the one it starts)."""
    _require_dask()
    import logging

    from distributed import Client, LocalCluster

    n = n_workers or os.cpu_count() or 1
    cluster = LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
        env={"RAYON_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"},
    )
    return Client(cluster)


def _normalize(runs) -> list[Run]:
    out = []
    for i, r in enumerate(runs):
        if isinstance(r, Run):
            run = r
        elif isinstance(r, dict) and "scene" in r:
            run = Run(**r)
        elif isinstance(r, tuple) and len(r) in (1, 2, 3):
            run = Run(*r)
        elif isinstance(r, dict) or hasattr(r, "to_dict") or isinstance(r, str):
            run = Run(r)
        else:
            raise TypeError(
                f"runs[{i}]: expected an ancf.Run, a (scene, overrides) tuple or a "
                f"scene, got {type(r).__name__}"
            )
        if run.name is None:
            run = Run(run.scene, dict(run.overrides), f"run{i}", run.series)
        out.append(run)
    return out


def study(
    runs,
    client=None,
    *,
    scheduler: str | None = None,
    n_workers: int | None = None,
    csv: str | os.PathLike | None = None,
    progress: bool = True,
    outputs: bool = False,
):
    """Run every run of ``runs`` (``ancf.Run``, ``(scene, overrides)`` tuples or bare scenes)
    as a ``dask.distributed`` task and gather one table.

    Parameters
    ----------
    runs : iterable
        The runs; each scene travels to the workers as its dict.
    client : distributed.Client, optional
        An existing client. Otherwise ``scheduler`` (an address, e.g. ``"tcp://127.0.0.1:8786"``)
        connects to a running scheduler, or a local cluster of ``n_workers`` (default the core
        count) single-threaded workers is started for this study and closed afterwards.
    csv : path, optional
        Also write the table there.
    progress : bool
        A tqdm bar over finished runs (if tqdm is installed).
    outputs : bool
        Return ``(table, outputs)``, ``outputs[i]`` the full ``Scene.run`` result of run ``i``
        when it asked for ``series=True`` (else None).

    Returns
    -------
    pandas.DataFrame, one row per run in the order given (columns: ``name``, ``status``,
    ``error``, ``wall_time``, ``worker``, the overrides, summary numbers, ``final_*``).
    """
    _require_dask()
    from distributed import Client, as_completed

    items = _normalize(runs)
    scenes = [r.scene_dict() for r in items]
    own = None
    if client is None:
        if scheduler is not None:
            client = own = Client(scheduler)
        else:
            client = own = local_client(n_workers)
    rows: list[dict | None] = [None] * len(items)
    try:
        futures = {}
        tag = uuid.uuid4().hex[:8]  # keys unique per study: a shared client keeps old results
        for i, (r, d) in enumerate(zip(items, scenes)):
            # an explicit unique key: two identical runs are two tasks (timings), not one
            fut = client.submit(run_one, d, r.overrides, r.series, key=f"ancf-run-{tag}-{i}")
            futures[fut] = i
        bar = _bar(len(items)) if progress else None
        try:
            for fut in as_completed(list(futures)):
                i = futures[fut]
                if fut.status == "finished":
                    rows[i] = fut.result()
                else:  # the task itself died (worker lost, unpicklable input): still a row
                    exc = fut.exception()
                    rows[i] = {"status": "failed", "error": f"{type(exc).__name__}: {exc}"}
                if bar is not None:
                    bar.update(1)
                    bar.set_postfix(
                        failed=sum(1 for r in rows if r and not is_finished(r["status"]))
                    )
        finally:
            if bar is not None:
                bar.close()
    finally:
        if own is not None:
            cluster = getattr(own, "cluster", None)
            own.close()
            if cluster is not None and scheduler is None:
                cluster.close()
    df, outs = _table(items, rows, csv)
    return (df, outs) if outputs else df


def _table(items: list[Run], rows: list, csv) -> tuple:
    """The DataFrame of the rows (in the order of the runs; name, status, error, wall_time and
    worker first) and the runs' full outputs; written to ``csv`` when given."""
    import pandas as pd

    outs, table = [], []
    for r, row in zip(items, rows):
        row = dict(row or {"status": "failed", "error": "no result"})
        outs.append(row.pop("output", None))
        flat = {k: _cell(v) for k, v in r.overrides.items()}
        table.append({"name": r.name, **flat, **row})
    df = pd.DataFrame(table)
    front = ["name", "status", "error", "wall_time", "worker"]
    df = df[[c for c in front if c in df] + [c for c in df if c not in front]]
    if csv is not None:
        Path(csv).parent.mkdir(parents=True, exist_ok=True)
        df.to_csv(csv, index=False)
    return df, outs


def _cell(v):
    """An override value as a table cell (lists as text, so the column stays one dtype)."""
    return str(v) if isinstance(v, (list, tuple, dict)) else v


def _bar(total: int):
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=total, desc="study", unit="run")


def sequential(runs, *, csv: str | os.PathLike | None = None, outputs: bool = False):
    """The same table as ``study`` with every run in this process, one after the other (no
    dask needed for the runs; pandas for the table). For comparisons and small studies."""
    items = _normalize(runs)
    rows = [run_one(r.scene_dict(), r.overrides, r.series) for r in items]
    df, outs = _table(items, rows, csv)
    return (df, outs) if outputs else df
