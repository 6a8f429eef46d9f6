"""VTU output read back by an independent reader (meshio): binary appended, zlib compressed,
one point per node of the subdivided mesh, and point fields whose values are known in closed
form for affine motions x = A X + b:

- displacement u = x - X = (A - I) X + b (for a rigid translation A = I: u = b everywhere);
- Green-Lagrange strain E = (A^T A - I) / 2, uniform (for a stretch A = diag(s): (s^2 - 1) / 2).

Every element kind reproduces affine fields exactly (the ANCF tetrahedra have linear precision),
so the tolerance is round-off (1e-12 relative to the unit-sized values)."""

from pathlib import Path

import numpy as np
import pytest

import ancf

DATA = Path(__file__).parent / "data"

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


# ---- the fields of a model's frame: velocity, and for a fluid pressure, J and D ------------

RHO, MU, K = 1000.0, 0.001, 1.0e6


def skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def rotation(axis, angle):
    """Rodrigues: the rotation by `angle` about the unit `axis`."""
    w = skew(np.asarray(axis, float) / np.linalg.norm(axis))
    return np.eye(3) + np.sin(angle) * w + (1.0 - np.cos(angle)) * w @ w


def model_frame(model, e, v, path, n=2):
    model.write_vtu(path, e, velocity=v, subdivisions=n)
    return meshio.read(path)


@pytest.mark.parametrize(
    "kind, form",
    [("brick", "penalty"), ("brick", "mixed"), ("hex8", "mixed_constant"), ("ancf_tet", "penalty")],
)
def test_fluid_fields_of_a_rigid_motion_with_dilation(tmp_path, kind, form):
    """x = s R X + b moving rigidly, v = W x + c (W skew): velocity W x + c at every point,
    D = sym(F' F^-1) = sym(W) = 0, J = s^3 and the pressure -k (s^3 - 1) (a uniform J: the
    law's pressure, and the mixed forms' projection of a constant is that constant)."""
    mesh = ancf.Mesh.box((2.0, 1.0, 1.0), (2, 1, 1), element=kind)
    fluid = ancf.NewtonianFluid(RHO, MU, K, incompressibility=form)
    model = ancf.Model(mesh, fluid)
    s, b = 1.001, SHIFT
    a = s * rotation([1.0, 2.0, 0.5], 0.7)
    w, c = skew([0.3, -1.1, 0.4]), np.array([0.2, 0.0, -0.5])
    e = affine_state(mesh, a, b)
    v = affine_state(mesh, w @ a, w @ b + c)  # r' = W (A X + b) + c, gradient rates W A
    m = model_frame(model, e, v, tmp_path / "rigid.vtu")
    pd = m.point_data
    assert {"displacement", "velocity", "green_lagrange_strain", "pressure", "J", "D"} <= set(pd)
    np.testing.assert_allclose(pd["velocity"], m.points @ w.T + c, rtol=0, atol=1e-12)
    assert pd["D"].reshape(-1, 9).shape == (len(m.points), 9)
    np.testing.assert_allclose(pd["D"], 0.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pd["J"], s**3, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pd["pressure"], -K * (s**3 - 1.0), rtol=1e-9, atol=1e-6)


def test_rate_of_deformation_of_a_stretch_rate(tmp_path):
    """F = diag(s), F' = diag(s'): D = diag(s' / s), the symmetric 3 x 3 tensor as 9 components
    (row-major); the solid's frame has the velocity but no fluid fields."""
    mesh = ancf.Mesh.box((2.0, 1.0, 1.0), (2, 1, 1))
    st, rate = np.array([1.2, 0.9, 1.05]), np.array([0.3, -0.2, 0.1])
    e, v = affine_state(mesh, np.diag(st), SHIFT), affine_state(mesh, np.diag(rate), np.zeros(3))
    fluid = ancf.Model(mesh, ancf.NewtonianFluid(RHO, MU, K))
    d = model_frame(fluid, e, v, tmp_path / "rate.vtu").point_data["D"].reshape(-1, 3, 3)
    np.testing.assert_allclose(d, np.broadcast_to(np.diag(rate / st), d.shape), atol=1e-12)
    solid = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e7, 0.3, 1000.0))
    pd = model_frame(solid, e, v, tmp_path / "solid.vtu").point_data
    assert set(pd) == {"displacement", "velocity", "green_lagrange_strain"}
    # without a velocity: no velocity and no D, the fluid's pressure and J still
    fluid.write_vtu(tmp_path / "still.vtu", e)
    assert set(meshio.read(tmp_path / "still.vtu").point_data) == {
        "displacement",
        "green_lagrange_strain",
        "pressure",
        "J",
    }


HYDROSTATIC = (DATA / "hydrostatic_bricks.toml").read_text()


def test_run_frames_of_a_fluid_at_rest_are_hydrostatic(tmp_path):
    """A water column at rest in the open tank (Scene.run's frames, as `ancf run` writes them):
    p = rho g (h - X3) at every point of the last frame (the cubic brick represents the
    hydrostatic state exactly), J = 1 - p / k, velocity and D zero (what is left of the
    settling motion), within 1e-5 of rho g h and its velocity scale."""
    out = tmp_path / "run"
    ancf.Scene.from_toml(HYDROSTATIC).run(out_dir=str(out))
    frames = sorted((out / "vtu").glob("frame_*.vtu"))
    assert [f.name for f in frames] == [f"frame_{s:06d}.vtu" for s in (0, 100, 200)]
    m = meshio.read(frames[-1])
    pd = m.point_data
    x3 = (m.points - pd["displacement"])[:, 2]
    pg = RHO * 9.81 * 1.0
    # meshio reads a one-component array as (n, 1)
    p, j = np.ravel(pd["pressure"]), np.ravel(pd["J"])
    np.testing.assert_allclose(p, pg * (1.0 - x3), rtol=0, atol=1e-5 * pg)
    np.testing.assert_allclose(j, 1.0 - p / K, rtol=0, atol=1e-12)
    v_scale = 9.81 * 0.01  # g dt
    assert np.abs(pd["velocity"]).max() < 1e-5 * v_scale
    assert np.abs(pd["D"]).max() < 1e-5 * v_scale
    # the first frame is the reference state: no pressure, J = 1
    m0 = meshio.read(frames[0])
    np.testing.assert_allclose(np.ravel(m0.point_data["J"]), 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.ravel(m0.point_data["pressure"]), 0.0, rtol=0, atol=1e-9)


def _readme_section(title):
    import pathlib

    text = (pathlib.Path(__file__).resolve().parent.parent / "README.md").read_text()
    start = text.index(f"## {title}")
    end = text.find("\n## ", start + 1)
    return text[start : end if end > 0 else None]


def test_the_readme_lists_exactly_the_fields_and_statuses_a_run_writes(tmp_path):
    """The README's "What a run writes" names the VTU point fields of a fluid run's frame and
    the status words: both lists are read from the README and compared with what the code
    writes (the frame's point data, the status vocabulary of ``ancf.Status``), so a field or a
    word added, renamed or dropped on either side fails here."""
    import re

    section = _readme_section("What a run writes")
    vtu_part = section[section.index("series.pvd") : section.index("summary.json")]
    listed = set(re.findall(r"`([A-Za-z_]+)`", vtu_part)) - {"series.pvd"}
    out = tmp_path / "run"
    ancf.Scene.from_toml(HYDROSTATIC).run(out_dir=str(out))
    frame = sorted((out / "vtu").glob("frame_*.vtu"))[-1]
    written = set(meshio.read(frame).point_data)
    assert listed == written, (listed, written)

    status_part = section[section.index("`status`") :]
    words = tuple(re.findall(r"`([a-z]+ed)`", status_part))
    from ancf._status import WORDS

    assert words == WORDS, words
