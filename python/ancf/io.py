"""Mesh files: gmsh ``.msh`` (or any format meshio reads) to an :class:`ancf.Mesh`, or to the
parts of a model when the file mixes hexahedra and tetrahedra.

meshio is an optional dependency (``pip install "ancf[io]"``). The reader keeps the volume
cells only (8-node hexahedra become ``hex_element``, 4-node tetrahedra ``tet_element``), drops
the points no volume cell uses (geometry vertices, surface-only nodes) and numbers the kept nodes
in the order the cells first use them; the arrays then go to ``Mesh.from_arrays``, which checks
the mesh. :func:`read_mesh` reads a file of one element kind; :func:`read_parts` one part per
element kind, and :func:`read_model` the model of those parts with the ties where they share
faces (a point of the file used by cells of both kinds is a node of each part, and the two
coincide).
"""

from __future__ import annotations

import os
from typing import NamedTuple

import numpy as np

from . import _ancf
from .errors import InputError, MeshError

__all__ = ["read_mesh", "read_parts", "read_model", "MixedModel"]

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


def _check_kinds(tet_element: str, hex_element: str) -> None:
    if not _ancf._is_tetrahedral(tet_element):
        raise InputError(
            f"invalid input: tet_element must be a tetrahedral kind, got {tet_element!r}"
        )
    if not _ancf._is_hexahedral(hex_element):
        raise InputError(
            f"invalid input: hex_element must be a hexahedral kind, got {hex_element!r}"
        )


def _read_blocks(path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The file's points, its hexahedra and its tetrahedra (each (0, 0) when absent)."""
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
    return np.asarray(m.points, dtype=np.float64), hexes, tets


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
        The file mixes hexahedra and tetrahedra (read it with :func:`read_parts` or
        :func:`read_model`), has neither (surface meshes), or a cell refers to a missing point.
    """
    _check_kinds(tet_element, hex_element)
    points, hexes, tets = _read_blocks(path)
    if len(hexes) and len(tets):
        raise MeshError(
            f"invalid mesh: {path} mixes {len(hexes)} hexahedra and {len(tets)} tetrahedra; "
            "a mesh holds one element kind (ancf.io.read_parts or read_model give one part "
            "per kind)"
        )
    if len(hexes):
        kind, cells = hex_element, hexes
    elif len(tets):
        kind, cells = tet_element, tets
    else:
        raise MeshError(f"invalid mesh: {path} has no hexahedra or 4-node tetrahedra")
    nodes, elements = _compact(points, cells, path)
    return _ancf.Mesh.from_arrays(kind, nodes, elements)


#: The names of the parts :func:`read_parts` makes, per element kind.
PART_NAMES = {"hexahedron": "hex", "tetra": "tet"}


def _material_of(material, name: str):
    """The material of part ``name``: ``material`` itself, or its entry ``material[name]``."""
    if isinstance(material, dict):
        unknown = sorted(set(material) - set(PART_NAMES.values()))
        if unknown:
            raise InputError(
                f"invalid input: material has no part {unknown[0]!r} "
                f"(the parts of a mixed file: {', '.join(map(repr, PART_NAMES.values()))})"
            )
        if name not in material:
            raise InputError(
                f"invalid input: material[{name!r}] is missing (the file has {name} cells)"
            )
        return material[name]
    return material


def read_parts(
    path: str | os.PathLike,
    material,
    *,
    tet_element: str = "ancf_tet",
    hex_element: str = "brick",
    quadrature: int | None = None,
    gravity=None,
    height=None,
) -> list:
    """Read a file of hexahedra and/or tetrahedra into one :class:`ancf.Part` per element kind:
    ``"hex"`` (the hexahedra as ``hex_element``) first, then ``"tet"`` (``tet_element``). Each
    part keeps the points its cells use; a point used by both kinds becomes a node of each.

    Parameters
    ----------
    path : str or path-like
    material : Material, or dict {"hex": Material, "tet": Material}
        One material for every part, or one per part.
    tet_element, hex_element : str
        As for :func:`read_mesh`.
    quadrature, gravity, height : optional
        As for :class:`ancf.Part` (every part).

    Raises
    ------
    InputError, MeshError
        As :func:`read_mesh`; ``material`` a dict without an entry for a part of the file.
    """
    from . import Part

    _check_kinds(tet_element, hex_element)
    points, hexes, tets = _read_blocks(path)
    if not (len(hexes) or len(tets)):
        raise MeshError(f"invalid mesh: {path} has no hexahedra or 4-node tetrahedra")
    parts = []
    kinds = (("hexahedron", hex_element, hexes), ("tetra", tet_element, tets))
    for cell_type, kind, cells in kinds:
        if not len(cells):
            continue
        name = PART_NAMES[cell_type]
        nodes, elements = _compact(points, cells, path)
        mesh = _ancf.Mesh.from_arrays(kind, nodes, elements)
        parts.append(
            Part(
                mesh,
                _material_of(material, name),
                name=name,
                quadrature=quadrature,
                gravity=gravity,
                height=height,
            )
        )
    return parts


class MixedModel(NamedTuple):
    """What :func:`read_model` returns."""

    #: The model of the parts (``"hex"`` then ``"tet"``, those the file has).
    model: object
    #: ``Constraints.for_model(model)`` holding the ties.
    constraints: object
    #: The tied node pairs (n, 2) (node of "hex", node of "tet", part-local), per pair of
    #: parts: ``{("hex", "tet"): pairs}`` (empty for a file of one kind).
    ties: dict


def read_model(
    path: str | os.PathLike,
    material,
    *,
    tie: str = "interface",
    tet_element: str = "ancf_tet",
    hex_element: str = "brick",
    quadrature: int | None = None,
    gravity=None,
    height=None,
) -> MixedModel:
    """Read a file of hexahedra and tetrahedra into a model of one part per element kind
    (:func:`read_parts`) tied where the parts share faces (``Constraints.tie`` with ``kind =
    tie``: ``"interface"`` or ``"full"``; positions only where a part has no gradients, tet4
    or hex8). Returns ``(model, constraints, ties)`` (:class:`MixedModel`): pass
    ``constraints`` (add supports to it) to ``model.solve_static`` or ``model.simulate``.

    Raises
    ------
    InputError
        As :func:`read_parts`; the two parts share no face; ``tie`` is not a tie kind.
    """
    from . import Constraints, Model

    if tie not in ("interface", "full"):
        raise InputError(f'invalid input: tie must be "interface" or "full", got {tie!r}')
    parts = read_parts(
        path,
        material,
        tet_element=tet_element,
        hex_element=hex_element,
        quadrature=quadrature,
        gravity=gravity,
        height=height,
    )
    model = Model.from_parts(parts)
    constraints = Constraints.for_model(model)
    ties = {}
    if len(parts) == 2:
        ties[(parts[0].name, parts[1].name)] = constraints.tie(
            model, parts[0].name, parts[1].name, kind=tie
        )
    return MixedModel(model, constraints, ties)
