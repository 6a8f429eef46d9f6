"""Curvature continuity, constraints and reduction from Python (issue 4)."""

import numpy as np
import pytest
import scipy.sparse as sp

import ancf


def interface_nodes(mesh, x1=1.0):
    return [n for n in range(mesh.n_nodes) if mesh.nodes[n, 0] == x1]


def test_two_brick_curvature_conditions(two_bricks, rng):
    m = two_bricks
    c = ancf.Constraints(m)
    for n in interface_nodes(m):
        assert c.curvature_continuity(0, 1, node=n, components=[(1, 2), (1, 3)]) == 6
    assert c.n_rows == 24
    red = c.reduce()
    assert (red.n_full, red.n_reduced, red.rank) == (144, 120, 24)
    assert red.redundant == []
    B = red.B
    assert sp.issparse(B) and B.shape == (144, 120)
    q = red.project(m.reference_state()) + 0.05 * rng.standard_normal(120)
    e = red.expand(q)
    jump = m.max_interface_jump(0, 1, e, n=20)
    assert jump.max() < 1e-10
    # without the conditions r_X1 jumps
    e_free = m.reference_state() + 0.05 * rng.standard_normal(144)
    assert m.max_interface_jump(0, 1, e_free)[:, 0].max() > 1e-3
    np.testing.assert_allclose(m.max_interface_jump(0, 1, e_free)[:, 1:], 0.0, atol=1e-13)
    # point= form at the same node location gives the same rows
    c2 = ancf.Constraints(m)
    c2.curvature_continuity(0, 1, point=(1.0, 0.0, 0.0), components=[(1, 2), (1, 3)])
    assert c2.reduce().rank == 6


def test_curvature_array_layout(two_bricks, rng):
    e = two_bricks.reference_state() + 0.02 * rng.standard_normal(144)
    k = two_bricks.curvature(0, (0.3, 0.4, 0.5), e)
    assert k.shape == (3, 3, 3)
    np.testing.assert_allclose(k, k.transpose(1, 0, 2), atol=1e-12)  # r_XiXj = r_XjXi
    # [i, j, :] = d r_Xj / d X_i by central differences (element size 1 x 0.2 x 0.2)
    h = 1e-6
    size = np.array([1.0, 0.2, 0.2])
    for i in range(3):
        d = np.zeros(3)
        d[i] = h / size[i]
        _, fp = two_bricks.evaluate(0, np.array((0.3, 0.4, 0.5)) + d, e)
        _, fm = two_bricks.evaluate(0, np.array((0.3, 0.4, 0.5)) - d, e)
        np.testing.assert_allclose(k[i], ((fp - fm) / (2 * h)).T, rtol=0, atol=1e-5 * abs(k).max())


def test_static_solve_with_constraints(two_bricks, svk):
    model = ancf.Model(two_bricks, svk)
    root = two_bricks.nodes_on_plane(0, 0.0)
    tip = model.traction_forces(0, 2.0, (0.0, 0.0, -500.0))
    e_free = model.solve_static(root, forces=tip, load_steps=2)
    c = ancf.Constraints(two_bricks)
    c.curvature_continuity_on_interfaces()
    e_con, info = model.solve_static(
        root, forces=tip, load_steps=2, constraints=c, return_info=True
    )
    assert info["n_reduced"] == 144 - 48 - 24 and info["rank"] == 72
    assert two_bricks.max_interface_jump(0, 1, e_free)[:, 0].max() > 1e-4
    assert two_bricks.max_interface_jump(0, 1, e_con).max() < 1e-9
    # the clamp holds in the constrained solution
    np.testing.assert_allclose(
        e_con.reshape(12, 12)[root], two_bricks.reference_state().reshape(12, 12)[root], atol=1e-12
    )


def test_redundant_and_inconsistent(two_bricks):
    c = ancf.Constraints(two_bricks)
    c.curvature_continuity(0, 1, node=1, components=[(1, 2)], axes=[2])
    c.curvature_continuity(0, 1, node=1, components=[(1, 2)], axes=[2])
    red = c.reduce()
    assert red.rank == 1 and len(red.redundant) == 1
    assert "r_X1X2[3]" in red.redundant[0] and "node 1" in red.redundant[0]
    bad = ancf.Constraints(two_bricks)
    C = np.zeros((2, 144))
    C[0, 0] = C[1, 0] = 1.0
    bad.linear(C, [0.0, 1.0])
    with pytest.raises(ancf.InputError, match=r"linear row 1.*linear row 0"):
        bad.reduce()
    ok = ancf.Constraints(two_bricks)
    ok.linear(sp.csr_matrix(C[:1]), [0.25])
    e = ok.reduce().expand(ok.reduce().project(two_bricks.reference_state()))
    assert e[0] == pytest.approx(0.25)


def test_slip_plane_with_moving_offset():
    mesh = ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1))
    c = ancf.Constraints(mesh)
    bottom = mesh.nodes_on_plane(2, 0.0)
    f = ancf.TimeFunction.harmonic(amplitude=0.1, omega=2.0)
    c.slip_plane(bottom, (0.0, 0.0, 1.0), offset=f)
    red = c.reduce()
    assert red.rank == 3 * len(bottom)
    t = 0.4
    e = red.expand(red.project(mesh.reference_state()), t=t)
    for n in bottom:
        assert e[12 * n + 2] == pytest.approx(0.1 * np.sin(2.0 * t))
        assert e[12 * n + 5] == pytest.approx(0.0, abs=1e-15)  # z-part of r_X1
    v = red.e_p(t, derivative=1)
    assert v[12 * bottom[0] + 2] == pytest.approx(0.2 * np.cos(2.0 * t))
    assert f(t)[2] == pytest.approx(-0.4 * np.sin(0.8))


def test_constraint_argument_errors(two_bricks):
    c = ancf.Constraints(two_bricks)
    with pytest.raises(ancf.InputError, match="node 0 is not a node of element 1"):
        c.curvature_continuity(0, 1, node=0)
    with pytest.raises(ancf.InputError, match="exactly one of node= or point="):
        c.curvature_continuity(0, 1)
    with pytest.raises(ancf.InputError, match="element 5 does not exist"):
        c.curvature_continuity(0, 5, node=1)
    with pytest.raises(ancf.InputError, match="indices 1..3"):
        c.curvature_continuity(0, 1, node=1, components=[(0, 2)])
    with pytest.raises(ancf.InputError, match="not inside element 0"):
        c.curvature_continuity(0, 1, point=(1.5, 0.1, 0.1))
    with pytest.raises(ancf.InputError, match="144 columns"):
        c.linear(np.zeros((1, 10)), [0.0])
    with pytest.raises(
        ancf.InputError, match=r"the times must increase strictly, got t = \[0.0, 0.0\]"
    ):
        ancf.TimeFunction.table([0.0, 0.0], [1.0, 2.0])
    tet4 = ancf.Mesh.box((1, 1, 1), (1, 1, 1), element="tet4")
    with pytest.raises(ancf.InputError, match="positions only"):
        ancf.Constraints(tet4).curvature_continuity(0, 1, point=(0.5, 0.5, 0.5))
