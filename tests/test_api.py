"""The Python API of the foundation issue: names, shapes, physics sanity, and error cases."""

import os
import subprocess
import sys

import numpy as np
import pytest
import scipy.sparse as sp

import ancf


def test_box_mesh_properties(two_bricks):
    m = two_bricks
    assert (m.n_nodes, m.n_elements, m.n_dofs) == (12, 2, 144)
    assert m.nodes.shape == (12, 3) and m.elements.shape == (2, 8)
    # node (i, j, k) = i + 3 (j + 2 k); element 0 in the documented corner order
    assert list(m.elements[0]) == [0, 1, 4, 3, 6, 7, 10, 9]
    np.testing.assert_allclose(m.nodes[5], [2.0, 0.2, 0.0])
    e0 = m.reference_state()
    assert e0.shape == (144,)
    blk = e0.reshape(12, 12)
    np.testing.assert_allclose(blk[:, :3], m.nodes)
    np.testing.assert_allclose(blk[:, 3:], np.tile(np.eye(3).T.ravel(), (12, 1)))


def test_origin_and_evaluate_at_nodes(rng):
    m = ancf.Mesh.box((1.0, 0.5, 0.25), (2, 2, 1), origin=(1.0, -2.0, 3.0))
    e = m.reference_state()
    corners = [
        (0, 0, 0),
        (1, 0, 0),
        (1, 1, 0),
        (0, 1, 0),
        (0, 0, 1),
        (1, 0, 1),
        (1, 1, 1),
        (0, 1, 1),
    ]
    for el in range(m.n_elements):
        for k, xi in enumerate(corners):
            r, F = m.evaluate(el, xi, e)
            np.testing.assert_allclose(r, m.nodes[m.elements[el, k]], atol=1e-14)
            np.testing.assert_allclose(F, np.eye(3), atol=1e-13)
    # a random state: evaluate at a node returns that node's coordinates
    e = e + 0.01 * rng.standard_normal(e.shape)
    node = m.elements[3, 6]
    r, F = m.evaluate(3, (1, 1, 1), e)
    np.testing.assert_allclose(r, e[12 * node : 12 * node + 3], atol=1e-14)
    np.testing.assert_allclose(F, e[12 * node + 3 : 12 * node + 12].reshape(3, 3).T, atol=1e-13)


def test_mass_and_gravity(two_bricks, svk):
    model = ancf.Model(two_bricks, svk)
    M = model.mass_matrix()
    assert sp.issparse(M) and M.shape == (144, 144)
    assert abs(M - M.T).max() < 1e-12 * abs(M).max()
    v = np.zeros(144)
    v[0::12], v[1::12], v[2::12] = 1.0, -2.0, 0.5  # rigid translation
    mass = 1500.0 * 2.0 * 0.2 * 0.2
    assert v @ (M @ v) == pytest.approx(mass * (1 + 4 + 0.25), rel=1e-12)
    g = model.gravity_forces((0.0, 0.0, -9.81))
    assert g[2::12].sum() == pytest.approx(-9.81 * mass, rel=1e-12)
    assert abs(g[0::12]).max() == 0.0


def test_forces_tangent_energy_consistency(two_bricks, svk, rng):
    model = ancf.Model(two_bricks, svk)
    e = two_bricks.reference_state() + 0.01 * rng.standard_normal(144)
    f = model.internal_forces(e)
    K = model.tangent_stiffness(e)
    assert abs(K - K.T).max() < 1e-8 * abs(K).max()
    d = rng.standard_normal(144)
    h = 1e-6
    dW = (model.strain_energy(e + h * d) - model.strain_energy(e - h * d)) / (2 * h)
    assert dW == pytest.approx(f @ d, rel=1e-6)
    df = (model.internal_forces(e + h * d) - model.internal_forces(e - h * d)) / (2 * h)
    np.testing.assert_allclose(K @ d, df, rtol=0, atol=1e-6 * abs(df).max())


def _timoshenko(p, E, nu, L, b, h):
    i = b * h**3 / 12
    g = E / (2 * (1 + nu))
    kappa = 10 * (1 + nu) / (12 + 11 * nu)
    return p * L**3 / (3 * E * i) + p * L / (kappa * g * b * h)


def test_solve_static_cantilever_matches_timoshenko():
    """16 bricks, nu = 0, tip shear traction; root clamp of positions, r_X2, r_X3 (r_X1 free
    so the axial strain at the root is not pinned): within 0.1% of Timoshenko."""
    E, L, b, h, P = 1e7, 1.0, 0.1, 0.1, -1.0
    mesh = ancf.Mesh.box((L, b, h), (16, 1, 1))
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(E, 0.0, 1000.0))
    root = mesh.nodes_on_plane(0, 0.0)
    fixed = [12 * n + c for n in root for c in (0, 1, 2, 6, 7, 8, 9, 10, 11)]
    tip = model.traction_forces(0, L, (0.0, 0.0, P / (b * h)))
    e, info = model.solve_static([], forces=tip, fixed_dofs=fixed, return_info=True)
    el, xi = mesh.locate((L, b / 2, h / 2))
    r, _ = mesh.evaluate(el, xi, e)
    assert r[2] - h / 2 == pytest.approx(_timoshenko(P, E, 0.0, L, b, h), rel=1e-3)
    assert info["iterations"] >= 1 and info["n_free"] == mesh.n_dofs - len(fixed)


def test_solve_static_nodal_forces_and_gravity():
    """Clamped cantilever under gravity: sag of the tip centre against Euler-Bernoulli
    q L^4 / (8 E I) plus shear; nodal forces dict on the four tip nodes acts like a point load."""
    E, L, b, h, rho = 1e8, 1.0, 0.1, 0.1, 1000.0
    mesh = ancf.Mesh.box((L, b, h), (16, 1, 1))
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(E, 0.0, rho))
    root = mesh.nodes_on_plane(0, 0.0)
    e = model.solve_static(root, gravity=(0.0, 0.0, -9.81))
    el, xi = mesh.locate((L, b / 2, h / 2))
    r, _ = mesh.evaluate(el, xi, e)
    q = rho * 9.81 * b * h
    i = b * h**3 / 12
    exact = q * L**4 / (8 * E * i) + q * L**2 / (2 * (5 / 6) * (E / 2) * b * h)
    # full clamp (all 12 coordinates): stiffer by the root effect, ~2% at 16 elements
    assert -(r[2] - h / 2) == pytest.approx(exact, rel=0.04)
    # point loads: P = 1 N as 0.25 N on each of the four tip corner nodes; Timoshenko tip
    # deflection P L^3 / (3 E I) + P L / (kappa G A), kappa = 5/6 (nu = 0). The full clamp pins
    # the root's axial strain and stiffens the first element, an O(element length) error that is
    # -2.2% at 16 elements (beam_theory.rs: below 3%, falling with refinement), so the tip is
    # stiffer than beam theory by 0 to 3%.
    P = 1.0
    tip_nodes = mesh.nodes_on_plane(0, L)
    e2 = model.solve_static(root, nodal_forces={n: (0.0, 0.0, -P / 4) for n in tip_nodes})
    r2, _ = mesh.evaluate(el, xi, e2)
    timoshenko = P * L**3 / (3 * E * i) + P * L / ((5 / 6) * (E / 2) * b * h)
    ratio = -(r2[2] - h / 2) / timoshenko
    assert 0.97 < ratio < 1.0
    # The corner loads differ from a uniform end traction of the same resultant by a
    # self-equilibrated load, whose effect decays within about one section height (Saint-Venant)
    # and at the centre of the tip face is measured at 0.02%: the two agree within 0.1%.
    tip = model.traction_forces(0, L, (0.0, 0.0, -P / (b * h)))
    r3, _ = mesh.evaluate(el, xi, model.solve_static(root, forces=tip))
    assert r2[2] - h / 2 == pytest.approx(r3[2] - h / 2, rel=1e-3)


def test_threads_give_identical_bits(tmp_path):
    """Every sum runs in a fixed order (kernel.rs, assembly), so 1 and 2 threads must give the
    same bits: internal forces, energy, the whole tangent (values and pattern) and a short
    dynamic run (every output array), compared byte for byte."""
    code = (
        "import ancf, numpy as np, sys\n"
        "m = ancf.Mesh.box((1, 0.4, 0.3), (4, 2, 2))\n"
        "mod = ancf.Model(m, ancf.NeoHookean(1e6, 0.3, 1000))\n"
        "e = m.reference_state() + 1e-3 * np.sin(np.arange(m.n_dofs))\n"
        "K = mod.tangent_stiffness(e)\n"
        "parts = [mod.internal_forces(e), np.array([mod.strain_energy(e)]),\n"
        "         K.data, K.indices.astype(np.int64), K.indptr.astype(np.int64)]\n"
        "out = mod.simulate(0.01, 2e-3, clamped_nodes=m.nodes_on_plane(0, 0.0),\n"
        "                   gravity=(0, 0, -9.81), probes=[(1.0, 0.2, 0.15)])\n"
        "for k in sorted(out):\n"
        "    if isinstance(out[k], np.ndarray):\n"
        "        parts.append(np.ascontiguousarray(out[k], dtype=np.float64))\n"
        "sys.stdout.buffer.write(b''.join(p.tobytes() for p in parts))\n"
    )
    outs = []
    for threads in ("1", "2"):
        env = dict(os.environ, RAYON_NUM_THREADS=threads)
        run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, check=True)
        outs.append(run.stdout)
    # 45 nodes x 12 = 540 coordinates: the forces alone are 8 x 540 bytes, the tangent's values
    # over a hundred times that; everything is in the comparison, not a prefix
    assert len(outs[0]) > 8 * 540 * 100
    assert outs[0] == outs[1]


# --- error cases -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, match",
    [
        (dict(young_modulus=0.0, poisson_ratio=0.3, density=1.0), "young_modulus"),
        (dict(young_modulus=-1.0, poisson_ratio=0.3, density=1.0), "young_modulus"),
        (dict(young_modulus=1.0, poisson_ratio=0.5, density=1.0), "poisson_ratio"),
        (dict(young_modulus=1.0, poisson_ratio=0.7, density=1.0), "poisson_ratio"),
        (dict(young_modulus=1.0, poisson_ratio=0.3, density=0.0), "density"),
        (dict(young_modulus=float("nan"), poisson_ratio=0.3, density=1.0), "young_modulus"),
    ],
)
@pytest.mark.parametrize("cls", [ancf.SaintVenantKirchhoff, ancf.NeoHookean])
def test_bad_material_constants(cls, args, match):
    with pytest.raises(ancf.MaterialError, match=match):
        cls(**args)


def test_bad_mesh_arguments():
    with pytest.raises(ancf.InputError, match="size"):
        ancf.Mesh.box((1.0, -0.1, 0.1), (1, 1, 1))
    with pytest.raises(ancf.InputError, match="cells"):
        ancf.Mesh.box((1.0, 0.1, 0.1), (0, 1, 1))
    with pytest.raises(ancf.InputError, match="unknown element kind"):
        ancf.Mesh.box((1.0, 0.1, 0.1), (1, 1, 1), element="hexahedron27")
    with pytest.raises(ValueError, match="shape"):
        ancf.Mesh.box((1.0, 0.1), (1, 1, 1))


def test_from_arrays_validation():
    base = ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1))
    nodes, elements = base.nodes, base.elements
    ok = ancf.Mesh.from_arrays("brick", nodes, elements)
    assert ok.n_dofs == 96
    with pytest.raises(ancf.MeshError, match="node 9"):
        ancf.Mesh.from_arrays("brick", nodes, np.where(elements == 3, 9, elements))
    with pytest.raises(ancf.MeshError, match="node 8 is not used"):
        ancf.Mesh.from_arrays("brick", np.vstack([nodes, [[5.0, 5.0, 5.0]]]), elements)
    bar = ancf.Mesh.box((2.0, 1.0, 1.0), (2, 1, 1))
    seam = bar.elements.copy()
    seam[1][seam[1] == 1] = bar.n_nodes  # element 1 uses an unmerged copy of node 1
    with pytest.raises(ancf.MeshError, match="nodes 1 and 12 are duplicates"):
        ancf.Mesh.from_arrays("brick", np.vstack([bar.nodes, bar.nodes[1:2]]), seam)
    with pytest.raises(ancf.MeshError, match="inverted"):
        ancf.Mesh.from_arrays("brick", nodes, elements[:, [4, 5, 6, 7, 0, 1, 2, 3]])
    with pytest.raises(ancf.MeshError, match="element 0 lists node"):
        ancf.Mesh.from_arrays("brick", nodes, np.array([[0, 0, 2, 3, 4, 5, 6, 7]]))
    pushed = nodes.copy()
    pushed[6] = (0.8, 0.2, 0.2)  # node 6 = corner (0,1,1), local 7, pushed through the cell
    with pytest.raises(
        ancf.MeshError, match=r"inverted or degenerate .* \(at local node 7, node 6\)"
    ):
        ancf.Mesh.from_arrays("brick", pushed, elements)
    with pytest.raises(ancf.InputError, match="integers"):
        ancf.Mesh.from_arrays("brick", nodes, elements.astype(float))


def test_bad_evaluate_and_model_arguments(two_bricks, svk):
    e = two_bricks.reference_state()
    with pytest.raises(ancf.InputError, match="element 2 does not exist"):
        two_bricks.evaluate(2, (0.5, 0.5, 0.5), e)
    with pytest.raises(ancf.InputError, match=r"e must have shape \(144,\)"):
        two_bricks.evaluate(0, (0.5, 0.5, 0.5), e[:-1])
    model = ancf.Model(two_bricks, svk)
    with pytest.raises(ancf.InputError, match="144"):
        model.internal_forces(np.zeros(10))
    bad = e.copy()
    bad[5] = np.nan
    with pytest.raises(ancf.InputError, match="not finite"):
        model.internal_forces(bad)
    with pytest.raises(ancf.InputError, match="material"):
        ancf.Model(two_bricks, "steel")
    with pytest.raises(ancf.InputError, match="clamped_nodes: node 99"):
        model.solve_static([99])
    with pytest.raises(ancf.InputError, match="node 40"):
        model.solve_static([0], nodal_forces={40: (0, 0, 1)})
    with pytest.raises(ancf.InputError, match="load_steps"):
        model.solve_static([0], load_steps=0)


def test_newton_failure_is_reported(svk):
    mesh = ancf.Mesh.box((1.0, 0.1, 0.1), (4, 1, 1))
    model = ancf.Model(mesh, svk)
    root = mesh.nodes_on_plane(0, 0.0)
    tip = model.traction_forces(0, 1.0, (0.0, 0.0, -2e5))
    with pytest.raises(ancf.ConvergenceError, match=r"after 2 iterations: residual"):
        model.solve_static(root, forces=tip, max_iterations=2)


def test_unsupported_model_is_singular(two_bricks, svk):
    model = ancf.Model(two_bricks, svk)
    tip = model.traction_forces(0, 2.0, (0.0, 0.0, -1.0))
    with pytest.raises(ancf.AncfError):
        model.solve_static([], forces=tip)


def test_inverted_state_is_an_error_not_nan():
    mesh = ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1))
    model = ancf.Model(mesh, ancf.NeoHookean(1e6, 0.3, 1000.0))
    e = mesh.reference_state().copy()
    e[3::12] *= -1.0  # flip r_X1 everywhere: J < 0
    e[0::12] *= -1.0
    with pytest.raises(ancf.ConvergenceError, match="element 0"):
        model.internal_forces(e)
