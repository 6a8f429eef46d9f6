"""Issue 20, acceptance 3: the shipped tuned liquid damper against the two-degree-of-freedom
equivalent model built from the discretization's own numbers (the water's sloshing frequency and
modal mass from a rigid-tank run; the tower mode's frequency and modal mass with the tank and
the water as a rigid mass), and the sway with the water against the sway with it frozen."""

from __future__ import annotations

import pytest

pytest.importorskip("numpy")

from ancf.figures.tuned_liquid_damper import acceptance, unavailable  # noqa: E402


@pytest.mark.skipif(unavailable() is not None, reason=str(unavailable()))
def test_tuned_liquid_damper_matches_the_two_dof_model_and_damps():
    r = acceptance()
    print(
        {k: v for k, v in r.items() if not isinstance(v, list)},
        r["model_omegas"],
        r["coupled_omegas"],
    )
    # the tuning holds: the water's frequency is within 10 % of the frozen tower's
    assert abs(r["w_f"] / r["w_t"] - 1) < 0.1, (r["w_f"], r["w_t"])
    # the sloshing mass is a fraction of the water's (Housner: about 0.5 for a 2:1 tank)
    assert 0.1 < r["m1"] / r["m_f"] < 0.9, r["m1"]
    # two frequencies either side of the tuned one, each within 2 % of the model's
    lo, hi = r["coupled_omegas"]
    assert lo < r["w_t"] < hi, (lo, r["w_t"], hi)
    for d in r["relative_differences"]:
        assert abs(d) < 0.02, r["relative_differences"]
    assert r["sway_10th_period_fluid"] < r["sway_10th_period_frozen"], r
    assert r["passed"]
