"""Beyond the paper: a bar of two materials in series (the shipped ``bimaterial_bar`` scene, two
``[[part]]`` entries tied at X1 = 0.5). At a material interface the displacement and its
in-plane derivatives are continuous but the normal derivative jumps (the strain is ``F / (E_i
A)`` on each side), so the interface tie (positions and in-plane gradients) gives bar theory's
elongation ``F L1 / (E1 A) + F L2 / (E2 A)`` on every mesh, and the full 12-coordinate tie (one
``r_X1`` at the shared nodes) is wrong by an error that falls with refinement (it is local to the
interface elements).

Headline numbers: per tie kind and cells per part the relative error of the elongation against
bar theory. The pull is scaled to 0.01 N (strain 1e-7), so the SVK bar's own geometric
stiffening (1.5 times the strain) is 1.5e-7: the interface tie sits there, the full tie at a few
percent with one element per side (``crates/ancf-core/tests/parts.rs``: 4.0e-2 with one, 9.9e-3
with four).
"""

from __future__ import annotations

import copy

from ._common import pyplot, run_dict, save, scene_dict

TITLE = "Bimaterial bar: elongation error against bar theory, interface vs full tie"
#: the pull's traction (Pa) on the 0.1 x 0.1 m end: F = 0.01 N
TRACTION = 1.0
AREA = 0.01
#: (length, Young's modulus) of the two parts
PARTS = ((0.5, 1.0e7), (0.5, 4.0e7))
KINDS = ("interface", "full")


def exact() -> float:
    """Bar theory's elongation (m) under the scaled pull."""
    f = TRACTION * AREA
    return sum(f * length / (e * AREA) for length, e in PARTS)


def run(fast: bool = False) -> dict:
    """The elongation on ``cells`` bricks per part (1, 2, 4; ``fast``: 1, 2) for each tie kind:
    ``series`` per kind (cells, relative error) and the headline ``error_<kind>_<cells>``."""
    base = scene_dict("bimaterial_bar")
    base["loads"]["traction"][0]["traction"] = [TRACTION, 0.0, 0.0]
    cells = [1, 2] if fast else [1, 2, 4]
    out: dict = {"series": {}, "exact_elongation": exact()}
    for kind in KINDS:
        errors = []
        for n in cells:
            d = copy.deepcopy(base)
            d["tie"][0]["kind"] = kind
            for p in d["part"]:
                p["mesh"]["cells"] = [n, 1, 1]
            tip = run_dict(d)["summary"]["tip_displacement"][0]
            err = tip / exact() - 1.0
            out[f"error_{kind}_{n}"] = float(err)
            errors.append(abs(err))
        out["series"][kind] = dict(cells=cells, error=errors)
    return out


def plot(result: dict, path) -> None:
    """|relative error| of the elongation against the cells per part, one line per tie kind,
    log scale; a PNG at ``path``."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for kind, s in result["series"].items():
        ax.loglog(s["cells"], s["error"], "o-", label=f"{kind} tie")
    ax.set_xlabel("bricks per part")
    ax.set_ylabel("|elongation / bar theory - 1|")
    ax.set_title(TITLE, fontsize=9)
    ax.legend()
    save(fig, path)
