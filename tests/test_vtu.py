"""VTU output read back by an independent reader (meshio): binary appended, zlib compressed,
one point per node of the subdivided mesh, and point fields whose values are known in closed
form for affine motions x = A X + b:

- displacement u = x - X = (A - I) X + b (for a rigid translation A = I: u = b everywhere);
- Green-Lagrange strain E = (A^T A - I) / 2, uniform (for a stretch A = diag(s): (s^2 - 1) / 2).

Every element kind reproduces affine fields exactly (the ANCF tetrahedra have linear precision),
so the tolerance is round-off (1e-12 relative to the unit-sized values)."""

import numpy as np
import pytest

import ancf

meshio = pytest.importorskip("meshio")


def affine_state(mesh, a, b):
    """The state of x = A X + b: positions A X_k + b, nodal gradients A r_Xj (columns of A for
    the straight reference)."""
    e0 = np.asarray(mesh.reference_state()).reshape(mesh.n_nodes, mesh.dofs_per_node)
    e = np.empty_like(e0)
    e[:, :3] = e0[:, :3] @ a.T + b
    for j in range(1, mesh.dofs_per_node // 3):
        e[:, 3 * j : 3 * j + 3] = e0[:, 3 * j : 3 * j + 3] @ a.T
    return e.ravel()


def read(mesh, e, path, n):
    mesh.write_vtu(path, e, subdivisions=n)
    head = path.read_bytes()[:400].decode(errors="replace")
    assert 'compressor="vtkZLibDataCompressor"' in head
    assert b'<AppendedData encoding="raw">' in path.read_bytes()
    return meshio.read(path)


def assert_distinct(points):
    """No two points of the file coincide (points are shared, not duplicated per element)."""
    scale = np.abs(points).max()
    keys = np.round(points / scale, 9)
    assert len(np.unique(keys, axis=0)) == len(points)


def check_affine(m, a, b, strain=True):
    pts = m.points
    u = m.point_data["displacement"]
    x_ref = pts - u
    np.testing.assert_allclose(u, x_ref @ (a - np.eye(3)).T + b, rtol=0, atol=1e-12)
    if strain:
        e_gl = 0.5 * (a.T @ a - np.eye(3))
        got = m.point_data["green_lagrange_strain"].reshape(-1, 3, 3)
        np.testing.assert_allclose(got, np.broadcast_to(e_gl, got.shape), rtol=0, atol=1e-12)


STRETCH = np.diag([1.2, 0.9, 1.05])
SHIFT = np.array([0.3, -0.2, 0.5])


@pytest.mark.parametrize("n", [1, 2, 4])
def test_brick_frames(tmp_path, n):
    """A 3 x 2 x 1 brick box subdivided n times: the refined lattice has (3n+1)(2n+1)(n+1)
    points and 6 n^3 hexahedra; a rigid translation and a uniform stretch give their fields."""
    mesh = ancf.Mesh.box((3.0, 2.0, 1.0), (3, 2, 1))
    for step, (a, b) in enumerate([(np.eye(3), SHIFT), (STRETCH, np.zeros(3)), (STRETCH, SHIFT)]):
        m = read(mesh, affine_state(mesh, a, b), tmp_path / f"frame_{step}.vtu", n)
        assert len(m.points) == (3 * n + 1) * (2 * n + 1) * (n + 1)
        assert [c.type for c in m.cells] == ["hexahedron"]
        assert len(m.cells[0].data) == 6 * n**3
        assert_distinct(m.points)
        elem = np.ravel(m.cell_data["element"][0])
        np.testing.assert_array_equal(np.bincount(elem), np.full(6, n**3))
        check_affine(m, a, b)
        if step == 0:  # rigid translation: u = b at every point, E = 0
            np.testing.assert_allclose(
                m.point_data["displacement"], np.broadcast_to(b, m.points.shape), atol=1e-12
            )


@pytest.mark.parametrize(
    "kind, cell_type, per_cell", [("ancf_tet", "tetra10", 10), ("tet4", "tetra", 4)]
)
def test_tet_frames(tmp_path, kind, cell_type, per_cell):
    """A 2 x 1 x 1 box of 5-tet cells (10 tets): 12 vertices, and for the ANCF tetrahedra (written
    as quadratic tets) one midpoint per distinct edge: 20 cube edges + 11 face diagonals (the
    central tet's edges; the parity split makes the shared face's diagonals agree) = 31, so 43."""
    mesh = ancf.Mesh.box((2.0, 1.0, 1.0), (2, 1, 1), element=kind)
    n_points = 43 if per_cell == 10 else 12
    for step, (a, b) in enumerate([(np.eye(3), SHIFT), (STRETCH, SHIFT)]):
        m = read(mesh, affine_state(mesh, a, b), tmp_path / f"tet_{step}.vtu", 4)
        assert len(m.points) == n_points
        assert [c.type for c in m.cells] == [cell_type]
        assert m.cells[0].data.shape == (10, per_cell)
        assert_distinct(m.points)
        check_affine(m, a, b)


def test_bad_subdivisions_name_the_argument(tmp_path, two_bricks):
    e = two_bricks.reference_state()
    with pytest.raises(ancf.AncfError, match=r"subdivisions must be in 1\.\.=64, got 0"):
        two_bricks.write_vtu(tmp_path / "x.vtu", e, subdivisions=0)
    with pytest.raises(ancf.AncfError, match="subdivisions must be in 1..=64, got 10000"):
        two_bricks.write_vtu(tmp_path / "x.vtu", e, subdivisions=10000)
