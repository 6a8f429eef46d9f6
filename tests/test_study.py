"""Studies on Dask: a 4-run study on a 2-worker local cluster equals the same runs in sequence,
a broken run is a failed row, and a study against a separately started ``dask scheduler`` +
2 ``dask worker`` processes on loopback works the same."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

import ancf

pytest.importorskip("distributed")
pytest.importorskip("pandas")

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::ResourceWarning")


def _runs():
    base = ancf.scenes.load("pendulum_bricks_curvature").to_dict()
    base["output"]["vtu_every"] = 0
    runs = [
        ancf.Run(base, {"dynamics.t_end": 0.1, "dynamics.dt": dt}, name=f"dt={dt}")
        for dt in (4e-3, 2e-3)
    ]
    runs.append(ancf.Run("pendulum_tets_plain", {"dynamics.t_end": 0.1, "output.vtu_every": 0}))
    # a deliberately broken run: a negative Young's modulus is a SceneError naming the field
    runs.append(ancf.Run(base, {"material.young_modulus": -1.0}, name="broken"))
    return runs


def _check(table, seq):
    assert list(table["name"]) == ["dt=0.004", "dt=0.002", "run2", "broken"]
    assert list(table["status"]) == ["ok", "ok", "ok", "failed"]
    assert "young_modulus" in table["error"][3] and table["error"][0] == ""
    probes = [c for c in table.columns if c.startswith("final_")]
    assert "final_A_z" in probes
    ok = table["status"] == "ok"
    # the runs are deterministic (bitwise for any thread count): the same numbers as in sequence
    np.testing.assert_array_equal(
        table.loc[ok, probes].to_numpy(float), seq.loc[ok, probes].to_numpy(float)
    )
    assert list(table["steps"][:3]) == list(seq["steps"][:3]) == [25, 50, 50]
    assert (table["wall_time"] > 0).all()


def test_study_on_a_local_cluster_equals_the_sequence(tmp_path):
    from distributed import Client, LocalCluster

    seq = ancf.studies.sequential(_runs())
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, dashboard_address=None, processes=True
        ) as cluster,
        Client(cluster) as client,
    ):
        table = ancf.study(_runs(), client=client, csv=tmp_path / "study.csv", progress=False)
    _check(table, seq)
    assert table["worker"][0].startswith("tcp://")
    import pandas as pd

    back = pd.read_csv(tmp_path / "study.csv")
    assert list(back["status"]) == list(table["status"])


def test_overrides():
    d = {"a": {"b": 1, "c": [1, 2]}, "p": [{"x": 1}]}
    out = ancf.studies.apply_overrides(d, {"a.b": 2, "a.c.1": 5, "p.0.x": 3, "n.m": 4})
    assert out == {"a": {"b": 2, "c": [1, 5]}, "p": [{"x": 3}], "n": {"m": 4}}
    assert d["a"]["b"] == 1  # the input is not touched
    with pytest.raises(KeyError, match="index 7 out of range"):
        ancf.studies.apply_overrides(d, {"a.c.7": 0})


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_study_on_a_separately_started_scheduler(tmp_path):
    dask = shutil.which("dask", path=os.path.dirname(sys.executable)) or shutil.which("dask")
    if dask is None:
        pytest.skip("the dask command (dask[distributed]) is not installed")
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    log = open(tmp_path / "dask.log", "w")
    procs = [
        subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
            stdout=log,
            stderr=log,
            env=env,
        )
    ]
    try:
        for _ in range(2):
            procs.append(
                subprocess.Popen(
                    [
                        dask,
                        "worker",
                        addr,
                        "--nthreads",
                        "1",
                        "--no-dashboard",
                        "--host",
                        "127.0.0.1",
                    ],
                    stdout=log,
                    stderr=log,
                    env=env,
                )
            )
        from distributed import Client

        with Client(addr, timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            table = ancf.study(_runs(), client=client, progress=False)
            workers = set(client.scheduler_info()["workers"])
        _check(table, ancf.studies.sequential(_runs()))
        assert set(table["worker"][table["status"] == "ok"]) <= workers
        # the scheduler= form connects by address and leaves the cluster running
        again = ancf.study(_runs()[:1], scheduler=addr, progress=False)
        assert list(again["status"]) == ["ok"]
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in reversed(procs):
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        log.close()


def test_dask_sweep_cli(tmp_path):
    from ancf.__main__ import main

    scene = ancf.scenes.path("pendulum_bricks_curvature")
    t0 = time.perf_counter()
    code = main(
        [
            "sweep",
            str(scene),
            "--t-end",
            "0.1",
            "--dt",
            "4e-3,2e-3",
            "--reference-dt",
            "1e-3",
            "--scheduler",
            "local",
            "--workers",
            "2",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 0, time.perf_counter() - t0
    lines = (tmp_path / "work_precision.csv").read_text().splitlines()
    assert lines[0] == "cells,rho_inf,dt,steps,newton_iterations,wall_time_s,error"
    errs = [float(line.split(",")[-1]) for line in lines[1:]]
    assert len(errs) == 2 and errs[1] < errs[0]
