"""Wall time of a sweep of 8 runs on a local Dask cluster of 2 single-threaded workers against
the same 8 runs in sequence on one thread (this process, RAYON_NUM_THREADS=1), run by run:

    RAYON_NUM_THREADS=1 python scripts/bench_study.py [--t-end 2.0] [--runs 8]
    RAYON_NUM_THREADS=1 python scripts/bench_study.py --ab 3 [--t-end 0.5]

The runs: the soft pendulum (two bricks, curvature conditions) at dt = 1e-3 for 8 spectral
radii. Prints every run's time (``wall_time``: the run in ``run_one``; ``run``: the core's own
timer), the voluntary context switches of the sequence, both totals, the per-run ratio and the
load average before and after (the machine may be shared). The one-time imports the sequence
pays (``distributed`` for the worker name, ``pandas`` for the table) are done and timed first,
so the sequence's total is its runs.

``--ab N``: N interleaved rounds of the sequence alone, each in a fresh process, with the
calling thread as rayon's one worker (the default, ``ancf._ancf._rayon_inline()``) and without
it (``ANCF_INLINE_RAYON=0``: every parallel loop handed to the global pool's thread, as before
issue 22 point 5); prints the medians of the per-run time, of the context switches per run and
of the caller thread's sleep per run (wall - CPU - run-queue wait, from
/proc/thread-self/schedstat), then the time of one parallel loop after 500 us of serial work
both ways (the hand-off's wake-up of the sleeping pool thread and back)."""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time

import ancf
from ancf._status import is_finished

RHOS = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]


def _runs(t_end: float, n: int) -> list:
    base = ancf.scenes.load("pendulum_bricks_curvature").to_dict()
    base["output"]["vtu_every"] = 0
    return [
        ancf.Run(base, {"dynamics.t_end": t_end, "dynamics.dt": 1e-3, "dynamics.rho_inf": r})
        for r in RHOS[:n]
    ]


def _schedstat() -> tuple[float, float]:
    """(CPU, run-queue wait) of this thread so far, s (Linux)."""
    try:
        with open("/proc/thread-self/schedstat") as f:
            cpu, wait, _ = f.read().split()
        return int(cpu) / 1e9, int(wait) / 1e9
    except OSError:
        return float("nan"), float("nan")


def _sequence_only(t_end: float, n: int) -> None:
    """One sequence, run by run, printed as one JSON line (the --ab rounds' child)."""
    import distributed  # noqa: F401 (the one-time imports, outside the timed runs)
    import pandas  # noqa: F401

    ancf.studies._worker_name()
    per = []
    for run in _runs(t_end, n):
        r0 = resource.getrusage(resource.RUSAGE_SELF)
        c0, w0 = _schedstat()
        t0 = time.perf_counter()
        row = ancf.studies.run_one(run.scene_dict(), run.overrides)
        wall = time.perf_counter() - t0
        c1, w1 = _schedstat()
        r1 = resource.getrusage(resource.RUSAGE_SELF)
        assert is_finished(row["status"]), row["error"]
        per.append(
            {
                "wall": wall,
                "switches": r1.ru_nvcsw - r0.ru_nvcsw,
                "sleep": wall - (c1 - c0) - (w1 - w0),
                "final_A_z": row["final_A_z"],
            }
        )
    print(json.dumps({"inline": ancf._ancf._rayon_inline(), "runs": per}))


def _latency() -> None:
    """One parallel loop (the strain energy of two bricks: rayon splits it) after 500 us of
    serial work, as in a run's step (the pool's thread has fallen asleep by then): the
    per-call times in us, as one JSON line (the --ab child)."""
    mesh = ancf.Mesh.box((1.0, 0.1, 0.1), (2, 1, 1))
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e7, 0.3, 1000.0))
    e = mesh.reference_state() + 1e-3
    times = []
    for _ in range(1000):
        until = time.perf_counter() + 500e-6
        while time.perf_counter() < until:
            pass
        t0 = time.perf_counter_ns()
        model.strain_energy(e)
        times.append((time.perf_counter_ns() - t0) / 1e3)
    print(json.dumps({"inline": ancf._ancf._rayon_inline(), "us": times[50:]}))


def _ab(rounds: int, t_end: float, n: int) -> None:
    """Interleaved rounds of the sequence with and without the inline pool."""
    results: dict[str, list] = {"inline": [], "hand-off": []}
    finals = {}
    for k in range(rounds):
        for label, flag in (("inline", "1"), ("hand-off", "0")):
            env = {**os.environ, "RAYON_NUM_THREADS": "1", "ANCF_INLINE_RAYON": flag}
            cmd = [sys.executable, __file__, "--sequence-only", "--t-end", str(t_end)]
            out = subprocess.run(
                [*cmd, "--runs", str(n)], env=env, check=True, capture_output=True, text=True
            ).stdout
            d = json.loads(out.strip().splitlines()[-1])
            assert d["inline"] == (flag == "1"), d["inline"]
            results[label].extend(d["runs"])
            finals[label] = [r["final_A_z"] for r in d["runs"]]
            med = statistics.median(r["wall"] for r in d["runs"])
            print(f"round {k} {label:8s}: median run {med:.3f} s  load {os.getloadavg()[0]:.1f}")
    assert finals["inline"] == finals["hand-off"], "the two ways gave different results"
    print("same final A_z to the bit: yes")
    for label, per in results.items():
        wall = statistics.median(r["wall"] for r in per)
        sw = statistics.median(r["switches"] for r in per)
        sleep = statistics.median(r["sleep"] for r in per)
        print(
            f"{label:8s}: median per run {wall:.3f} s, {sw:.0f} voluntary context switches, "
            f"caller asleep {sleep:.3f} s ({len(per)} runs)"
        )
    a = statistics.median(r["wall"] for r in results["hand-off"])
    b = statistics.median(r["wall"] for r in results["inline"])
    print(f"hand-off / inline per run: {a / b:.2f}")
    for label, flag in (("inline", "1"), ("hand-off", "0")):
        env = {**os.environ, "RAYON_NUM_THREADS": "1", "ANCF_INLINE_RAYON": flag}
        out = subprocess.run(
            [sys.executable, __file__, "--latency"],
            env=env,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        us = json.loads(out.strip().splitlines()[-1])["us"]
        print(
            f"{label:8s}: one parallel loop after 500 us of serial work: median "
            f"{statistics.median(us):.1f} us, mean {statistics.fmean(us):.1f} us"
        )


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--t-end", type=float, default=2.0)
    p.add_argument("--runs", type=int, default=8, choices=range(1, 9))
    p.add_argument("--ab", type=int, default=0, metavar="ROUNDS")
    p.add_argument("--sequence-only", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--latency", action="store_true", help=argparse.SUPPRESS)
    a = p.parse_args()
    if os.environ.get("RAYON_NUM_THREADS") != "1":
        raise SystemExit("run with RAYON_NUM_THREADS=1 (the sequence on one thread)")
    if a.sequence_only:
        return _sequence_only(a.t_end, a.runs)
    if a.latency:
        return _latency()
    if a.ab:
        return _ab(a.ab, a.t_end, a.runs)
    runs = _runs(a.t_end, a.runs)
    t0 = time.perf_counter()
    import distributed  # noqa: F401
    import pandas  # noqa: F401

    print(f"one-time imports (distributed, pandas): {time.perf_counter() - t0:.2f} s")
    print("calling thread is rayon's worker:", ancf._ancf._rayon_inline())
    print("load average before:", os.getloadavg())
    r0 = resource.getrusage(resource.RUSAGE_SELF)
    t0 = time.perf_counter()
    seq = ancf.studies.sequential(runs)
    t_seq = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_SELF)
    print("load average between:", os.getloadavg())
    client = ancf.studies.local_client(2)
    try:
        client.wait_for_workers(2)
        t0 = time.perf_counter()
        par = ancf.study(runs, client=client, progress=False)
        t_par = time.perf_counter() - t0
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()
    print("load average after:", os.getloadavg())
    assert seq["status"].map(is_finished).all() and par["status"].map(is_finished).all()
    assert (seq["final_A_z"].to_numpy() == par["final_A_z"].to_numpy()).all()
    for (_, s), (_, w) in zip(seq.iterrows(), par.iterrows()):
        print(
            f"  {s['name']:>5s} rho_inf {s['dynamics.rho_inf']:.1f}: "
            f"sequence {s['wall_time']:.3f} s "
            f"(run {s['run_time']:.3f}), worker {w['wall_time']:.3f} s (run {w['run_time']:.3f})"
        )
    switches = r1.ru_nvcsw - r0.ru_nvcsw
    print(
        f"sequence, 1 thread: {t_seq:.2f} s (runs {seq['wall_time'].sum():.2f} s, "
        f"{switches} voluntary context switches, {switches / len(runs):.0f} per run)"
    )
    print(
        f"LocalCluster 2 x 1 thread: {t_par:.2f} s (runs {par['wall_time'].sum():.2f} s), "
        f"workers {sorted(set(par['worker']))}"
    )
    per_seq = seq["wall_time"].median()
    per_par = par["wall_time"].median()
    print(
        f"per run (median): sequence {per_seq:.3f} s, worker {per_par:.3f} s, "
        f"ratio {per_seq / per_par:.2f}"
    )
    print(f"ratio {t_par / t_seq:.3f}")


if __name__ == "__main__":
    main()
