"""The figure groups in fast mode: their headline numbers against physics and the paper's
qualitative claims (never against snapshots of their own output), and every PNG written."""

from __future__ import annotations

import numpy as np
import pytest

from ancf import figures
from ancf.figures import pendulum_jump, pendulum_strain, pendulum_tip, work_precision


def test_pendulum_jump_at_b():
    r = pendulum_jump.run(fast=True)
    # bricks: with the 24 curvature rows the r_X1 field is continuous across the interface, so
    # the jump at B is round-off of O(1) gradients: a few ulp, 1e-13 in the paper; 1e-12 bound
    assert r["max_jump_x1_bricks_curvature"] < 1e-12
    # without them the jump is visible (2.6e-3 here, the paper's Fig. 3 shows 1e-3 .. 1e-2)
    assert r["max_jump_x1_bricks_plain"] > 1e-4
    # tets: smaller with than without (the paper: 1e-11 with); here round-off as well
    assert r["max_jump_tets_curvature"] < 1e-3 * r["max_jump_tets_plain"]
    assert r["max_jump_tets_curvature"] < 1e-10
    assert r["max_jump_tets_plain"] > 1e-5


def test_pendulum_tip_follows_the_driven_rotation():
    r = pendulum_tip.run(fast=True)
    for mesh, a in (("bricks", 2.0), ("tets", 1.0)):
        for variant in ("plain", "curvature"):
            key = f"{mesh}_{variant}"
            # the holder turns at 2 rad/s: in 1 s the rigid tip passes X3 = 0.1 - a (phi = pi/2
            # at t = 0.785 s); the soft bar lags and stretches by a few % of a (centrifugal
            # strain rho Omega^2 a^2 / (2 E) ~ 1%, plus the bending lag of the impulsive start)
            assert r[f"min_u3_{key}"] == pytest.approx(-a, rel=0.03)
            assert r[f"max_rigid_deviation_{key}"] < 0.05
            # the tip starts with the rigid velocity Omega a (carries_mesh), and |v3| stays there
            assert r[f"max_abs_v3_{key}"] == pytest.approx(2.0 * a, rel=0.03)
    # the paper (Figs. 5-8): the conditions change the tets' motion more than the bricks'
    assert r["max_u3_difference_tets"] > r["max_u3_difference_bricks"]


def test_pendulum_strain_about_the_centrifugal_stretch():
    r = pendulum_strain.run(fast=True)
    for mesh in ("bricks", "tets"):
        est = r[f"centrifugal_E11_{mesh}"]
        for variant in ("plain", "curvature"):
            # E11 oscillates about sigma / E = rho Omega^2 (a^2 - X1^2) / (2 E) (the impulsive
            # start excites the axial mode; Green strain and Poisson contraction shift the mean
            # by a few %): the time mean within 25%, the peak under 2.5x the estimate
            assert r[f"mean_E11_{mesh}_{variant}"] == pytest.approx(est, rel=0.25)
            assert 0.0 < r[f"max_E11_{mesh}_{variant}"] < 2.5 * est


def test_work_precision_is_second_order():
    r = work_precision.run(fast=True)
    # generalized-alpha is second order for every rho_inf: slope of log error vs log h ~ 2
    # (the reference at h/8 of the finest step costs < 2% of the finest error at order 2)
    for rho in (0.8, 1.0):
        assert 1.7 < r[f"order_rho_{rho}"] < 2.4
    for rho in (0.8, 1.0):
        errs = [t["error"] for t in r["table"] if t["rho_inf"] == rho]
        assert all(b < a for a, b in zip(errs, errs[1:]))  # smaller step, smaller error
        steps = [t["steps"] for t in r["table"] if t["rho_inf"] == rho]
        assert steps == [63, 125, 250]  # ceil(0.25 / h)


def test_every_available_group_plots(tmp_path):
    pytest.importorskip("matplotlib")
    from ancf.figures.__main__ import main

    assert main(["--fast", "--out", str(tmp_path)]) == 0
    for name in figures.names():
        png = tmp_path / f"{name}.png"
        if figures.unavailable(name) is None:
            assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        else:
            assert not png.exists()


def test_sloshing_groups_report_why_they_cannot_run():
    from ancf import scenes

    have = "sloshing_bricks_plain" in scenes.names()
    # these need only the four sloshing scenes; hex8 and locking also the hex8 element and the
    # locking-free option
    scene_only = {
        "sloshing_gradient",
        "sloshing_mass_centre",
        "sloshing_penalty",
        "sloshing_refinement",
        "sloshing_surface",
    }
    for name in figures.names():
        why = figures.unavailable(name)
        if not (name.startswith("sloshing") or name == "locking"):
            assert why is None, (name, why)
        elif not have:
            assert "sloshing" in why, (name, why)
        elif name in scene_only:
            assert why is None, (name, why)
        else:
            assert why is None or ("hex8" in why or "incompressibility" in why), (name, why)


@pytest.mark.skipif(
    "sloshing_bricks_plain" not in __import__("ancf").scenes.names(),
    reason="the sloshing scenes come with the fluid work (issue 10)",
)
def test_sloshing_gradient_claims():
    from ancf.figures import sloshing_gradient

    r = sloshing_gradient.run(fast=True)
    # the paper (Figs. 12-16): bricks continuous with the conditions, tets' jump smaller
    assert r["max_jump_x1_bricks_curvature"] < 1e-10 < r["max_jump_x1_bricks_plain"]
    assert r["max_jump_tets_curvature"] < r["max_jump_tets_plain"]


@pytest.mark.skipif(
    "sloshing_bricks_plain" not in __import__("ancf").scenes.names(),
    reason="the sloshing scenes come with the fluid work (issue 10)",
)
def test_sloshing_penalty_and_refinement_claims():
    from ancf.figures import sloshing_penalty, sloshing_refinement

    r = sloshing_penalty.run(fast=True)
    for mesh in ("bricks", "tets"):
        jumps = [t["max_jump_x1"] for t in r["table"] if t["mesh"] == mesh]
        assert all(np.isfinite(jumps)) and jumps[-1] < jumps[0]  # the jump decreases with k
    r = sloshing_refinement.run(fast=True)
    bricks = [t["max_jump_x1"] for t in r["table"] if t["mesh"] == "bricks" and t["status"] == "ok"]
    assert len(bricks) >= 2 and bricks[-1] < bricks[0]  # decreasing with elements
    # Fig. 25 at the scenes' D = (0.25, 0.25, 0) (the paper's (0.75, 0.25, 0) is inside a boundary
    # face of the five-tet block): every tet mesh has the interface there, and the jump is finite
    # and nonzero without the curvature conditions
    tets = [t for t in r["table"] if t["mesh"] == "tets"]
    assert all(t["status"] == "ok" for t in tets), tets
    assert r["points"]["D"] == [0.25, 0.25, 0.0]
    assert all(0.0 < t["max_jump_x1"] < 1.0 for t in tets), tets


def test_sloshing_hex8_converges_towards_ancf():
    from ancf.figures import sloshing_hex8

    why = sloshing_hex8.unavailable()
    if why:
        pytest.skip(why)
    r = sloshing_hex8.run(fast=True)
    hex8 = [t for t in r["table"] if t["mesh"].startswith("hex8")]
    assert all(t["status"] == "ok" for t in r["table"]), r["table"]
    # the paper (Fig. 26): the conventional brick needs far more elements; refining it moves its
    # surface history towards the ANCF one (relative difference of the histories)
    diffs = [t["max_difference_to_ancf"] for t in hex8]
    assert diffs[-1] < diffs[0]
    assert hex8[-1]["dof"] > hex8[0]["dof"]


def _locking():
    from ancf.figures import locking

    why = locking.unavailable()
    if why:
        pytest.skip(why)
    return locking


def test_locking_study_fast_mode():
    """The locking figure's fast mode (2^3 bricks, k = 1e6 and 1e8): the free first sloshing mode
    against potential flow, omega_1 = sqrt(g pi tanh(pi)) = 5.5411 rad/s, with the set-up of
    crates/ancf-core/tests/sloshing.rs through ancf.Model. The core measures -0.20% (penalty,
    1e6) and +0.33% (mixed, 1e8) on 2^3 (mixed.md); this gives -0.203% / +0.325%. Bound 1%: the
    2^3 discretization error plus the integrator's ~3e-4 (omega dt = 0.055), with room; 3^3
    would not do (+2.3..2.6% for both forms, the odd cell count), and the old push + zero-crossing
    signal gave +122%. The fit must be one sine (rms residual < 5%; measured 2.1%). At k = 1e6
    the mixed form is the penalty (k_s is capped at k); at 1e8 the penalty locks and is further
    off than the mixed form (+0.84% vs +0.33%)."""
    locking = _locking()
    r = locking.run(fast=True)
    assert r["cells"] == 2
    assert all(t["status"] == "ok" for t in r["table"]), r["table"]
    rows = {(t["option"], t["k"]): t for t in r["table"]}
    for key in [("penalty", 1e6), ("mixed", 1e8)]:
        assert abs(rows[key]["relative_error"]) < 0.01, rows[key]
        assert rows[key]["fit_rms"] < 0.05, rows[key]
    assert rows[("mixed", 1e6)]["omega_1"] == pytest.approx(rows[("penalty", 1e6)]["omega_1"])
    assert abs(rows[("mixed", 1e8)]["relative_error"]) < abs(
        rows[("penalty", 1e8)]["relative_error"]
    )


def test_locking_study_on_four_cubed_bricks():
    """The full mode's mesh (4^3 bricks), the acceptance of crates/ancf-core/tests/sloshing.rs:
    penalty k = 1e6 and mixed k = 1e8 within 1% of 5.5411 rad/s (the core measures +0.496% and
    +0.484%; this gives the same). Only these two runs (~6 s), not the full sweep of k."""
    locking = _locking()
    for k, option in [(1e6, "penalty"), (1e8, "mixed")]:
        t = locking.omega_1(4, k, option)
        assert t["status"] == "ok", t
        assert abs(t["relative_error"]) < 0.01, t
        assert t["fit_rms"] < 0.05, t
