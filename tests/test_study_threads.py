"""Issue 22 point 5, the in-process study slowdown: with one rayon thread (``RAYON_NUM_THREADS=1``,
what a study's sequence and its workers use) a run executes rayon's parallel loops on the
calling thread itself instead of handing each loop to the global pool's one thread and
sleeping until it is done (a futex wake-up and wait per loop, several per Newton iteration).

No timed assertion: the hand-off shows as voluntary context switches (the caller blocking on
the pool), which the inline runs do not make; ``ANCF_INLINE_RAYON=0`` keeps the hand-off, the
reference. Both give the same numbers to the bit. Each check runs in a fresh process (the
thread count is fixed at the first parallel call); about 4 s in all.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

_CHILD = r"""
import json, resource, sys, threading
import ancf, numpy as np

base = ancf.scenes.load("pendulum_bricks_curvature").to_dict()
base["output"]["vtu_every"] = 0
base["dynamics"].update(t_end=0.1, dt=1e-3)

def run(where):
    r0 = resource.getrusage(resource.RUSAGE_SELF)
    out = ancf.Scene.from_dict(base).run()
    r1 = resource.getrusage(resource.RUSAGE_SELF)
    where.update(
        switches=r1.ru_nvcsw - r0.ru_nvcsw,
        inline=ancf._ancf._rayon_inline(),
        steps=int(out["summary"]["steps"]),
        state=out["state"].tolist(),
        status=str(out["status"]),
    )

main, other = {}, {}
run(main)  # the main thread (the sequence's)
t = threading.Thread(target=run, args=(other,))  # another thread (a Dask worker's task)
t.start(); t.join()
print(json.dumps({"main": main, "thread": other}))
"""


def _child(inline: bool) -> dict:
    env = {**os.environ, "RAYON_NUM_THREADS": "1", "ANCF_INLINE_RAYON": "1" if inline else "0"}
    out = subprocess.run(
        [sys.executable, "-c", _CHILD], env=env, check=True, capture_output=True, text=True
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def test_one_rayon_thread_runs_the_loops_on_the_calling_thread():
    """On the main thread and on another thread: inline (``_rayon_inline()``), with next to no
    voluntary context switches over 100 steps, where the hand-off makes one or more per step;
    the same final state to the bit."""
    inline, handed = _child(True), _child(False)
    for where in ("main", "thread"):
        a, b = inline[where], handed[where]
        assert a["status"] == b["status"] == "finished"
        assert a["steps"] == b["steps"] == 100
        assert a["inline"] and not b["inline"], where
        assert a["state"] == b["state"], where  # bitwise: the same loops, in the same order
        # the hand-off blocks the caller at least once per step (measured: 1.5-3 per step);
        # inline nothing waits on another thread (measured: 0-2 in all)
        assert b["switches"] >= b["steps"], (where, b["switches"])
        assert a["switches"] <= b["switches"] // 10, (where, a["switches"], b["switches"])
