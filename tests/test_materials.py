"""The generic ``ancf.Material(model, **params)`` (issue 19 point 4): any registered law by its
scene name, through the scene's own parser, checked here on the Mooney-Rivlin solid against an
independent numpy derivative and against the scene's model."""

import pathlib

import numpy as np
import pytest

import ancf

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = pytest.importorskip("tomli")

MR = dict(c10=2.0e5, c01=5.0e4, bulk_modulus=1.0e7, density=1000.0)


def _stretch(seed):
    rng = np.random.default_rng(seed)
    return np.eye(3) + 0.15 * rng.standard_normal((3, 3))


def test_mooney_rivlin_stress_is_the_energy_derivative():
    """S = dW/dE by central differences of energy_density in the symmetric E = (C - I)/2:
    F(E) = U with U = sqrt(I + 2 E) (the polar factor; W depends on C only). Step 1e-6 on
    |E| ~ 0.2: truncation ~1e-12, round-off ~1e-16 W / 1e-6; agreement to 1e-6 relative."""
    m = ancf.Material("mooney_rivlin", **MR)
    assert m.model == "mooney_rivlin"
    assert m.params == MR
    assert m.density == 1000.0
    for seed in range(3):
        f = _stretch(seed)
        c = f.T @ f
        e = 0.5 * (c - np.eye(3))

        def w_of(e_):
            lam, q = np.linalg.eigh(np.eye(3) + 2.0 * e_)
            return m.energy_density(q @ np.diag(np.sqrt(lam)) @ q.T)

        h = 1e-6
        s_fd = np.zeros((3, 3))
        for i in range(3):
            for j in range(3):
                d = np.zeros((3, 3))
                # a symmetric perturbation: dW = S : dE with dE_ij = dE_ji = h / 2 (i != j)
                d[i, j] += 0.5 * h
                d[j, i] += 0.5 * h
                s_fd[i, j] = (w_of(e + d) - w_of(e - d)) / (2.0 * h)
        s = m.second_pk(f)
        np.testing.assert_allclose(s, s_fd, rtol=1e-6, atol=1e-6 * np.abs(s).max())
        # and the stress of the law depends on C only: a rotation of F leaves S as it is
        rot = np.linalg.qr(np.random.default_rng(seed + 10).standard_normal((3, 3)))[0]
        rot *= np.sign(np.linalg.det(rot))
        np.testing.assert_allclose(m.second_pk(rot @ f), s, rtol=1e-9, atol=1e-9 * abs(s).max())


def test_the_generic_material_is_the_named_classes():
    """ancf.Material("neo_hookean", ...) is ancf.NeoHookean(...) (the same law, bit for bit)."""
    f = _stretch(4)
    a = ancf.Material("neo_hookean", young_modulus=1e7, poisson_ratio=0.3, density=900.0)
    b = ancf.NeoHookean(1e7, 0.3, 900.0)
    assert np.array_equal(a.second_pk(f), b.second_pk(f))
    assert a.energy_density(f) == b.energy_density(f)
    fl = ancf.Material("newtonian_fluid", density=1000.0, viscosity=1e-3, bulk_modulus=1e6)
    fd = np.full((3, 3), 0.1)
    assert np.array_equal(
        fl.second_pk(f, fd), ancf.NewtonianFluid(1000.0, 1e-3, 1e6).second_pk(f, fd)
    )


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({**MR, "c10": "a"}, 'c10 must be a number, got "a"'),
        ({**MR, "c10": -1.0}, "c10 must be non-negative and finite, got -1"),
        ({**MR, "c10": float("nan")}, "c10 must be a finite number, got NaN"),
        ({**MR, "c10": 10**400}, "c10 must be a finite number"),
        ({**MR, "c10": np.float32("inf")}, "c10 must be a finite number, got inf"),
        ({**MR, "viscosity": 1.0}, 'viscosity is not a parameter of model "mooney_rivlin"'),
        ({**MR, "c1O": 1.0}, "c1O is not a parameter"),
        ({k: v for k, v in MR.items() if k != "c01"}, 'c01 is required for model "mooney_rivlin"'),
        ({**MR, "c10": [1.0]}, "c10 must be a number or a string, got list"),
    ],
)
def test_a_bad_argument_names_itself(kwargs, words):
    with pytest.raises(ValueError) as err:
        ancf.Material("mooney_rivlin", **kwargs)
    assert words in str(err.value), str(err.value)


def test_an_unknown_model_names_the_models():
    with pytest.raises(ValueError) as err:
        ancf.Material("mooney_rivlan", **MR)
    msg = str(err.value)
    assert "model must be one of" in msg and '"mooney_rivlin"' in msg, msg


BAR = pathlib.Path(__file__).parents[1] / "crates/ancf-core/tests/data/mooney_bar.toml"


def test_a_python_model_has_the_scene_models_internal_forces():
    """At the static equilibrium e of the scene crates/ancf-core/tests/data/mooney_bar.toml the
    Python Model(mesh, Material(**its [material])) balances the scene's load: Q_int = the
    traction's nodal forces on every free node (each of the 4 tip nodes carries a quarter of
    traction * area), to the Newton tolerance; the scene's material table is the keyword
    arguments as it stands."""
    spec = tomllib.loads(BAR.read_text())
    out = ancf.Scene.from_file(BAR).run()
    e = np.asarray(out["e"])
    m = spec["mesh"]
    mesh = ancf.Mesh.box(m["size"], tuple(m["cells"]), element=m["element"])
    model = ancf.Model(mesh, ancf.Material(**spec["material"]))
    q = np.asarray(model.internal_forces(e)).reshape(-1, 3)
    nodes = np.asarray(mesh.nodes)
    load = spec["loads"]["traction"][0]["traction"][0] * m["size"][1] * m["size"][2]
    expected = np.zeros_like(q)
    tip = np.isclose(nodes[:, 0], m["size"][0])
    expected[tip, 0] = load / tip.sum()
    free = ~np.isclose(nodes[:, 0], 0.0)
    np.testing.assert_allclose(q[free], expected[free], rtol=0, atol=1e-6 * load)
    # a wrong law (c01 left out: a quarter of the shear modulus) does not balance it
    wrong = ancf.Model(mesh, ancf.Material(**{**spec["material"], "c01": 0.0}))
    qw = np.asarray(wrong.internal_forces(e)).reshape(-1, 3)
    assert np.abs(qw[free] - expected[free]).max() > 0.05 * load / tip.sum()
