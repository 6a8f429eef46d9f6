"""Dynamics from Python: free fall, the soft pendulum with prescribed joint points."""

import numpy as np
import pytest

import ancf


def test_free_fall_is_exact():
    mesh = ancf.Mesh.box((1.0, 0.2, 0.2), (2, 1, 1))
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1.2e6, 0.3, 1500.0))
    out = model.simulate(0.05, 1e-2, gravity=(0, 0, -9.81), probes=[(1.0, 0.1, 0.1)])
    t = out["t"]
    assert out["steps"] == 5 and t.shape == (6,)
    np.testing.assert_allclose(out["probes"][:, 0, 2], 0.1 - 0.5 * 9.81 * t**2, atol=1e-10)
    np.testing.assert_allclose(out["strain"], 0.0, atol=1e-12)


def pendulum_constraints(mesh, with_curvature):
    c = ancf.Constraints(mesh)
    cz = 0.1
    for n in mesh.nodes_on_plane(0, 0.0):
        x = mesh.nodes[n]
        dz = x[2] - cz
        c.prescribe_position(0, 0, ancf.TimeFunction.harmonic(dz, 2.0), node=n)
        c.prescribe_position(0, 1, float(x[1]), node=n)
        c.prescribe_position(
            0, 2, ancf.TimeFunction.harmonic(dz, 2.0, phase=np.pi / 2, offset=cz), node=n
        )
    if with_curvature:
        c.curvature_continuity_on_interfaces()
    return c


def rigid_velocity(mesh, rate, cz):
    e0 = mesh.reference_state().reshape(-1, 4, 3).copy()
    w = np.array([0.0, rate, 0.0])
    v = np.zeros_like(e0)
    v[:, 0] = np.cross(w, e0[:, 0] - (0.0, 0.0, cz))
    v[:, 1:] = np.cross(w, e0[:, 1:])
    return v.ravel()


@pytest.mark.parametrize("with_curvature", [False, True])
def test_soft_pendulum_short_run(with_curvature):
    mesh = ancf.Mesh.box((2.0, 0.2, 0.2), (2, 1, 1))
    model = ancf.Model(mesh, ancf.NeoHookean(1.2e6, 0.3, 1500.0))
    c = pendulum_constraints(mesh, with_curvature)
    out = model.simulate(
        0.3,
        2e-3,
        constraints=c,
        initial_velocity=rigid_velocity(mesh, 2.0, 0.1),
        probes=[(1.0, 0.1, 0.1), (2.0, 0.1, 0.1)],
    )
    assert out["violation"].max() < 1e-10
    assert out["n_reduced"] == (108 if with_curvature else 132)
    # The drive turns the root face about X2 at phi = 2 t and the bar starts with that rigid
    # rotation's velocity, so the tip A follows phi: at t = 0.3 s, 0.6 rad. It lags a little: the
    # centrifugal stretch (below) moves A outwards, and the Coriolis force of that radial motion,
    # -2 omega x v, bends the soft bar backwards. The lag is at most 0.0094 rad over the run
    # (converged in dt: 2e-3, 1e-3 and 5e-4 give the same to 1e-5); bound: 0 < lag < 0.012 rad.
    t = out["t"]
    a = out["probes"][:, 1]
    lag = 2.0 * t - np.arctan2(-(a[:, 2] - 0.1), a[:, 0])
    assert t[-1] == pytest.approx(0.3)
    assert np.all(lag[1:] > 0) and np.abs(lag).max() < 0.012
    # The centrifugal load rho A omega^2 x, applied suddenly at t = 0 (the bar starts
    # unstretched), stretches the bar by up to twice its static elongation
    # rho omega^2 L^3 / (3 E) = 0.0133 m (undamped step response of the first axial mode, period
    # 0.28 s, so the first maximum falls inside the run): within 5%.
    static_stretch = 1500.0 * 2.0**2 * 2.0**3 / (3 * 1.2e6)
    stretch = np.hypot(a[:, 0], a[:, 2] - 0.1) - 2.0
    assert stretch.max() == pytest.approx(2 * static_stretch, rel=0.05)
    assert np.isfinite(out["kinetic"]).all() and out["rejected_steps"] == 0


def test_failure_keeps_partial_series():
    mesh = ancf.Mesh.box((1.0, 0.2, 0.2), (2, 1, 1))
    model = ancf.Model(mesh, ancf.NeoHookean(1.2e3, 0.3, 1500.0))
    root = mesh.nodes_on_plane(0, 0.0)
    with pytest.raises(ancf.ConvergenceError, match="time step rejected") as info:
        model.simulate(1.0, 1e-2, clamped_nodes=root, gravity=(0, 0, -9.81e6))
    partial = info.value.partial
    assert partial["t"][0] == 0.0 and np.isfinite(partial["kinetic"]).all()


def test_scene_from_file_runs_the_pendulum(tmp_path):
    from pathlib import Path

    text = (Path(__file__).parents[1] / "scenes" / "pendulum_bricks_curvature.toml").read_text()
    scene = ancf.Scene.from_toml(text.replace("t_end = 2.0", "t_end = 0.1"))
    assert scene.is_dynamic
    out = scene.run()
    assert out["t"][0] == 0.0 and out["t"][-1] == pytest.approx(0.1)
    assert np.abs(out["B_dF11"]).max() < 1e-10
    # 108 bar coordinates as with prescribed joint points, + 12 body coordinates - 5 revolute rows
    assert out["summary"]["n_reduced"] == 115 and out["summary"]["n_bodies"] == 1
    p = tmp_path / "s.toml"
    p.write_text(text.replace("carries_mesh = true", "carries_mesh = true\nspeed = 1"))
    with pytest.raises(ancf.SceneError, match=r"body\[0\]\.speed is not a field of \[body\]"):
        ancf.Scene.from_file(p)
    static = ancf.Scene.from_file(Path(__file__).parents[1] / "scenes" / "cantilever.toml").run()
    # P = 10 N, E = 1e7, nu = 0.3, 1 x 0.1 x 0.1 m: Timoshenko P L^3/(3EI) + P L/(kappa G A),
    # kappa = 10 (1 + nu)/(12 + 11 nu), 4.03e-2 m. The full clamp is stiffer (pinned axial strain
    # and Poisson contraction at the root, ~2-3% at 16 bricks) and the large deflection (4% of L)
    # shortens the lever arm: measured -3.4%, asserted in (-5%, 0).
    ux, _, uz = static["summary"]["tip_displacement"]
    p, e_mod, nu, length, side = 10.0, 1e7, 0.3, 1.0, 0.1
    kappa = 10 * (1 + nu) / (12 + 11 * nu)
    timoshenko = p * length**3 / (3 * e_mod * side**4 / 12) + p * length / (
        kappa * e_mod / (2 * (1 + nu)) * side**2
    )
    assert 0.95 < -uz / timoshenko < 1.0
    # the tip moves back by the arc-length shortening int w'^2/2 = 0.6 w^2/L of the cubic
    # deflection line (inextensible centreline; shear and extension shift it ~1%): within 5%
    assert -ux == pytest.approx(0.6 * uz**2 / length, rel=0.05)


def test_work_precision_and_figure_script():
    from pathlib import Path

    from ancf.figures import pendulum

    text = (Path(__file__).parents[1] / "scenes" / "pendulum_bricks_curvature.toml").read_text()
    scene = ancf.Scene.from_toml(text.replace("t_end = 2.0", "t_end = 0.1"))
    rows = ancf.work_precision(scene, [4e-3, 2e-3], 5e-4)
    assert [r["dt"] for r in rows] == [4e-3, 2e-3]
    assert rows[1]["error"] < rows[0]["error"] and rows[1]["steps"] == 50
    r = pendulum.run(t_end=0.1)
    assert r["max_jump_curvature"] < 1e-10 < r["max_jump_plain"]


def _pendulum_dict(t_end):
    from pathlib import Path

    import tomllib

    with open(Path(__file__).parents[1] / "scenes" / "pendulum_bricks_curvature.toml", "rb") as f:
        d = tomllib.load(f)
    d["dynamics"]["t_end"] = t_end
    d["output"]["vtu_every"] = 0
    return d


def test_scene_from_dict_equals_the_file():
    from pathlib import Path

    text = (Path(__file__).parents[1] / "scenes" / "pendulum_bricks_curvature.toml").read_text()
    a = ancf.Scene.from_toml(text.replace("t_end = 2.0", "t_end = 0.1")).run()
    scene = ancf.Scene.from_dict(_pendulum_dict(0.1))
    b = scene.run()
    c = ancf.Scene.from_dict(scene.to_dict()).run()
    for k in ("t", "A_x", "A_z", "B_dF11", "kinetic"):
        np.testing.assert_array_equal(a[k], b[k])
        np.testing.assert_array_equal(b[k], c[k])
    bad = _pendulum_dict(0.1)
    bad["body"][0]["mass"] = "heavy"
    with pytest.raises(ancf.SceneError, match=r'body\[0\]\.mass must be a number, got "heavy"'):
        ancf.Scene.from_dict(bad)
    bad = _pendulum_dict(0.1)
    bad["joint"][1]["body"] = "holdr"
    with pytest.raises(
        ancf.SceneError, match=r"joint\[1\] \(spherical holdr\)\.body: no body called"
    ):
        ancf.Scene.from_dict(bad).run()


def test_scene_built_in_python_with_a_free_body():
    """A soft bar hanging from a holder that swings freely on a revolute joint, built from Python
    dicts: the holder's centre stays on its circle, energy balances at rho_inf = 1."""
    holder = dict(name="holder", mass=2.0, inertia=[0.01, 0.01, 0.01], position=[-0.05, 0.05, 0.05])
    joints = [dict(kind="revolute", body="holder", point=[-0.05, 0.05, 0.3], axis=[0.0, 1.0, 0.0])]
    joints += [
        dict(kind="spherical", body="holder", point=[0.0, y, z])
        for y in (0.0, 0.1)
        for z in (0.0, 0.1)
    ]
    scene = ancf.Scene.from_dict(
        dict(
            mesh=dict(element="brick", size=[0.6, 0.1, 0.1], cells=[2, 1, 1]),
            material=dict(
                model="neo_hookean", young_modulus=2e5, poisson_ratio=0.3, density=1000.0
            ),
            loads=dict(gravity=[0.0, 0.0, -9.81]),
            body=[holder],
            joint=joints,
            dynamics=dict(t_end=0.3, dt=2e-3, rho_inf=1.0),
            probe=[
                dict(name="C", kind="body", body="holder"),
                dict(name="A", kind="position", point=[0.6, 0.05, 0.05]),
            ],
        )
    )
    out = scene.run()
    r = np.hypot(out["C_x"] + 0.05, out["C_z"] - 0.3)
    np.testing.assert_allclose(r, 0.25, atol=1e-9)
    balance = out["kinetic"] + out["strain_energy"] - out["external_work"]
    assert np.abs(balance).max() < 2e-3 * np.abs(out["external_work"]).max()
    assert out["external_work"][-1] > 0.1 and out["summary"]["n_bodies"] == 1


def test_kelvin_voigt_damping_from_python():
    """A damped bar released from a sag: the vibration dies out, kinetic + strain + dissipated
    stays at the initial energy (gravity's work included), and bad damping names the field."""
    mat = ancf.SaintVenantKirchhoff(1e6, 0.3, 1000.0, damping=5e-3)
    assert mat.damping == 5e-3
    with pytest.raises(ancf.MaterialError, match="damping"):
        ancf.NeoHookean(1e6, 0.3, 1000.0, damping=-1.0)
    mesh = ancf.Mesh.box((1.0, 0.1, 0.1), (4, 1, 1))
    model = ancf.Model(mesh, mat)
    out = model.simulate(
        0.5, 2e-3, clamped_nodes=mesh.nodes_on_plane(0, 0.0), gravity=(0, 0, -9.81)
    )
    d = out["dissipated"]
    assert d[0] == 0.0 and np.all(np.diff(d) >= -1e-12) and d[-1] > 0
    balance = out["kinetic"] + out["strain"] + d - out["external_work"]
    assert np.abs(balance).max() < 1e-2 * out["external_work"].max()
    undamped = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e6, 0.3, 1000.0)).simulate(
        0.5, 2e-3, clamped_nodes=mesh.nodes_on_plane(0, 0.0), gravity=(0, 0, -9.81)
    )
    assert np.all(undamped["dissipated"] == 0.0)
    assert out["kinetic"][-50:].max() < undamped["kinetic"][-50:].max()


def test_work_precision_over_meshes():
    """The mesh ladder: at the same step the coarser meshes are further from the finest."""
    scene = ancf.Scene.from_dict(
        dict(
            mesh=dict(element="brick", size=[1.0, 0.2, 0.2], cells=[2, 1, 1]),
            material=dict(
                model="saint_venant_kirchhoff",
                young_modulus=1.2e6,
                poisson_ratio=0.3,
                density=1500.0,
            ),
            clamp=[dict(axis=0, value=0.0)],
            loads=dict(gravity=[0.0, 0.0, -9.81]),
            dynamics=dict(t_end=0.1, dt=1e-3),
            probe=[dict(name="tip", kind="position", point=[1.0, 0.1, 0.1])],
        )
    )
    rows = ancf.work_precision(scene, [2e-3], 1e-3, meshes=[(1, 1, 1), (2, 1, 1), (4, 1, 1)])
    assert [r["cells"] for r in rows] == [(1, 1, 1), (2, 1, 1), (4, 1, 1)]
    err = [r["error"] for r in rows]
    assert err[0] > err[1] > err[2]


def test_work_precision_meshes_with_a_gradient_jump_probe():
    """Issue 11: the README pendulum's gradient-jump probe names elements [0, 1] of the 2-brick
    mesh; on a 4-brick ladder rung the jump at B must be found from its point (B = (1, 0.1, 0.1)
    lies on the interface of elements 1 and 2 there), not fail with "not inside element 0"."""
    d = ancf.scenes.load("pendulum_bricks_plain").to_dict()
    d["dynamics"]["t_end"] = 0.02
    assert any(p["kind"] == "gradient_jump" and p.get("elements") for p in d["probe"])
    rows = ancf.work_precision(ancf.Scene.from_dict(d), [4e-3], 1e-3, meshes=[(2, 1, 1), (4, 1, 1)])
    assert [r["cells"] for r in rows] == [(2, 1, 1), (4, 1, 1)]
    # the reference is the 4-brick mesh at dt 1e-3: its own rung at dt 4e-3 is closer to it
    assert rows[1]["error"] < rows[0]["error"]
    assert all(np.isfinite(r["error"]) for r in rows)


def test_scene_on_cells_is_the_ladders_one_rule():
    """Issue 19: the mesh ladders of `ancf sweep`, `ancf scan --cells`, `work_precision` and the
    Dask sweep share `Scene.on_cells`: on another mesh the gradient jumps lose their element
    indices (found from the point), on the same mesh the scene is unchanged."""
    scene = ancf.scenes.load("pendulum_bricks_plain")
    d = scene.to_dict()
    jumps = [p for p in d["probe"] if p["kind"] == "gradient_jump"]
    assert jumps and all(p.get("elements") for p in jumps)
    same = scene.on_cells(d["mesh"]["cells"]).to_dict()
    assert same == d
    other = scene.on_cells([4, 1, 1]).to_dict()
    assert other["mesh"]["cells"] == [4, 1, 1]
    assert all(p.get("elements") is None for p in other["probe"])
    assert [p["name"] for p in other["probe"]] == [p["name"] for p in d["probe"]]
    with pytest.raises(ValueError, match=r"cells\[1\]"):
        scene.on_cells([4, 0, 1])


def test_linear_solver_choice_gives_the_same_motion():
    """The Krylov path (preconditioned CG) reaches the direct solver's states to the Newton
    tolerance (1e-10 relative): a clamped soft block sagging under gravity."""
    mesh = ancf.Mesh.box((1.0, 0.2, 0.2), (4, 1, 1))
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1.2e6, 0.3, 1500.0))
    clamped = mesh.nodes_on_plane(0, 0.0)
    runs = {
        s: model.simulate(0.02, 2e-3, clamped_nodes=clamped, gravity=(0, 0, -9.81), linear_solver=s)
        for s in ("direct", "iterative")
    }
    assert runs["direct"]["summary"]["linear_solver"] == "direct"
    assert runs["iterative"]["summary"]["linear_solver"] == "iterative"
    assert runs["direct"]["summary"]["linear_iterations"] == 0
    assert runs["iterative"]["summary"]["linear_iterations"] > 0
    sag = mesh.reference_state()[-12 + 2] - runs["direct"]["state"][-12 + 2]
    assert sag > 1e-4  # the far top corner has moved down (the run did something)
    np.testing.assert_allclose(runs["iterative"]["state"], runs["direct"]["state"], atol=1e-9)
    with pytest.raises(ancf.AncfError, match="linear_solver"):
        model.simulate(0.01, 1e-3, clamped_nodes=clamped, linear_solver="cholesky")
