"""The Python surface over the compiled module: solver settings under one name (``tolerance``,
``tol=`` an alias), defaults from the core, mesh import in Python (ancf.io), arguments named in
errors, and builder calls that fail leaving the constraints as they were."""

import sys
from pathlib import Path

import numpy as np
import pytest

import ancf

DATA = Path(__file__).parent / "data"


@pytest.fixture
def cantilever(svk):
    mesh = ancf.Mesh.box((1.0, 0.1, 0.1), (4, 1, 1))
    model = ancf.Model(mesh, svk)
    root = mesh.nodes_on_plane(0, 0.0)
    tip = model.traction_forces(0, 1.0, (0.0, 0.0, -50.0))
    return model, root, tip


def test_static_tolerance_and_its_alias(cantilever):
    model, root, tip = cantilever
    _, strict = model.solve_static(root, forces=tip, return_info=True)
    e_loose, loose = model.solve_static(root, forces=tip, tolerance=1e-2, return_info=True)
    e_alias, alias = model.solve_static(root, forces=tip, tol=1e-2, return_info=True)
    # a looser tolerance stops Newton earlier: the setting reaches the core
    assert loose["iterations"] < strict["iterations"]
    assert alias["iterations"] == loose["iterations"]
    np.testing.assert_array_equal(e_alias, e_loose)
    with pytest.raises(TypeError, match="tolerance= or its alias tol="):
        model.solve_static(root, forces=tip, tolerance=1e-8, tol=1e-8)


def test_static_defaults_come_from_the_core(cantilever):
    """None (the signature's default) and the core's StaticOptions::default() values (one load
    step, 25 iterations, 1e-10) give the same bits; two load steps do not."""
    model, root, tip = cantilever
    e_default, info = model.solve_static(root, forces=tip, return_info=True)
    e_explicit = model.solve_static(
        root, forces=tip, load_steps=1, max_iterations=25, tolerance=1e-10
    )
    np.testing.assert_array_equal(e_default, e_explicit)
    assert len(info["iterations_per_step"]) == 1
    _, two = model.solve_static(root, forces=tip, load_steps=2, return_info=True)
    assert len(two["iterations_per_step"]) == 2
    with pytest.raises(ancf.ConvergenceError):
        model.solve_static(root, forces=tip, max_iterations=1)


def test_dynamic_tolerance_and_its_alias(two_bricks, svk):
    model = ancf.Model(two_bricks, svk)
    root = two_bricks.nodes_on_plane(0, 0.0)
    run = dict(clamped_nodes=root, gravity=(0, 0, -9.81))
    strict = model.simulate(0.02, 1e-2, **run)
    loose = model.simulate(0.02, 1e-2, tolerance=1e-3, **run)
    alias = model.simulate(0.02, 1e-2, tol=1e-3, **run)
    assert loose["newton_iterations"] < strict["newton_iterations"]
    np.testing.assert_array_equal(alias["newton"], loose["newton"])
    explicit = model.simulate(0.02, 1e-2, rho_inf=0.8, max_iterations=12, tolerance=1e-10, **run)
    np.testing.assert_array_equal(explicit["strain"], strict["strain"])
    with pytest.raises(TypeError, match="tolerance= or its alias tol="):
        model.simulate(0.02, 1e-2, tolerance=1e-8, tol=1e-8)
    with pytest.raises(ancf.InputError, match="rho_inf"):
        model.simulate(0.02, 1e-2, rho_inf=1.5)


def test_mesh_import_keeps_cells_and_points(tmp_path):
    """The kept nodes are the file's points the cells use, in order of first use."""
    meshio = pytest.importorskip("meshio")
    raw = meshio.read(DATA / "two_hex.msh")
    hexes = np.concatenate([b.data for b in raw.cells if b.type == "hexahedron"])
    mesh = ancf.Mesh.from_file(DATA / "two_hex.msh")
    np.testing.assert_array_equal(mesh.nodes[mesh.elements], raw.points[hexes])
    first_use = list(dict.fromkeys(hexes.ravel().tolist()))
    np.testing.assert_array_equal(mesh.nodes, raw.points[first_use])
    assert ancf.Mesh.from_file is ancf.io.read_mesh or ancf.Mesh.from_file.__name__ == "read_mesh"


def test_mesh_import_without_meshio(monkeypatch):
    monkeypatch.setitem(sys.modules, "meshio", None)  # import meshio -> ImportError
    with pytest.raises(ancf.InputError, match=r"needs the meshio package .*ancf\[io\]"):
        ancf.Mesh.from_file(DATA / "two_hex.msh")
    with pytest.raises(ancf.InputError, match="unknown element kind"):
        ancf.Mesh.from_file(DATA / "two_hex.msh", tet_element="hexagon")


def test_indices_are_checked_and_named(two_bricks, svk):
    e = two_bricks.reference_state()
    with pytest.raises(ancf.InputError, match="element -1 does not exist"):
        two_bricks.evaluate(-1, (0.5, 0.5, 0.5), e)
    with pytest.raises(ancf.InputError, match="element 2 does not exist"):
        two_bricks.curvature(2, (0.5, 0.5, 0.5), e)
    model = ancf.Model(two_bricks, svk)
    with pytest.raises(ancf.InputError, match="clamped node -3 does not exist"):
        model.solve_static([-3])
    with pytest.raises(ancf.InputError, match="clamped_nodes: node 12 does not exist"):
        model.simulate(0.01, 1e-2, clamped_nodes=[12])
    with pytest.raises(ancf.InputError, match="fixed DOF 144 does not exist"):
        model.solve_static([0], fixed_dofs=[144])
    with pytest.raises(ancf.InputError, match="fixed_dofs: DOF 144 does not exist"):
        model.solve_static([0], fixed_dofs=[144], constraints=ancf.Constraints(two_bricks))
    with pytest.raises(ancf.InputError, match="probes: "):
        model.simulate(0.01, 1e-2, probes=[(9.0, 9.0, 9.0)])


def test_a_failed_constraint_call_adds_no_rows(two_bricks):
    c = ancf.Constraints(two_bricks)
    # two points of element 0 moving alike along x: one non-trivial row per axis
    here, there = (0.5, 0.1, 0.1), (0.2, 0.1, 0.1)
    assert c.position_continuity(0, 0, point=here, point_b=there, axes=[0]) == 1
    # the core adds the axis-1 row before it meets axis 5; the call must leave no trace
    with pytest.raises(ancf.InputError, match="axis 5"):
        c.position_continuity(0, 0, point=here, point_b=there, axes=[1, 5])
    with pytest.raises(ancf.InputError, match="node -1 does not exist"):
        c.fix_node(-1)
    with pytest.raises(ancf.InputError, match="DOF 144 does not exist"):
        c.fix_dofs([0, 144])
    with pytest.raises(ancf.InputError, match="offset must be a number"):
        c.slip_plane([0], (0, 0, 1), offset="up")
    assert c.n_rows == 1
