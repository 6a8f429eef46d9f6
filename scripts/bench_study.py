"""Wall time of a sweep of 8 runs on a local Dask cluster of 2 single-threaded workers against
the same 8 runs in sequence on one thread (this process, RAYON_NUM_THREADS=1):

    RAYON_NUM_THREADS=1 python scripts/bench_study.py [--t-end 2.0]

The runs: the soft pendulum (two bricks, curvature conditions) at dt = 1e-3 for 8 spectral
radii. Prints both wall times, their ratio and the load average before and after (the machine
may be shared)."""

from __future__ import annotations

import argparse
import os
import time

import ancf


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--t-end", type=float, default=2.0)
    a = p.parse_args()
    if os.environ.get("RAYON_NUM_THREADS") != "1":
        raise SystemExit("run with RAYON_NUM_THREADS=1 (the sequence on one thread)")
    base = ancf.scenes.load("pendulum_bricks_curvature").to_dict()
    base["output"]["vtu_every"] = 0
    rhos = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    runs = [
        ancf.Run(base, {"dynamics.t_end": a.t_end, "dynamics.dt": 1e-3, "dynamics.rho_inf": r})
        for r in rhos
    ]
    print("load average before:", os.getloadavg())
    t0 = time.perf_counter()
    seq = ancf.studies.sequential(runs)
    t_seq = time.perf_counter() - t0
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
    assert (seq["status"] == "ok").all() and (par["status"] == "ok").all()
    assert (seq["final_A_z"].to_numpy() == par["final_A_z"].to_numpy()).all()
    print(f"sequence, 1 thread: {t_seq:.2f} s (runs {seq['wall_time'].sum():.2f} s)")
    print(
        f"LocalCluster 2 x 1 thread: {t_par:.2f} s (runs {par['wall_time'].sum():.2f} s), "
        f"workers {sorted(set(par['worker']))}"
    )
    print(f"ratio {t_par / t_seq:.3f}")


if __name__ == "__main__":
    main()
