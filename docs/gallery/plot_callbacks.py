"""
Callbacks and Ctrl-C
====================

A run calls ``callback(step)`` after every step; returning True stops it (status
``"stopped"``). Ctrl-C (SIGINT) during ``simulate``, ``Scene.run`` or ``solve_static`` raises
``ancf.RunInterrupted`` within a second, and ``exc.partial`` holds the result up to the last
step. Here a timer thread plays the user pressing Ctrl-C.
"""

import os
import signal
import threading

import matplotlib.pyplot as plt

import ancf

mesh = ancf.Mesh.box((1.0, 0.1, 0.1), (4, 1, 1))
model = ancf.Model(mesh, ancf.NeoHookean(1e6, 0.3, 1000.0))
root = mesh.nodes_on_plane(0, 0.0)

# %%
# A callback that watches the tip and stops the run when it has fallen 5 cm.
seen = []


def watch(step):
    seen.append((step["t"], step["kinetic"]))
    return step["t"] > 0.02 and step["kinetic"] > 0.5


out = model.simulate(2.0, 1e-3, clamped_nodes=root, gravity=(0, 0, -9.81), callback=watch)
print(out["status"], "at t =", out["t"][-1], "after", len(seen), "callbacks")
assert out["status"] == "stopped"

# %%
# Ctrl-C: a long run (100 s of simulated time) interrupted after half a second of wall time.
# (An interactive Python has this handler; a background job may have started with SIGINT ignored.)
signal.signal(signal.SIGINT, signal.default_int_handler)
timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
timer.start()
try:
    model.simulate(100.0, 1e-3, clamped_nodes=root, gravity=(0, 0, -9.81))
    raise AssertionError("not interrupted")
except ancf.RunInterrupted as exc:
    partial = exc.partial
    print("interrupted at t =", partial["t"][-1], "status", partial["status"])
finally:
    timer.cancel()

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(*zip(*seen), label="callback run (stopped)")
ax.plot(partial["t"], partial["kinetic"], "--", label="interrupted run (partial)")
ax.set(xlabel="t (s)", ylabel="kinetic energy (J)")
ax.legend()
fig.tight_layout()
