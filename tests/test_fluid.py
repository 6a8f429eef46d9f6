"""ancf.NewtonianFluid from Python: parameters checked by name, the stress of a shear rate and
of a rigid spin against closed forms, every material's ``second_pk`` taking the rate, and a
fluid model that assembles and runs (its viscous power vanishes under rigid motion)."""

import numpy as np
import pytest

import ancf

MU, K, LV = 0.7, 2.0e3, 0.3


@pytest.fixture
def fluid():
    return ancf.NewtonianFluid(1000.0, MU, K, bulk_viscosity=LV)


@pytest.mark.parametrize(
    "args, name",
    [
        ((0.0, 1e-3, 1e6), "density"),
        ((1000.0, -1.0, 1e6), "viscosity"),
        ((1000.0, 1e-3, 0.0), "bulk_modulus"),
        ((1000.0, 1e-3, 1e6, float("nan")), "bulk_viscosity"),
    ],
)
def test_parameters_are_checked_by_name(args, name):
    with pytest.raises(ancf.MaterialError, match=name):
        ancf.NewtonianFluid(*args)


def test_stress_of_a_shear_rate_and_of_a_spin(fluid):
    # F = diag(1.1, 0.95, 1), J = 1.045: p = -k (J - 1); a shear rate F_dot = G F with
    # G = gamma sym(e1 e2) gives D = G, sigma = -p I + 2 mu G (exact, up to round-off of F^-1)
    F = np.diag([1.1, 0.95, 1.0])
    J = np.linalg.det(F)
    p = -K * (J - 1.0)
    assert fluid.pressure(F) == pytest.approx(p, rel=1e-14)
    assert fluid.energy_density(F) == pytest.approx(0.5 * K * (J - 1.0) ** 2, rel=1e-14)
    S0 = fluid.second_pk(F)
    np.testing.assert_allclose(S0, -p * J * np.linalg.inv(F.T @ F), rtol=1e-13, atol=1e-12)
    gamma = 2.0
    G = np.zeros((3, 3))
    G[0, 1] = G[1, 0] = 0.5 * gamma
    S = fluid.second_pk(F, F_dot=G @ F)
    sigma = F @ S @ F.T / J
    np.testing.assert_allclose(sigma, -p * np.eye(3) + 2.0 * MU * G, atol=1e-10)
    # a rigid spin W F carries no viscous stress
    W = np.array([[0.0, -0.3, 0.2], [0.3, 0.0, -0.1], [-0.2, 0.1, 0.0]])
    np.testing.assert_allclose(fluid.second_pk(F, W @ F), S0, atol=1e-10)
    with pytest.raises(ancf.InputError, match="F_dot"):
        fluid.second_pk(F, np.zeros(3))


def test_solids_take_the_rate():
    svk = ancf.SaintVenantKirchhoff(1e6, 0.3, 1000.0, damping=0.01)
    F = np.diag([1.01, 1.0, 1.0])
    Fd = np.diag([0.5, 0.0, 0.0])
    # Kelvin-Voigt: S(F, F_dot) - S(F, 0) = alpha (lambda tr E' I + 2 mu E'), E' = sym(F^T F_dot)
    lam = 1e6 * 0.3 / (1.3 * 0.4)
    mu = 1e6 / 2.6
    Ed = 0.5 * (F.T @ Fd + Fd.T @ F)
    expect = 0.01 * (lam * np.trace(Ed) * np.eye(3) + 2.0 * mu * Ed)
    np.testing.assert_allclose(svk.second_pk(F, Fd) - svk.second_pk(F), expect, rtol=1e-12)
    nh = ancf.NeoHookean(1e6, 0.3, 1000.0)
    np.testing.assert_array_equal(nh.second_pk(F, Fd), nh.second_pk(F))
    assert svk.young_modulus == 1e6 and nh.poisson_ratio == 0.3


def test_fluid_model_runs(fluid):
    mesh = ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1))
    model = ancf.Model(mesh, ancf.NewtonianFluid(1000.0, 1.0, 1e5))
    assert model.n_dofs == 96
    e = np.array(mesh.reference_state())
    # no stress at rest in the reference state (round-off of det F: eps k)
    assert np.abs(model.internal_forces(e)).max() < 1e-14 * 1e5 * 100
    K = model.tangent_stiffness(e)
    assert K.shape == (96, 96)
    bottom = mesh.nodes_on_plane(2, 0.0)
    out = model.simulate(0.02, 0.01, clamped_nodes=bottom, gravity=(0.0, 0.0, -9.81))
    assert np.all(np.isfinite(out["kinetic"])) and out["steps"] == 2
    assert np.all(np.asarray(out["dissipated"]) >= 0.0)


def test_mixed_incompressibility_keyword():
    f = ancf.NewtonianFluid(1000.0, 1e-3, 1e8, incompressibility="mixed")
    assert f.incompressibility == "mixed" and f.pressure_stabilization == 1e6
    assert ancf.NewtonianFluid(1000.0, 1e-3, 1e8).incompressibility == "penalty"
    g = ancf.NewtonianFluid(
        1000.0, 1e-3, 1e8, incompressibility="mixed_constant", pressure_stabilization=2e5
    )
    assert g.incompressibility == "mixed_constant" and g.pressure_stabilization == 2e5
    with pytest.raises(ancf.AncfError, match="incompressibility"):
        ancf.NewtonianFluid(1000.0, 1e-3, 1e8, incompressibility="bbar")
    with pytest.raises(ancf.AncfError, match="pressure_stabilization"):
        ancf.NewtonianFluid(1000.0, 1e-3, 1e8, incompressibility="mixed", pressure_stabilization=-1)
    # a homogeneous dilatation: the projection is exact, the mixed forces equal the penalty's
    mesh = ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1))
    e = np.array(mesh.reference_state()) * 1.01
    fm = ancf.Model(mesh, ancf.NewtonianFluid(1000.0, 0.0, 1e6, incompressibility="mixed"))
    fp = ancf.Model(mesh, ancf.NewtonianFluid(1000.0, 0.0, 1e6))
    np.testing.assert_allclose(fm.internal_forces(e), fp.internal_forces(e), rtol=1e-10, atol=1e-6)


def test_hourglass_modulus_keyword():
    # the hex8 fluid's hourglass control (crates/ancf-core/src/hourglass.rs): 0 = none
    f = ancf.NewtonianFluid(1000.0, 1e-3, 1e6)
    assert f.hourglass_modulus == 0.0
    g = ancf.NewtonianFluid(
        1000.0, 1e-3, 1e6, incompressibility="mixed_constant", hourglass_modulus=1962.0
    )
    assert g.hourglass_modulus == 1962.0
    with pytest.raises(ancf.AncfError, match="hourglass_modulus"):
        ancf.NewtonianFluid(1000.0, 1e-3, 1e6, hourglass_modulus=-1.0)
    # hex8 only: an ANCF brick has no hourglass modes
    with pytest.raises(ancf.AncfError, match="hourglass_modulus"):
        ancf.Model(ancf.Mesh.box((1, 1, 1), (1, 1, 1), element="brick"), g)
    ancf.Model(ancf.Mesh.box((1, 1, 1), (1, 1, 1), element="hex8"), g)


def test_hourglass_law_keyword():
    # the control's law (issue 21): the corner "barrier" by default (onset J = 1 - 0.5),
    # "stiffening" (quartic, eps_0 = 0.1 by default), "linear" the earlier one
    d = ancf.NewtonianFluid(1000.0, 1e-3, 1e6, hourglass_modulus=1962.0)
    assert d.hourglass == "barrier" and d.hourglass_amplitude == 0.5
    with pytest.raises(ancf.AncfError, match="hourglass_amplitude must be < 1"):
        ancf.NewtonianFluid(1000.0, 1e-3, 1e6, hourglass_amplitude=1.0)
    f = ancf.NewtonianFluid(1000.0, 1e-3, 1e6, hourglass_modulus=1962.0, hourglass="stiffening")
    assert f.hourglass == "stiffening" and f.hourglass_amplitude == 0.1
    lin = ancf.NewtonianFluid(1000.0, 1e-3, 1e6, hourglass_modulus=1962.0, hourglass="linear")
    assert lin.hourglass == "linear" and lin.hourglass_amplitude is None
    s = ancf.NewtonianFluid(1000.0, 1e-3, 1e6, hourglass_modulus=1.0, hourglass_amplitude=0.05)
    assert s.hourglass_amplitude == 0.05
    with pytest.raises(ancf.AncfError, match="hourglass must be"):
        ancf.NewtonianFluid(1000.0, 1e-3, 1e6, hourglass="quadratic")
    with pytest.raises(ancf.AncfError, match="hourglass_amplitude"):
        ancf.NewtonianFluid(1000.0, 1e-3, 1e6, hourglass="linear", hourglass_amplitude=0.1)
    with pytest.raises(ancf.AncfError, match="hourglass_amplitude"):
        ancf.NewtonianFluid(1000.0, 1e-3, 1e6, hourglass_amplitude=0.0)
    # a hex8 element with one hourglass mode of amplitude eps = 0.3 (x1 += d h_q, eps = 2 d / L):
    # the stiffening force is (1 + (eps / eps_0)^2) = 10 times the linear one
    mesh = ancf.Mesh.box((1, 1, 1), (1, 1, 1), element="hex8")
    x = np.asarray(mesh.nodes, dtype=float)
    h = np.sign(x[:, 0] - 0.5) * np.sign(x[:, 1] - 0.5)
    e = mesh.reference_state().copy()
    e[0::3] += 0.15 * h
    forces = [
        np.abs(ancf.Model(mesh, law).internal_forces(e) - ancf.Model(mesh, bare).internal_forces(e))
        for law, bare in [
            (f, ancf.NewtonianFluid(1000.0, 1e-3, 1e6)),
            (lin, ancf.NewtonianFluid(1000.0, 1e-3, 1e6)),
        ]
    ]
    np.testing.assert_allclose(forces[0].max() / forces[1].max(), 10.0, rtol=1e-9)
    # the barrier: nothing while the corners stay above J = 0.5 (this mode: J = 0.7 at the worst
    # corner, bitwise the linear law), a force past it (d = 0.3: J = 0.4)
    np.testing.assert_array_equal(
        ancf.Model(mesh, d).internal_forces(e), ancf.Model(mesh, lin).internal_forces(e)
    )
    e[0::3] += 0.15 * h
    assert (
        np.abs(
            ancf.Model(mesh, d).internal_forces(e) - ancf.Model(mesh, lin).internal_forces(e)
        ).max()
        > 1.0
    )
