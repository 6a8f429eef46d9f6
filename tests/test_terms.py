"""Element technology defaults in one place (issue 19 points 1-2): ``ancf.Model(hex8_mesh,
ancf.NewtonianFluid(...))`` gets the scene's hex8 fluid defaults (``mixed_constant``,
stabilization 0, hourglass modulus 0.2 rho |g| h) from the same core function
(``ancf_core::terms::TermChoices::with_defaults``), so it no longer locks."""

import numpy as np

import ancf

RHO, MU, K, G = 1000.0, 1e-3, 1e6, 9.81


def _scene(penalty: bool = False) -> ancf.Scene:
    inc = 'incompressibility = "penalty"\n' if penalty else ""
    return ancf.Scene.from_toml(
        '[mesh]\nelement = "hex8"\nsize = [1.0, 1.0, 1.0]\ncells = [2, 2, 2]\n'
        f'[material]\nmodel = "newtonian_fluid"\ndensity = {RHO}\nviscosity = {MU}\n'
        f"bulk_modulus = {K}\n{inc}"
        "[[clamp]]\naxis = 2\nvalue = 0.0\n"
        f"[loads]\ngravity = [0.0, 0.0, {-G}]\n"
        "[dynamics]\nt_end = 0.02\ndt = 0.01\nrho_inf = 0.8\noutput_every = 1\n"
        "tolerance = 1e-9\nmax_iterations = 25\n"
    )


def _mesh() -> ancf.Mesh:
    return ancf.Mesh.box((1.0, 1.0, 1.0), (2, 2, 2), element="hex8")


def _simulate(model: ancf.Model, mesh: ancf.Mesh) -> np.ndarray:
    r = model.simulate(
        0.02,
        0.01,
        clamped_nodes=mesh.nodes_on_plane(2, 0.0),
        gravity=(0.0, 0.0, -G),
        rho_inf=0.8,
        tolerance=1e-9,
        max_iterations=25,
        states_every=1,
    )
    return np.asarray(r["states"])[-1]


def test_hex8_fluid_model_takes_the_scene_defaults():
    mesh = _mesh()
    fluid = ancf.NewtonianFluid(RHO, MU, K)
    # the fluid alone reads as the penalty; on a hex8 mesh the model fills the defaults
    assert fluid.incompressibility == "penalty" and fluid.hourglass_modulus == 0.0
    model = ancf.Model(mesh, fluid, gravity=(0.0, 0.0, -G))
    explicit = ancf.Model(
        mesh,
        ancf.NewtonianFluid(
            RHO,
            MU,
            K,
            incompressibility="mixed_constant",
            pressure_stabilization=0.0,
            hourglass_modulus=0.2 * RHO * G * 1.0,
        ),
    )
    penalty = ancf.Model(mesh, ancf.NewtonianFluid(RHO, MU, K, incompressibility="penalty"))
    e = np.asarray(mesh.reference_state(), dtype=float).copy()
    rng = np.random.default_rng(5)
    e += 1e-3 * rng.uniform(-1.0, 1.0, e.shape)
    f = model.internal_forces(e)
    np.testing.assert_array_equal(f, explicit.internal_forces(e))
    # and it is not the (locking) penalty the fluid alone would be
    assert np.abs(f - penalty.internal_forces(e)).max() > 1e-2 * np.abs(f).max()


def test_hex8_fluid_model_runs_as_the_scene():
    mesh = _mesh()
    ours = _simulate(ancf.Model(mesh, ancf.NewtonianFluid(RHO, MU, K), gravity=(0, 0, -G)), mesh)
    scene = np.asarray(_scene().run(states=True)["states"])[-1][: mesh.n_dofs]
    # the same run (scene::problem::Problem) filled by both front ends: bit for bit
    np.testing.assert_array_equal(ours, scene)
    # the scene's explicit penalty (the locking brick) is a different run: the test can fail
    locked = np.asarray(_scene(penalty=True).run(states=True)["states"])[-1][: mesh.n_dofs]
    assert np.abs(locked - scene).max() > 1e-9
