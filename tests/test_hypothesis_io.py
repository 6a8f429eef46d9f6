"""Property-based tests of ``Mesh.from_file`` (the gmsh reader is meshio, in Python: issue 21
point 6 covers it here instead of with cargo-fuzz). Generated meshes (box meshes with moved and
renumbered nodes, extra unused points, surface cells, mixed kinds, bad indices) are written by
meshio in several formats and read back: the result is the same mesh, or an ``ancf.AncfError``
naming what is wrong; never a panic, an abort or a hang. Damaged files (truncated, bytes
flipped) must give an ``ancf.AncfError`` too.

Profiles as in ``test_hypothesis_bindings.py`` (``ANCF_HYPOTHESIS=dev`` for many examples).
"""

from __future__ import annotations

import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("hypothesis")
meshio = pytest.importorskip("meshio")
import hypothesis_profiles  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import ancf  # noqa: E402

hypothesis_profiles.load(ci_examples=20)

#: (file suffix, meshio file_format)
FORMATS = [(".msh", "gmsh22"), (".msh", "gmsh"), (".vtu", "vtu"), (".vtk", "vtk")]

NAMES = ["mesh", "node", "element", "point", "cell", "read", "hexahedra", "tetrahedra"]


def _read(path, **kw):
    """``Mesh.from_file`` or None for an AncfError naming the problem; anything else fails."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # meshio warns on odd files
            return ancf.Mesh.from_file(path, **kw)
    except ancf.AncfError as err:
        msg = str(err).lower()
        assert any(n in msg for n in NAMES), f"{type(err).__name__} names nothing: {err}"
        return None
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as err:  # pyo3_runtime.PanicException and anything else
        pytest.fail(f"{type(err).__module__}.{type(err).__name__}: {err}")


@st.composite
def generated_mesh(draw):
    hexes = draw(st.booleans())
    cells = draw(st.tuples(st.integers(1, 2), st.integers(1, 2), st.integers(1, 1)))
    m = ancf.Mesh.box((1.0, 0.5, 0.25), cells, element="hex8" if hexes else "tet4")
    points = m.nodes.copy()
    conn = m.elements.copy()
    # renumber the points
    perm = np.array(draw(st.permutations(range(len(points)))), dtype=np.int64)
    inverse = np.argsort(perm)
    points = points[perm]
    conn = inverse[conn]
    blocks = [("hexahedron" if hexes else "tetra", conn)]
    expect_ok = True
    for _ in range(draw(st.integers(0, 2))):
        op = draw(st.sampled_from(["unused", "surface", "mixed", "bad_index", "move", "swap"]))
        if op == "unused":
            points = np.vstack([points, [[9.0, 9.0, 9.0]]])
        elif op == "surface":
            blocks.append(("triangle", conn[:1, :3]))
        elif op == "mixed":
            blocks.append(("tetra" if hexes else "hexahedron", conn[:1, :4]))
            if not hexes:
                blocks[-1] = ("hexahedron", np.arange(8, dtype=np.int64)[None, :] % len(points))
            expect_ok = False
        elif op == "bad_index":
            conn = conn.copy()
            conn[0, 0] = len(points) + draw(st.integers(0, 3))
            blocks[0] = (blocks[0][0], conn)
            expect_ok = False
        elif op == "move":
            i = draw(st.integers(0, len(points) - 1))
            points = points.copy()
            points[i] += draw(st.sampled_from([0.01, -0.2, 3.0]))
            expect_ok = False  # may invert an element: either outcome is fine
        elif op == "swap":
            conn = conn.copy()
            conn[0, [0, 1]] = conn[0, [1, 0]]
            blocks[0] = (blocks[0][0], conn)
            expect_ok = False
    return hexes, m, points, blocks, expect_ok


@given(generated_mesh(), st.sampled_from(FORMATS))
def test_from_file_round_trips_or_names_the_problem(case, fmt):
    hexes, original, points, blocks, expect_ok = case
    suffix, file_format = fmt
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"m{suffix}"
        try:
            meshio.write(path, meshio.Mesh(points, blocks), file_format=file_format)
        except Exception:  # meshio refuses some generated meshes (bad indices in some formats)
            return
        kw = {"hex_element": "hex8"} if hexes else {"tet_element": "tet4"}
        mesh = _read(path, **kw)
    if expect_ok:
        assert mesh is not None
    if mesh is not None and expect_ok:
        # the same mesh up to the node numbering: the same element centroids
        def centroids(m):
            return np.sort(np.round(m.nodes[m.elements].mean(axis=1), 9), axis=0)

        assert mesh.n_elements == original.n_elements
        assert mesh.n_nodes == original.n_nodes
        np.testing.assert_allclose(centroids(mesh), centroids(original), atol=1e-9)


DATA = Path(__file__).parent / "data"


@given(
    st.sampled_from(sorted(p.name for p in DATA.glob("*.msh"))),
    st.data(),
)
def test_damaged_files_give_an_ancf_error(name, data):
    raw = bytearray((DATA / name).read_bytes())
    op = data.draw(st.sampled_from(["truncate", "flip", "insert"]))
    at = data.draw(st.integers(0, max(len(raw) - 1, 0)))
    if op == "truncate":
        raw = raw[:at]
    elif op == "flip":
        raw[at] = data.draw(st.integers(0, 255))
    else:
        raw[at:at] = data.draw(st.binary(min_size=1, max_size=8))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / name
        path.write_bytes(bytes(raw))
        _read(path)
