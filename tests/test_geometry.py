"""Tetrahedra, general geometry, mesh import and mesh validation from Python (issue 3)."""

from pathlib import Path

import numpy as np
import pytest

import ancf

DATA = Path(__file__).parent / "data"
TET_KINDS = ["ancf_tet", "ancf_tet_qp", "tet4"]


@pytest.mark.parametrize("kind", TET_KINDS)
@pytest.mark.parametrize("per_cell", [5, 6])
def test_tet_box_counts_volume_and_conformity(kind, per_cell):
    mesh = ancf.Mesh.box((1.0, 0.2, 0.2), (3, 2, 1), element=kind, tets_per_cell=per_cell)
    assert mesh.n_elements == 3 * 2 * 1 * per_cell
    assert mesh.elements.shape == (mesh.n_elements, 4)
    dpn = 3 if kind == "tet4" else 12
    assert mesh.n_dofs == dpn * 4 * 3 * 2
    model = ancf.Model(mesh, ancf.NeoHookean(1e6, 0.3, 1000.0))
    assert model.volume == pytest.approx(0.2 * 0.2, rel=1e-13)
    # conforming: every interior triangle is shared by exactly two tetrahedra
    faces = {}
    for t in mesh.elements:
        for skip in range(4):
            f = tuple(sorted(np.delete(t, skip)))
            faces[f] = faces.get(f, 0) + 1
    assert max(faces.values()) == 2
    boundary = [f for f, c in faces.items() if c == 1]
    # boundary faces tile the box surface: 2 triangles per cell face
    assert len(boundary) == 2 * (2 * (3 * 2 + 3 * 1 + 2 * 1))


@pytest.mark.parametrize("kind", TET_KINDS)
def test_tet_evaluate_takes_volume_coordinates(kind):
    mesh = ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1), element=kind)
    e = mesh.reference_state()
    t = mesh.elements[0]
    # xi = (L2, L3, L4): the corners are (0,0,0) -> node 1 and the unit vectors -> nodes 2-4
    for k, xi in enumerate([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]):
        r, F = mesh.evaluate(0, xi, e)
        np.testing.assert_allclose(r, mesh.nodes[t[k]], atol=1e-14)
        np.testing.assert_allclose(F, np.eye(3), atol=1e-13)
    r, _ = mesh.evaluate(0, (0.25, 0.25, 0.25), e)
    np.testing.assert_allclose(r, mesh.nodes[t].mean(axis=0), atol=1e-14)


def test_paper_five_tet_block():
    """The paper's pendulum block: 1 x 0.2 x 0.2 m in five ANCF tetrahedra, 8 nodes, 96 DOF."""
    mesh = ancf.Mesh.box((1.0, 0.2, 0.2), (1, 1, 1), element="ancf_tet", tets_per_cell=5)
    assert (mesh.n_nodes, mesh.n_elements, mesh.n_dofs) == (8, 5, 96)


def test_gmsh_import_hex_and_tet():
    hexes = ancf.Mesh.from_file(DATA / "two_hex.msh")
    assert hexes.kind == "brick"
    # the point and quad cells are ignored, and the point-only node 13 dropped
    assert (hexes.n_nodes, hexes.n_elements) == (12, 2)
    assert ancf.Model(hexes, ancf.SaintVenantKirchhoff(1e6, 0.3, 1.0)).volume == pytest.approx(
        2.0, rel=1e-13
    )
    for kind in TET_KINDS:
        tets = ancf.Mesh.from_file(DATA / "cube_5tets.msh", tet_element=kind)
        assert tets.kind == kind and (tets.n_nodes, tets.n_elements) == (8, 5)
        assert ancf.Model(tets, ancf.SaintVenantKirchhoff(1e6, 0.3, 1.0)).volume == pytest.approx(
            1.0, rel=1e-13
        )


def test_gmsh_import_errors(tmp_path):
    text = (DATA / "two_hex.msh").read_text()
    mixed = text.replace("5\n1 15", "6\n6 4 2 9 9 1 2 4 7\n1 15")
    p = tmp_path / "mixed.msh"
    p.write_text(mixed)
    with pytest.raises(ancf.MeshError, match="mixes 2 hexahedra and 1 tetrahedra"):
        ancf.Mesh.from_file(p)
    with pytest.raises(ancf.InputError, match="cannot read"):
        ancf.Mesh.from_file(tmp_path / "missing.msh")
    with pytest.raises(ancf.InputError, match="tetrahedral kind"):
        ancf.Mesh.from_file(DATA / "cube_5tets.msh", tet_element="brick")


def test_general_hexahedron_is_mapped_exactly():
    """A non-parallelepiped hexahedron is mapped by its trilinear geometry, which the brick
    interpolates exactly: the volume is the trilinear one and affine fields stay exact."""
    nodes = np.array(
        [
            [0, 0, 0],
            [1.2, 0, 0],
            [1.0, 1.1, 0.1],
            [0, 0.9, 0],
            [0, 0, 1],
            [1.1, 0.1, 1.0],
            [1.3, 1.2, 1.2],
            [0.1, 1, 1.1],
        ],
        dtype=float,
    )
    mesh = ancf.Mesh.from_arrays("brick", nodes, np.arange(8)[None, :])
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e6, 0.3, 1.0), quadrature=6)
    # the trilinear volume by a fine tensor Gauss rule
    g, w = np.polynomial.legendre.leggauss(8)
    g, w = (g + 1) / 2, w / 2
    vol = 0.0
    c = np.array(
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
    )
    for a, wa in zip(g, w):
        for b, wb in zip(g, w):
            for d, wd in zip(g, w):
                p = np.array([a, b, d])
                dn = np.zeros((8, 3))
                for k in range(8):
                    f = [p[j] if c[k, j] else 1 - p[j] for j in range(3)]
                    df = [1 if c[k, j] else -1 for j in range(3)]
                    dn[k] = [df[0] * f[1] * f[2], f[0] * df[1] * f[2], f[0] * f[1] * df[2]]
                vol += wa * wb * wd * np.linalg.det(nodes.T @ dn)
    assert model.volume == pytest.approx(vol, rel=1e-10)
    A = np.array([[1.1, 0.2, 0.0], [0.0, 0.9, 0.1], [0.05, 0.0, 1.2]])
    e = mesh.reference_state().reshape(8, 4, 3) @ A.T
    e[:, 0, :] += (0.1, 0.2, 0.3)
    r, F = mesh.evaluate(0, (0.3, 0.6, 0.2), e.ravel())
    np.testing.assert_allclose(F, A, atol=1e-12)
    assert np.abs(model.internal_forces(mesh.reference_state())).max() < 1e-9


def test_curved_reference_is_stress_free():
    """A bar bent into a quarter arc through a map of the structure coordinates."""
    R, h = 1.0, 0.05
    mesh = ancf.Mesh.box((np.pi / 2 * R, h, h), (6, 1, 1), origin=(0, -h / 2, -h / 2))

    def arc(X):
        th = X[:, 0] / R
        rr = R - X[:, 1]
        x = np.stack([rr * np.cos(th), rr * np.sin(th), X[:, 2]], axis=1)
        J = np.zeros((len(X), 3, 3))
        J[:, 0, 0], J[:, 1, 0] = -rr / R * np.sin(th), rr / R * np.cos(th)
        J[:, 0, 1], J[:, 1, 1] = -np.cos(th), -np.sin(th)
        J[:, 2, 2] = 1.0
        return x, J

    curved = mesh.with_mapped_reference(arc)
    model = ancf.Model(curved, ancf.NeoHookean(1e6, 0.3, 1000.0))
    e0 = curved.reference_state()
    assert np.abs(model.internal_forces(e0)).max() < 1e-9
    assert abs(model.strain_energy(e0)) < 1e-12
    # the arc is interpolated by cubic Hermite segments of 15 degrees: volume error ~1e-5
    assert model.volume == pytest.approx(np.pi / 2 * R * h * h, rel=1e-4)
    r, _ = curved.evaluate(5, (1.0, 0.5, 0.5), e0)
    np.testing.assert_allclose(r, (0.0, R, 0.0), atol=1e-12)
    with pytest.raises(ancf.InputError, match=r"\(28, 3, 3\)"):
        mesh.with_mapped_reference(lambda X: (X, np.zeros((3, 3))))


def test_tet_mesh_validation_errors():
    nodes = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], dtype=float)
    ok = ancf.Mesh.from_arrays("ancf_tet", nodes, [[0, 1, 2, 3], [1, 2, 3, 4]])
    assert ok.n_elements == 2
    with pytest.raises(ancf.MeshError, match="element 1 is inverted"):
        ancf.Mesh.from_arrays("ancf_tet", nodes, [[0, 1, 2, 3], [1, 3, 2, 4]])
    flat = nodes.copy()
    flat[3] = (0.5, 0.5, 0.0)
    with pytest.raises(ancf.MeshError, match="element 0 is inverted or degenerate"):
        ancf.Mesh.from_arrays("tet4", flat[:4], [[0, 1, 2, 3]])
    with pytest.raises(ancf.MeshError, match="refers to node 7"):
        ancf.Mesh.from_arrays("tet4", nodes, [[0, 1, 2, 7]])
    with pytest.raises(ancf.MeshError, match="node 4 is not used"):
        ancf.Mesh.from_arrays("tet4", nodes, [[0, 1, 2, 3]])
    with pytest.raises(ancf.MeshError, match="element 0 has 8 nodes, a tet4 needs 4"):
        ancf.Mesh.from_arrays("tet4", nodes, [[0, 1, 2, 3, 4, 0, 1, 2]])
    with pytest.raises(ancf.InputError, match="tets_per_cell must be 5 or 6"):
        ancf.Mesh.box((1, 1, 1), (1, 1, 1), element="tet4", tets_per_cell=4)
    with pytest.raises(ancf.InputError, match="degree: 2 or 6"):
        ancf.Model(ok, ancf.SaintVenantKirchhoff(1e6, 0.3, 1.0), quadrature=4)


def test_mixed_kinds_in_one_mesh_are_rejected():
    """A mesh holds one kind: rows of different lengths (mixed hex/tet connectivity) fail."""
    nodes = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    with pytest.raises(ancf.InputError, match="2D integer array"):
        ancf.Mesh.from_arrays("tet4", nodes, [[0, 1, 2, 3], [0, 1, 2]])


@pytest.mark.parametrize("kind", ["brick", "ancf_tet", "tet4"])
def test_vtu_output_reads_back(tmp_path, kind):
    """ParaView output, read back with meshio (an independent reader): point and cell counts, the
    displacement field, the deformed positions."""
    meshio = pytest.importorskip("meshio")
    mesh = ancf.Mesh.box((1.0, 0.2, 0.2), (2, 1, 1), element=kind)
    e = mesh.reference_state().copy()
    dpn = mesh.dofs_per_node
    e[2::dpn] += 0.1 * mesh.nodes[:, 0] ** 2  # nodal positions lifted by 0.1 X1^2 (gradients kept)
    path = tmp_path / "state.vtu"
    mesh.write_vtu(path, e, subdivisions=3)
    m = meshio.read(path)
    if kind == "brick":
        assert m.cells[0].type == "hexahedron" and len(m.cells[0].data) == 2 * 27
        assert len(m.points) == 7 * 4 * 4  # the refined lattice: points shared between elements
    elif kind == "ancf_tet":
        assert m.cells[0].type == "tetra10" and len(m.cells[0].data) == 10
    else:
        assert m.cells[0].type == "tetra" and len(m.cells[0].data) == 10
    d = m.point_data["displacement"]
    ref = m.points - d  # the reference positions fill the box
    assert ref.min(axis=0) == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)
    assert ref.max(axis=0) == pytest.approx([1.0, 0.2, 0.2], abs=1e-12)
    assert abs(d[:, 2]).max() == pytest.approx(0.1, rel=1e-9)  # at the tip nodes X1 = 1
