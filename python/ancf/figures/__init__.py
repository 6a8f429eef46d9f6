"""The paper's figures as scripts, one module per group: ``run(fast) -> dict`` (the headline
numbers and the series to plot; no physics here, the numbers come from scene runs) and
``plot(result, path)`` (a PNG, matplotlib: ``pip install "ancf[plot]"``).

    python -m ancf.figures [GROUP ...] [--fast] [--out DIR]   # PNG + JSON per group
    python -m ancf.figures --docs                             # the README's figures in docs/
    python -m ancf.report [--fast] --out DIR                  # all of them in one HTML page

A group whose inputs this build does not have (the sloshing scenes before the fluid work has
landed) reports why from :func:`unavailable` and is listed as not run.
"""

from __future__ import annotations

import importlib
from types import ModuleType

#: group name -> what it shows (the paper's figure numbers).
GROUPS = {
    "pendulum_jump": "Figs. 3-4: gradient jump at B, soft pendulum",
    "pendulum_tip": "Figs. 5-8: tip A X3 displacement and velocity, soft pendulum",
    "pendulum_strain": "Figs. 9-10: normal strain at B, soft pendulum",
    "work_precision": "work-precision of the integrator, soft pendulum",
    "sloshing_gradient": "Figs. 12-16: gradient at B, sloshing",
    "sloshing_surface": "Fig. 17: free surface snapshots, sloshing",
    "sloshing_mass_centre": "Figs. 18-21: mass centre X3 displacement and velocity, sloshing",
    "sloshing_penalty": "Figs. 22-23: jump at B and CPU time against the penalty k",
    "sloshing_refinement": "Figs. 24-25: jump at C and D against the number of elements",
    "sloshing_hex8": "Fig. 26: ANCF against the hex8 mesh ladder",
    "locking": "locking study: omega_1 against k, penalty vs the locking-free option",
    "bimaterial_bar": "parts: a bar of two materials in series, interface vs full tie",
    "tuned_liquid_damper": "parts: a tuned liquid damper, tower sway with the water and frozen",
    "soft_tank": "parts: water in a soft-walled tank shaken at its base, against the rigid one",
    "pendulum_water_link": "parts: the soft pendulum with a water-filled sleeve as its link",
}
#: The figures the README shows (``--docs``).
DOCS = ("pendulum_jump", "pendulum_tip", "work_precision", "sloshing_gradient")

__all__ = ["GROUPS", "DOCS", "group", "unavailable", "names"]


def names() -> list[str]:
    """Every group, in the paper's order."""
    return list(GROUPS)


def group(name: str) -> ModuleType:
    """The module of group ``name`` (``run``, ``plot``)."""
    if name not in GROUPS:
        raise KeyError(f"no figure group {name!r}; groups: {', '.join(GROUPS)}")
    return importlib.import_module(f"{__name__}.{name}")


def unavailable(name: str) -> str | None:
    """Why group ``name`` cannot run in this build (missing scenes, probe kinds, options), or
    None when it can."""
    mod = group(name)
    check = getattr(mod, "unavailable", None)
    return check() if check is not None else None
