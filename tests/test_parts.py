"""Models of several parts from Python (issue 20): ``ancf.Part``, ``Model.from_parts``, ties and
joints of ``Constraints.for_model``, and the gmsh import of a file of hexahedra and tetrahedra
(``ancf.io.read_model``), checked against bar theory and against the one-part model.

Bimaterial bar (E1 | E2 in series, nu = 0, axial pull): the exact solution is a strain
``F / (E_i A)`` on each side, which the bricks represent exactly, so with the interface tie
(positions and in-plane gradients equal, ``r_X1`` free on each side) the elongation is
``F L1 / (E1 A) + F L2 / (E2 A)`` to round-off; the full tie forces one ``r_X1`` at the shared
nodes and is wrong by 4.0e-2 with one element per side (crates/ancf-core/tests/parts.rs measures
the same).
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import ancf

A_SIDE = 0.1


def _svk(e: float):
    return ancf.SaintVenantKirchhoff(e, 0.0, 1000.0)


def _brick(name, size, cells, origin, e, element="brick"):
    mesh = ancf.Mesh.box(size, cells, element, origin)
    return ancf.Part(mesh, _svk(e), name=name)


def _bar(e1=1e7, e2=4e7, l1=0.5, l2=0.5):
    s = (A_SIDE, A_SIDE)
    return ancf.Model.from_parts(
        [
            _brick("soft", (l1, *s), (1, 1, 1), (0.0, 0.0, 0.0), e1),
            _brick("stiff", (l2, *s), (1, 1, 1), (l1, 0.0, 0.0), e2),
        ]
    )


def _clamp_root(model, c):
    """Hold the positions and the lateral gradients r_X2, r_X3 of the nodes on X1 = 0 (r_X1
    free: the root's axial strain is not pinned), as tests/parts.rs does."""
    for part in model.parts:
        mesh = model.part_mesh(part)
        try:
            nodes = mesh.nodes_on_plane(0, 0.0)
        except ancf.InputError:
            continue  # a part with no node on the plane
        start = model.part_dofs(part).start
        c.fix_dofs([start + 12 * n + k for n in nodes for k in range(12) if not 3 <= k < 6])


def _point(model, part, x, e):
    mesh = model.part_mesh(part)
    element, xi = mesh.locate(x)
    r, _ = mesh.evaluate(element, xi, e[model.part_dofs(part)])
    return r


def _bar_elongation(kind):
    l1, l2, e1, e2 = 0.5, 0.5, 1e7, 4e7
    model = _bar(e1, e2, l1, l2)
    c = ancf.Constraints.for_model(model, "soft")
    _clamp_root(model, c)
    pairs = c.tie(model, "soft", "stiff", kind=kind)
    assert pairs.shape == (4, 2) and pairs.dtype.kind == "i"
    area = A_SIDE * A_SIDE
    f = 1e-3  # N: strain 1e-8, geometric nonlinearity ~1e-8 relative
    forces = model.traction_forces(0, l1 + l2, (f / area, 0.0, 0.0))
    e = model.solve_static([], forces=forces, constraints=c)
    tip = _point(model, "stiff", (l1 + l2, A_SIDE / 2, A_SIDE / 2), e)
    exact = f * l1 / (e1 * area) + f * l2 / (e2 * area)
    return (tip[0] - (l1 + l2) - exact) / exact


def test_bimaterial_bar_interface_tie_exact_full_tie_wrong():
    """Acceptance 1 from Python: the interface tie gives the series elongation to 1e-6 (the
    Rust test measures 2.4e-8), the full 12-coordinate tie is wrong by more than 1e-2 (4.0e-2)."""
    rel = _bar_elongation("interface")
    assert abs(rel) < 1e-6, rel
    rel_full = _bar_elongation("full")
    assert abs(rel_full) > 1e-2, rel_full


def test_one_part_from_parts_is_model_bit_for_bit():
    """Model.from_parts([Part(mesh, material)]) is Model(mesh, material): forces, tangent, mass
    and gravity to the bit (the Part conversion is the Model's)."""
    mesh = ancf.Mesh.box((1.0, 0.2, 0.1), (2, 1, 1))
    mat = ancf.NeoHookean(1e6, 0.3, 1000.0)
    for q in (None, 3):
        a = ancf.Model(mesh, mat, q)
        b = ancf.Model.from_parts([ancf.Part(mesh, mat, name="only", quadrature=q)])
        assert b.parts == ["only"] and b.n_parts == 1 and a.parts == [""]
        e = mesh.reference_state() + 1e-3 * np.sin(np.arange(mesh.n_dofs))
        for f in ("internal_forces", "strain_energy"):
            assert np.array_equal(getattr(a, f)(e), getattr(b, f)(e)), f
        assert np.array_equal(a.tangent_stiffness(e).data, b.tangent_stiffness(e).data)
        assert np.array_equal(a.mass_matrix().data, b.mass_matrix().data)
        g = (0.0, 0.0, -9.81)
        assert np.array_equal(a.gravity_forces(g), b.gravity_forces(g))
        assert b.mesh is mesh and b.part_dofs(0) == slice(0, mesh.n_dofs)


def test_parts_ranges_and_meshes():
    """part_dofs / part_nodes side by side in the parts' order, by name or index."""
    model = _bar()
    n = model.part_mesh("soft").n_dofs
    assert model.parts == ["soft", "stiff"] and model.n_parts == 2
    assert model.part_dofs("soft") == slice(0, n) == model.part_dofs(0)
    assert model.part_dofs("stiff") == slice(n, model.n_dofs) == model.part_dofs(1)
    assert model.part_nodes("stiff") == range(8, 16) and model.n_nodes == 16
    np.testing.assert_array_equal(
        model.part_mesh("stiff").nodes[:, 0].min(), 0.5
    )  # the stiff part's own mesh
    # the model's reference state is the parts' side by side: no force there
    ref = np.concatenate([model.part_mesh(p).reference_state() for p in model.parts])
    assert np.abs(model.internal_forces(ref)).max() < 1e-9


def test_errors_name_the_part_and_the_argument():
    model = _bar()
    with pytest.raises(ancf.InputError, match=r"no part named \"nope\".*\"soft\", \"stiff\""):
        model.part_dofs("nope")
    with pytest.raises(ancf.InputError, match=r"part 2 does not exist .*2 parts"):
        model.part_mesh(2)
    with pytest.raises(ancf.InputError, match=r"parts 0 and 1 are both named \"a\""):
        ancf.Model.from_parts(
            [
                _brick("a", (0.5, 0.1, 0.1), (1, 1, 1), (0.0, 0.0, 0.0), 1e7),
                _brick("a", (0.5, 0.1, 0.1), (1, 1, 1), (0.5, 0.0, 0.0), 1e7),
            ]
        )
    with pytest.raises(TypeError, match=r"parts\[1\] must be an ancf.Part"):
        ancf.Model.from_parts([_brick("a", (1, 1, 1), (1, 1, 1), (0, 0, 0), 1e7), "b"])
    c = ancf.Constraints.for_model(model)
    bad_kind = r"kind must be \"interface\" or \"full\", got \"glue\""
    with pytest.raises(ancf.InputError, match=bad_kind):
        c.tie(model, "soft", "stiff", kind="glue")
    with pytest.raises(ancf.InputError, match=r"kind must be \"spherical\" or \"fixed\""):
        c.join(model, "soft", "stiff", (0.5, 0.05, 0.05), kind="hinge")
    with pytest.raises(ancf.InputError, match=r"b: the model has no part named \"x\""):
        c.tie(model, "soft", "x")
    assert c.n_rows == 0  # a refused call adds no rows
    apart = ancf.Model.from_parts(
        [
            _brick("left", (0.5, 0.1, 0.1), (1, 1, 1), (0.0, 0.0, 0.0), 1e7),
            _brick("right", (0.5, 0.1, 0.1), (1, 1, 1), (0.6, 0.0, 0.0), 1e7),
        ]
    )
    with pytest.raises(ancf.InputError, match=r"\"left\" and \"right\" share no face"):
        ancf.Constraints.for_model(apart).tie(apart, "left", "right")
    # constraints of a mesh, or of another model, on a model of several parts
    other = _bar()
    with pytest.raises(ancf.InputError, match="built for another model"):
        c.tie(other, 0, 1)
    with pytest.raises(ancf.InputError, match=r"Constraints.for_model"):
        model.solve_static([0], constraints=ancf.Constraints(model.part_mesh(0)))
    with pytest.raises(ancf.InputError, match="n_quadrature_points: the model has 2 parts"):
        getattr(model._inner, "n_quadrature_points")  # noqa: B009 (the getter raises)
    with pytest.raises(ancf.InputError, match="Model.mesh: the model has 2 parts"):
        getattr(model, "mesh")  # noqa: B009 (the property raises)
    with pytest.raises(ancf.InputError, match=r"clamped_nodes: node 99 does not exist"):
        model.simulate(1e-3, 1e-3, clamped_nodes=[99])


def test_join_and_global_clamps_dynamics(tmp_path):
    """Two bars end to end joined by a fixed joint at the shared end point, clamped by global
    node numbers, under gravity: the probes of each part follow their part's state, and the
    joint's point moves together in both parts; write_vtu writes one file per part."""
    model = _bar(1e6, 4e6)
    c = ancf.Constraints.for_model(model)
    assert c.join(model, "soft", "stiff", (0.5, 0.05, 0.05), kind="fixed") == 12
    root = [model.part_nodes("soft")[n] for n in model.part_mesh("soft").nodes_on_plane(0, 0.0)]
    tip = (1.0, 0.05, 0.05)
    joint = (0.5, 0.05, 0.05)
    seen = []
    out = model.simulate(
        4e-3,
        1e-3,
        clamped_nodes=root,
        constraints=c,
        gravity=(0.0, 0.0, -9.81),
        probes=[tip, joint],
        callback=lambda info: seen.append((info["kinetic"], info["violation"], info["newton"])),
    )
    assert out["status"] == "finished"
    # the callback's values are the series' (after the probes' columns)
    assert seen == list(zip(out["kinetic"], out["violation"], out["newton"]))
    assert out["kinetic"][-1] > 0
    e = out["state"]
    np.testing.assert_allclose(out["probes"][-1, 0], _point(model, "stiff", tip, e), rtol=0, atol=0)
    a, b = _point(model, "soft", joint, e), _point(model, "stiff", joint, e)
    assert np.abs(a - b).max() <= 1e-12 * np.abs(a).max()
    assert out["probes"][-1, 0, 2] < 0.05 - 1e-7  # it fell
    model.write_vtu(tmp_path / "frame.vtu", e)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frame.soft.vtu", "frame.stiff.vtu"]
    try:
        import meshio
    except ImportError:
        return
    # each file holds its part: the stiff part's points span x in [0.5, 1] and fell with it
    stiff = meshio.read(tmp_path / "frame.stiff.vtu")
    ref = stiff.points - stiff.point_data["displacement"]
    assert ref[:, 0].min() == pytest.approx(0.5) and ref[:, 0].max() == pytest.approx(1.0)
    assert stiff.point_data["displacement"][:, 2].min() < -1e-7


def test_equate_across_is_the_fixed_joint():
    """Position and the three gradients equated across the parts at a point are the fixed
    joint's rows: the same elimination (B to the bit)."""
    model = _bar()
    x = (0.5, 0.05, 0.05)
    joint = ancf.Constraints.for_model(model)
    assert joint.join(model, 0, 1, x, kind="fixed") == 12
    across = ancf.Constraints.for_model(model)
    assert across.equate_across(model, "soft", 0, "stiff", 0, x) == 3
    assert across.equate_across(model, "soft", 0, "stiff", 0, x, quantity="gradient") == 9
    a, b = joint.reduce(), across.reduce()
    assert (a.n_reduced, a.rank) == (b.n_reduced, b.rank) == (model.n_dofs - 12, 12)
    assert (a.B != b.B).nnz == 0
    with pytest.raises(ancf.InputError, match=r"quantity must be .*got \"strain\""):
        across.equate_across(model, 0, 0, 1, 0, x, quantity="strain")
    with pytest.raises(ancf.InputError, match=r"a: the model has no part named \"x\""):
        across.equate_across(model, "x", 0, 1, 0, x)


# --- gmsh import of hexahedra and tetrahedra ---------------------------------------------------

#: The 6 tetrahedra of a cube (corners numbered i + 2 j + 4 k), around the diagonal 0-7 (Kuhn):
#: neighbouring cubes split their shared face along the same diagonal.
_KUHN = [(0, 1, 3, 7), (0, 3, 2, 7), (0, 2, 6, 7), (0, 6, 4, 7), (0, 4, 5, 7), (0, 5, 1, 7)]


def _mixed_file(path, n=2):
    """A hex block [0,1]^3 of n^3 hexahedra and a tet block [1,2]x[0,1]^2 of 6 n^3 tetrahedra
    sharing the points on x = 1, written by meshio as gmsh 2.2."""
    meshio = pytest.importorskip("meshio")
    g = np.linspace(0.0, 1.0, n + 1)
    gx = np.linspace(0.0, 2.0, 2 * n + 1)
    points = np.array([(x, y, z) for z in g for y in g for x in gx])
    nx = 2 * n + 1

    def pid(i, j, k):
        return i + nx * (j + (n + 1) * k)

    hexes, tets = [], []
    for k in range(n):
        for j in range(n):
            for i in range(2 * n):
                c = [pid(i + a, j + b, k + d) for d in (0, 1) for b in (0, 1) for a in (0, 1)]
                if i < n:
                    # meshio's (VTK's) hexahedron: the bottom face counterclockwise, then the top
                    hexes.append([c[0], c[1], c[3], c[2], c[4], c[5], c[7], c[6]])
                    continue
                for t in _KUHN:
                    tet = [c[v] for v in t]
                    p = points[tet]
                    if np.linalg.det(p[1:] - p[0]) < 0:
                        tet[1], tet[2] = tet[2], tet[1]
                    tets.append(tet)
    tags = [np.ones(len(hexes), int), np.full(len(tets), 2)]  # gmsh's tags (meshio warns without)
    mesh = meshio.Mesh(
        points,
        [("hexahedron", np.array(hexes)), ("tetra", np.array(tets))],
        cell_data={"gmsh:physical": tags, "gmsh:geometrical": tags},
    )
    meshio.write(path, mesh, file_format="gmsh22", binary=False)
    return path


@pytest.mark.parametrize(("hex_element", "tet_element"), [("brick", "ancf_tet"), ("hex8", "tet4")])
def test_mixed_gmsh_file_imports_runs_and_stays_continuous(tmp_path, hex_element, tet_element):
    """Acceptance 5: a hex block and a tet block sharing the face x = 1 import as two parts,
    tied at the 9 shared nodes; clamped at x = 0 and pulled at x = 2 the tied nodes' positions
    agree to round-off (the ANCF pair ties the in-plane gradients too, tet4 / hex8 positions
    only), and the interface moved."""
    path = _mixed_file(tmp_path / "mixed.msh")
    with pytest.raises(ancf.MeshError, match="read_parts or read_model"):
        ancf.Mesh.from_file(path)
    mat = ancf.NeoHookean(1e6, 0.3, 1000.0)
    model, c, ties = ancf.io.read_model(
        path, {"hex": mat, "tet": mat}, hex_element=hex_element, tet_element=tet_element
    )
    assert model.parts == ["hex", "tet"]
    pairs = ties[("hex", "tet")]
    assert pairs.shape == (9, 2)
    hex_mesh, tet_mesh = model.part_mesh("hex"), model.part_mesh("tet")
    assert (hex_mesh.kind, tet_mesh.kind) == (hex_element, tet_element)
    assert (hex_mesh.n_elements, tet_mesh.n_elements) == (8, 48)
    np.testing.assert_array_equal(hex_mesh.nodes[pairs[:, 0]], tet_mesh.nodes[pairs[:, 1]])
    per_node = 3 if hex_element == "hex8" else 3 + 3 * 2  # positions, in-plane gradients
    assert c.n_rows == 9 * per_node
    root = [model.part_nodes("hex")[n] for n in hex_mesh.nodes_on_plane(0, 0.0)]
    pull = model.traction_forces(0, 2.0, (2e4, 0.0, 0.0))  # the tet part's end: strain ~2 %
    e = model.solve_static(root, forces=pull, constraints=c, load_steps=2)

    def positions(part, nodes):
        mesh = model.part_mesh(part)
        ep = e[model.part_dofs(part)].reshape(mesh.n_nodes, mesh.dofs_per_node)
        return ep[nodes, :3]

    ra, rb = positions("hex", pairs[:, 0]), positions("tet", pairs[:, 1])
    assert np.abs(ra - rb).max() <= 1e-12 * np.abs(ra).max()
    moved = ra[:, 0] - hex_mesh.nodes[pairs[:, 0], 0]
    assert moved.min() > 5e-3, moved  # the hex block stretched (about 2 %)


def test_mixed_model_threads_give_identical_bits(tmp_path):
    """The mixed hex/tet model's short dynamic run under gravity (every output array, by name)
    and its tangent at the end, the same bits with 1 and 2 threads."""
    path = _mixed_file(tmp_path / "mixed.msh")
    script = tmp_path / "run.py"
    script.write_text(
        "import sys, ancf, numpy as np\n"
        "model, c, _ = ancf.io.read_model(sys.argv[1], ancf.NeoHookean(1e6, 0.3, 1000.0))\n"
        "root = [model.part_nodes('hex')[n]\n"
        "        for n in model.part_mesh('hex').nodes_on_plane(0, 0.0)]\n"
        "out = model.simulate(4e-3, 1e-3, clamped_nodes=root, constraints=c,\n"
        "                     gravity=(0, 0, -9.81), probes=[(2.0, 0.5, 0.5)])\n"
        "arrays = {k: v for k, v in out.items() if isinstance(v, np.ndarray)}\n"
        "np.savez(sys.argv[2], tangent=model.tangent_stiffness(out['state']).data, **arrays)\n"
    )

    def arrays(threads: str) -> dict:
        saved = tmp_path / f"threads{threads}.npz"
        env = {**os.environ, "RAYON_NUM_THREADS": threads}
        subprocess.run([sys.executable, str(script), str(path), str(saved)], env=env, check=True)
        with np.load(saved) as z:
            return {k: z[k] for k in z.files}

    one, two = arrays("1"), arrays("2")
    assert {"tangent", "state", "probes", "kinetic"} <= one.keys() == two.keys()
    assert all(one[k].tobytes() == two[k].tobytes() for k in one), [
        k for k in one if one[k].tobytes() != two[k].tobytes()
    ]


# --- probes of every kind on a model of several parts (Model.probe) ----------------------------

_PROBED_BAR = """
[[part]]
name = "soft"
mesh = { element = "brick", size = [0.5, 0.1, 0.1], cells = [2, 1, 1] }
[part.material]
model = "saint_venant_kirchhoff"
young_modulus = 1.0e6
poisson_ratio = 0.0
density = 1000.0

[[part]]
name = "stiff"
mesh = { element = "brick", size = [0.5, 0.1, 0.1], cells = [2, 1, 1], origin = [0.5, 0.0, 0.0] }
[part.material]
model = "saint_venant_kirchhoff"
young_modulus = 4.0e6
poisson_ratio = 0.0
density = 3000.0

[[tie]]
parts = ["soft", "stiff"]
kind = "interface"

[[clamp]]
axis = 0
value = 0.0

[loads]
gravity = [0.0, 0.0, -9.81]

[dynamics]
t_end = 0.01
dt = 1e-3

[output]
vtu_every = 0

[[probe]]
name = "tip"
kind = "position"
point = [1.0, 0.05, 0.05]

[[probe]]
name = "s"
kind = "strain"
point = [0.8, 0.02, 0.07]

[[probe]]
name = "g"
kind = "gradient_jump"
point = [0.75, 0.05, 0.05]
part = "stiff"

[[probe]]
name = "j"
kind = "position"
point = [0.5, 0.05, 0.05]
part = "stiff"

[[probe]]
name = "c"
kind = "mass_centre"
"""


def _probed_bar_model():
    """The scene's model from Python: the same parts (meshes and materials)."""
    svk = ancf.SaintVenantKirchhoff
    return ancf.Model.from_parts(
        [
            ancf.Part(
                ancf.Mesh.box((0.5, 0.1, 0.1), (2, 1, 1)), svk(1e6, 0.0, 1000.0), name="soft"
            ),
            ancf.Part(
                ancf.Mesh.box((0.5, 0.1, 0.1), (2, 1, 1), "brick", (0.5, 0.0, 0.0)),
                svk(4e6, 0.0, 3000.0),
                name="stiff",
            ),
        ]
    )


def test_model_probe_reads_the_scene_probes_of_a_model_of_parts():
    """Model.probe on the rows' states of a [[part]] scene run gives that run's probe columns
    to the bit (the same core location and evaluation): a position in the part holding the
    point, a strain, a gradient jump inside part "stiff", a point on the interface read in the
    part named, the whole model's mass centre (its position half)."""
    out = ancf.Scene.from_toml(_PROBED_BAR).run(states=True)
    assert out["status"] == "finished"
    states = out["states"]
    model = _probed_bar_model()
    assert states.shape == (len(out["t"]), model.n_dofs)
    cases = [
        ("tip", "position", (1.0, 0.05, 0.05), None, ("x", "y", "z")),
        ("s", "strain", (0.8, 0.02, 0.07), None, ("E11", "E22", "E33")),
        (
            "g",
            "gradient_jump",
            (0.75, 0.05, 0.05),
            "stiff",
            [f"dF{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)],
        ),
        ("j", "position", (0.5, 0.05, 0.05), "stiff", ("x", "y", "z")),
    ]
    for name, kind, point, part, cols in cases:
        got = model.probe(states, kind, point, part=part)
        want = np.stack([out[f"{name}_{c}"] for c in cols], axis=1)
        assert got.shape == want.shape, name
        np.testing.assert_array_equal(got, want, err_msg=name)
    got = model.probe(states, "mass_centre")
    want = np.stack([out[f"c_{c}"] for c in "xyz"], axis=1)
    np.testing.assert_array_equal(got[:, :3], want)
    assert np.isnan(got[:, 3:]).all()  # no velocity given: its half is NaN
    # the tip fell under gravity; the strain is not zero; the jump inside the stiff part is
    # not zero either (no curvature conditions there), so the checks above compare something
    assert out["tip_z"][-1] < 0.05 - 1e-8
    assert np.abs(got[-1, :3] - (0.625, 0.05, 0.05)).max() > 0
    assert np.abs(model.probe(states[-1], "gradient_jump", (0.75, 0.05, 0.05))).max() > 0


def test_model_probe_kinds_against_theory():
    """Under the homogeneous stretch x = diag(l) X + t with the translation velocity u on both
    parts (exact for the bricks): position diag(l) X + t in either part, strains (l^2 - 1) / 2,
    no gradient jump, velocity u, the mass centre diag(l) X_c + t with X_c the mass-weighted
    centre of the parts (densities 1000 and 3000: X_c1 = 0.625) and velocity u; a fluid part's
    J = l1 l2 l3 and penalty pressure -k (J - 1)."""
    model = _probed_bar_model()
    lam, t, u = np.array([1.1, 0.9, 1.2]), np.array([0.3, -0.2, 0.1]), np.array([1.0, 2.0, -3.0])
    e = np.concatenate([model.part_mesh(p).reference_state() for p in model.parts])
    nodes = e.reshape(-1, 12)
    nodes[:, :3] = nodes[:, :3] * lam + t
    for i in range(3):
        nodes[:, 3 * (i + 1) : 3 * (i + 2)] *= lam  # the gradient columns r_Xi = l_i e_i
    v = np.zeros_like(e).reshape(-1, 12)
    v[:, :3] = u
    v = v.ravel()
    x = np.array([0.5, 0.05, 0.05])  # on the interface: in both parts
    for part in ("soft", "stiff", None):
        np.testing.assert_allclose(
            model.probe(e, "position", x, part=part), lam * x + t, atol=1e-14
        )
    np.testing.assert_allclose(
        model.probe(e, "strain", (0.3, 0.01, 0.09)), (lam**2 - 1) / 2, atol=1e-14
    )
    assert np.abs(model.probe(e, "gradient_jump", (0.25, 0.05, 0.05))).max() < 1e-14
    np.testing.assert_allclose(model.probe(e, "velocity", x, velocity=v), u, atol=1e-14)
    xc = np.array([0.625, 0.05, 0.05])
    both = model.probe(np.stack([e, e]), "mass_centre", velocity=np.stack([v, v]))
    assert both.shape == (2, 6)
    np.testing.assert_allclose(both[1], np.concatenate([lam * xc + t, u]), atol=1e-13)
    # a fluid part: J and the penalty pressure
    k = 2e6
    fluid = ancf.Model.from_parts(
        [
            ancf.Part(
                ancf.Mesh.box((0.5, 0.1, 0.1), (1, 1, 1)),
                ancf.NeoHookean(1e6, 0.3, 1000.0),
                name="wall",
            ),
            ancf.Part(
                ancf.Mesh.box((0.5, 0.1, 0.1), (1, 1, 1), "brick", (0.5, 0.0, 0.0)),
                ancf.NewtonianFluid(1000.0, 1e-3, k),
                name="water",
            ),
        ]
    )
    ef = np.concatenate([fluid.part_mesh(p).reference_state() for p in fluid.parts]).reshape(-1, 12)
    for i in range(3):
        ef[:, 3 * (i + 1) : 3 * (i + 2)] *= lam
    ef[:, :3] *= lam
    jp = fluid.probe(ef.ravel(), "pressure", (0.7, 0.05, 0.05))
    np.testing.assert_allclose(jp, (lam.prod(), -k * (lam.prod() - 1)), rtol=1e-13)


def test_model_probe_errors_name_the_argument():
    model = _probed_bar_model()
    e = np.concatenate([model.part_mesh(p).reference_state() for p in model.parts])
    with pytest.raises(ancf.InputError, match=r"kind must be one of .*got \"stress\""):
        model.probe(e, "stress", (0.1, 0.05, 0.05))
    with pytest.raises(ancf.InputError, match=r"kind: a \"body\" probe"):
        model.probe(e, "body", (0.1, 0.05, 0.05))
    with pytest.raises(ancf.InputError, match=r"point: \[2\.0, 0\.05, 0\.05\] lies in no part"):
        model.probe(e, "position", (2.0, 0.05, 0.05))
    with pytest.raises(ancf.InputError, match=r"part: the model has no part named \"x\""):
        model.probe(e, "position", (0.1, 0.05, 0.05), part="x")
    with pytest.raises(ancf.InputError, match=r"point"):
        model.probe(e, "position", (0.9, 0.05, 0.05), part="soft")  # not in that part
    with pytest.raises(ancf.InputError, match=r"velocity: required for a \"velocity\" probe"):
        model.probe(e, "velocity", (0.1, 0.05, 0.05))
    with pytest.raises(
        ancf.InputError, match=r"e must have shape \(288,\) or \(k, 288\), got \[287\]"
    ):
        model.probe(e[:-1], "position", (0.1, 0.05, 0.05))
    with pytest.raises(ancf.InputError, match=r"velocity must have as many rows as e"):
        model.probe(np.stack([e, e]), "velocity", (0.1, 0.05, 0.05), velocity=np.stack([e]))
    with pytest.raises(ancf.InputError, match=r"pressure probe needs a fluid"):
        model.probe(e, "pressure", (0.1, 0.05, 0.05))
    with pytest.raises(ancf.InputError, match=r"point.*required"):
        model.probe(e, "strain")


# --- a rigid body joined to a part (Model.simulate(bodies=..., joints=...)) --------------------

_BODY = """
[[body]]
name = "ball"
mass = 0.5
inertia = [2.0e-3, 2.5e-3, 3.0e-3]
position = [1.1, 0.05, 0.0]

[[joint]]
kind = "spherical"
body = "ball"
to = "stiff"
point = [1.0, 0.05, 0.05]
"""


def test_body_joined_to_a_part_is_the_scenes():
    """A ball (mass 0.5 kg, off the bar's axis) on a spherical joint to the tip of part
    "stiff" of the tied, clamped bar under gravity: Model.simulate with ancf.Body / ancf.Joint
    follows the [[part]] + [[body]] + [[joint]] scene run to the bit (the same core system and
    elimination): the states (the model's coordinates and the body's 12) at every step; the
    joint holds (the body point and the tip coincide)."""
    text = _PROBED_BAR.replace("t_end = 0.01", "t_end = 0.02\nrho_inf = 0.8\ntolerance = 1e-12")
    out = ancf.Scene.from_toml(text + _BODY).run(states=True)
    assert out["status"] == "finished"
    model = _probed_bar_model()
    c = ancf.Constraints.for_model(model)
    c.tie(model, "soft", "stiff")
    root = [model.part_nodes("soft")[n] for n in model.part_mesh("soft").nodes_on_plane(0, 0.0)]
    ball = ancf.Body(0.5, (2e-3, 2.5e-3, 3e-3), (1.1, 0.05, 0.0), name="ball")
    tip = (1.0, 0.05, 0.05)
    py = model.simulate(
        0.02,
        1e-3,
        clamped_nodes=root,
        constraints=c,
        gravity=(0.0, 0.0, -9.81),
        rho_inf=0.8,
        tolerance=1e-12,
        bodies=[ball],
        joints=[ancf.Joint("spherical", ball, tip, part="stiff")],
        states_every=1,
        probes=[tip],
    )
    assert py["status"] == "finished"
    n = model.n_dofs
    assert py["state"].shape == out["state"].shape == (n + 12,)
    # the scene's rows are the Python run's steps (same times)
    rows = np.searchsorted(py["states_t"], out["t"])
    np.testing.assert_allclose(py["states_t"][rows], out["t"], rtol=0, atol=1e-15)
    # the same rows in the same order (constraints, clamps, then the joint): to the bit
    np.testing.assert_array_equal(py["states"][rows], out["states"])
    # it moved: the ball fell and the tip with it
    body = py["state"][n:]
    assert body[2] < -1e-5, body[:3]
    # the joint: the body point s = R^T (x - p) at the tip's position
    s = ball.orientation.T @ (np.asarray(tip) - ball.position)
    u = body[3:].reshape(3, 3)  # rows u1, u2, u3 (the body axes in world coordinates)
    joint = body[:3] + s @ u
    np.testing.assert_allclose(joint, py["probes"][-1, 0], rtol=0, atol=1e-10)
    np.testing.assert_array_equal(py["probes"][rows, 0, 2], out["tip_z"])


def test_body_and_joint_errors_name_the_argument():
    model = _probed_bar_model()
    ball = ancf.Body(0.5, (1e-3, 1e-3, 1e-3), (1.1, 0.05, 0.05))
    run = lambda joints, bodies=(ball,): model.simulate(  # noqa: E731
        1e-3, 1e-3, bodies=list(bodies), joints=joints
    )
    with pytest.raises(ancf.InputError, match=r"joints\[0\]\.kind must be \"spherical\""):
        run([ancf.Joint("hinge", 0, (1.0, 0.05, 0.05))])
    with pytest.raises(ancf.InputError, match=r"joints\[0\]\.part: the model has no part named"):
        run([ancf.Joint("spherical", 0, (1.0, 0.05, 0.05), part="nope")])
    with pytest.raises(ancf.InputError, match=r"joints\[0\]\.body: body 3 does not exist"):
        run([ancf.Joint("spherical", 3, (1.0, 0.05, 0.05), part=1)])
    with pytest.raises(ancf.InputError, match=r"joints\[0\]\.point"):
        run([ancf.Joint("spherical", 0, (3.0, 0.05, 0.05), part="stiff")])
    with pytest.raises(ancf.InputError, match=r"joints\[0\]\.axis: required"):
        run([ancf.Joint("revolute", 0, (1.0, 0.05, 0.05))])
    with pytest.raises(ancf.InputError, match=r"joints\[0\]\.part: a \"fixed\" joint"):
        run([ancf.Joint("fixed", 0, part=0)])
    with pytest.raises(ancf.InputError, match=r"joints: joints need bodies"):
        run([ancf.Joint("fixed", 0)], bodies=())
    with pytest.raises(ancf.InputError, match=r"bodies.*mass"):
        model.simulate(1e-3, 1e-3, bodies=[ancf.Body(-1.0, (1, 1, 1), (0, 0, 0))])
    with pytest.raises(ancf.InputError, match=r"inertia must have shape"):
        ancf.Body(1.0, (1, 1), (0, 0, 0))
    with pytest.raises(TypeError, match=r"joints\[0\] must be an ancf.Joint"):
        model.simulate(1e-3, 1e-3, bodies=[ball], joints=["spherical"])
