"""The trilinear 8-node brick from Python: ``Mesh.box(..., element="hex8")``, VTU hexahedra read
back by meshio (ParaView's VTK_HEXAHEDRON), file import with ``hex_element``, the mass and
the refusal of the gradient constraints by name. The physics tests are in
crates/ancf-core/tests/hex8.rs."""

import json
from pathlib import Path

import numpy as np
import pytest
from test_vtu import SHIFT, STRETCH, affine_state, assert_distinct, check_affine, read

import ancf

DATA = Path(__file__).parent / "data"


def test_box_layout():
    """3 x 2 x 1 cells: (4)(3)(2) = 24 nodes with 3 coordinates each (positions only), 6 elements
    of 8 nodes in the brick's order, the reference state equal to the nodes."""
    mesh = ancf.Mesh.box((3.0, 2.0, 1.0), (3, 2, 1), element="hex8")
    assert mesh.kind == "hex8"
    assert (mesh.n_nodes, mesh.dofs_per_node, mesh.n_dofs) == (24, 3, 72)
    assert np.asarray(mesh.elements).shape == (6, 8)
    np.testing.assert_array_equal(np.asarray(mesh.reference_state()), np.ravel(mesh.nodes))
    # the brick's node order: element 0 is the unit cube at the origin, bottom face first
    corners = np.asarray(mesh.nodes)[np.asarray(mesh.elements)[0]]
    np.testing.assert_array_equal(
        corners,
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]],
    )


@pytest.mark.parametrize("n", [1, 2])
def test_vtu_hexahedra(tmp_path, n):
    """One VTK hexahedron per element (n = 1), or n^3 on the refined lattice; affine motions
    give their displacement and strain to round-off (the trilinear span holds them)."""
    mesh = ancf.Mesh.box((3.0, 2.0, 1.0), (3, 2, 1), element="hex8")
    for step, (a, b) in enumerate([(np.eye(3), SHIFT), (STRETCH, SHIFT)]):
        m = read(mesh, affine_state(mesh, a, b), tmp_path / f"hex8_{step}.vtu", n)
        assert [c.type for c in m.cells] == ["hexahedron"]
        assert len(m.cells[0].data) == 6 * n**3
        assert len(m.points) == (3 * n + 1) * (2 * n + 1) * (n + 1)
        assert_distinct(m.points)
        check_affine(m, a, b)


def test_mass_is_rho_v():
    """1^T M 1 over the x coordinates = rho V (the functions sum to one, the 2^3 rule is exact)."""
    mesh = ancf.Mesh.box((1.0, 0.5, 0.4), (3, 2, 2), element="hex8")
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e6, 0.3, 1500.0))
    m = model.mass_matrix().toarray()
    ones = np.zeros(mesh.n_dofs)
    ones[0::3] = 1.0
    assert ones @ m @ ones == pytest.approx(1500.0 * 0.2, rel=1e-13)


def test_gradient_constraints_name_the_kind():
    mesh = ancf.Mesh.box((2.0, 1.0, 1.0), (2, 1, 1), element="hex8")
    c = ancf.Constraints(mesh)
    with pytest.raises(ancf.InputError, match="hex8"):
        c.curvature_continuity_on_interfaces()
    with pytest.raises(ancf.InputError, match="hex8"):
        c.gradient_continuity(0, 1, point=(1.0, 0.5, 0.5))
    c.slip_plane(mesh.nodes_on_plane(2, 0.0), (0.0, 0.0, 1.0))
    assert c.n_rows == 6  # one normal-position row per bottom node


def test_file_import_as_hex8():
    """The hexahedra of a gmsh file as trilinear bricks: same nodes and cells as the ANCF import;
    a non-hexahedral hex_element is refused by name."""
    pytest.importorskip("meshio")
    bricks = ancf.Mesh.from_file(DATA / "two_hex.msh")
    hexes = ancf.Mesh.from_file(DATA / "two_hex.msh", hex_element="hex8")
    assert (bricks.kind, hexes.kind) == ("brick", "hex8")
    np.testing.assert_array_equal(hexes.nodes, bricks.nodes)
    np.testing.assert_array_equal(hexes.elements, bricks.elements)
    assert hexes.n_dofs == 3 * hexes.n_nodes
    with pytest.raises(ancf.InputError, match="hex_element"):
        ancf.Mesh.from_file(DATA / "two_hex.msh", hex_element="tet4")


def test_ladder_script(tmp_path):
    """scripts/hex8_ladder.py on a 0.05 s water cube in the tank: one row per mesh with the DOF
    (ANCF bricks 12 per node, hex8 3), the reference's own difference 0, the others finite."""
    import importlib.util

    path = Path(__file__).parents[1] / "scripts" / "hex8_ladder.py"
    spec = importlib.util.spec_from_file_location("hex8_ladder", path)
    ladder = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ladder)
    scene = tmp_path / "cube.toml"
    scene.write_text(
        "[mesh]\nelement = 'brick'\nsize = [1.0, 1.0, 1.0]\ncells = [2, 2, 2]\n"
        "[material]\nmodel = 'newtonian_fluid'\ndensity = 1000.0\nviscosity = 0.001\n"
        "bulk_modulus = 1.0e6\n[loads]\ngravity = [0.0, 0.0, -9.81]\n"
        "[container]\nsize = [1.0, 1.0, 1.0]\n"
        "motion = { x = { harmonic = { amplitude = 0.3, omega = 3.0 } } }\n"
        "[dynamics]\nt_end = 0.05\ndt = 0.005\n"
    )
    out = tmp_path / "ladder.json"
    argv = ["--scene", str(scene), "--reference", "brick:2,2,2", "hex8:2,2,2", "hex8:4,4,4"]
    assert ladder.main([*argv, "--out", str(out)]) == 0
    rows = json.loads(out.read_text())
    assert [r["dofs"] for r in rows] == [324, 81, 375]
    assert rows[0]["dx3_difference"] == 0.0
    assert all(np.isfinite(r["dx3_difference"]) and r["wall_time_s"] > 0 for r in rows)
    with pytest.raises(SystemExit, match="KIND:NX,NY,NZ"):
        ladder.main(["--scene", str(scene), "hex8:2,2"])
