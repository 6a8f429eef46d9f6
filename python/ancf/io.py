"""Mesh files: gmsh ``.msh`` (or any format meshio reads) to an :class:`ancf.Mesh`.

meshio is an optional dependency (``pip install "ancf[io]"``). The reader keeps the volume
cells only (8-node hexahedra become ``hex_element``, 4-node tetrahedra ``tet_element``), drops
the points no volume cell uses (geometry vertices, surface-only nodes) and numbers the kept nodes
in the order the cells first use them; the arrays then go to ``Mesh.from_arrays``, which checks
the mesh.
"""

from __future__ import annotations

import os

import numpy as np

from . import _ancf
from .errors import InputError, MeshError

__all__ = ["read_mesh"]

#: The meshio cell types kept: 8-node hexahedra and 4-node tetrahedra.
_VOLUME_CELLS = ("hexahedron", "tetra")


def _compact(points: np.ndarray, cells: np.ndarray, path) -> tuple[np.ndarray, np.ndarray]:
    """Keep the points the cells use, numbered in order of first use; cells renumbered."""
    n_points = len(points)
    if cells.size and (cells.min() < 0 or cells.max() >= n_points):
        bad = cells.min() if cells.min() < 0 else cells.max()
        raise MeshError(
            f"invalid mesh: {path}: a cell refers to point {bad}, "
            f"but the file has {n_points} points"
        )
    flat = cells.ravel()
    used, first = np.unique(flat, return_index=True)
    kept = used[np.argsort(first, kind="stable")]
    new_index = np.full(n_points, -1, dtype=np.int64)
    new_index[kept] = np.arange(len(kept), dtype=np.int64)
    return points[kept], new_index[cells]


def read_mesh(
    path: str | os.PathLike, tet_element: str = "ancf_tet", hex_element: str = "brick"
) -> _ancf.Mesh:
    """Read a gmsh ``.msh`` (or any format meshio reads) into a mesh of one element kind.

    Parameters
    ----------
    path : str or path-like
    tet_element : str
        Element kind for tetrahedra: ``"ancf_tet"``, ``"ancf_tet_qp"`` or ``"tet4"``.
    hex_element : str
        Element kind for hexahedra: ``"brick"`` (ANCF) or ``"hex8"`` (trilinear); meshio's
        hexahedron node order is the elements' own.

    Raises
    ------
    InputError
        meshio is missing, the file cannot be read, ``tet_element`` is not tetrahedral or
        ``hex_element`` not hexahedral.
    MeshError
        The file mixes hexahedra and tetrahedra, has neither (surface meshes), or a cell refers
        to a missing point.
    """
    if not _ancf._is_tetrahedral(tet_element):
        raise InputError(
            f"invalid input: tet_element must be a tetrahedral kind, got {tet_element!r}"
        )
    if not _ancf._is_hexahedral(hex_element):
        raise InputError(
            f"invalid input: hex_element must be a hexahedral kind, got {hex_element!r}"
        )
    try:
        import meshio
    except ImportError:
        raise InputError(
            "invalid input: Mesh.from_file needs the meshio package "
            '(pip install "ancf[io]" or pip install meshio)'
        ) from None
    try:
        m = meshio.read(path)
    except Exception as err:  # meshio raises many kinds (ReadError, OSError, ValueError, ...)
        raise InputError(f"invalid input: cannot read mesh file {path}: {err}") from err
    except SystemExit as err:
        # meshio.read calls sys.exit(1) when no reader of the file's format can read it (a
        # damaged or truncated .msh: found by tests/test_hypothesis_io.py); that must not end
        # the user's interpreter
        raise InputError(
            f"invalid input: cannot read mesh file {path}: meshio could not read it as "
            f"{os.path.splitext(str(path))[1] or 'its format'} (a damaged or truncated file?)"
        ) from err
    blocks: dict[str, list[np.ndarray]] = {t: [] for t in _VOLUME_CELLS}
    for block in m.cells:
        if block.type in blocks:
            blocks[block.type].append(np.asarray(block.data, dtype=np.int64))
    hexes, tets = (np.concatenate(b) if b else np.empty((0, 0), np.int64) for b in blocks.values())
    if len(hexes) and len(tets):
        raise MeshError(
            f"invalid mesh: {path} mixes {len(hexes)} hexahedra and {len(tets)} tetrahedra; "
            "a mesh holds one element kind"
        )
    if len(hexes):
        kind, cells = hex_element, hexes
    elif len(tets):
        kind, cells = tet_element, tets
    else:
        raise MeshError(f"invalid mesh: {path} has no hexahedra or 4-node tetrahedra")
    nodes, elements = _compact(np.asarray(m.points, dtype=np.float64), cells, path)
    return _ancf.Mesh.from_arrays(kind, nodes, elements)
