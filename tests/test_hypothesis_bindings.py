"""Property-based tests of the bindings (issue 21 point 6): generated inputs for
``Mesh.from_arrays``, ``Mesh.box``, ``Scene.from_dict``, the materials' constructors, the
``Constraints`` builders and ``Model.simulate``'s arguments.

The property is the same everywhere: a call returns, or raises an ``ancf.AncfError`` (a
``TypeError`` for a value of the wrong type) whose message names the argument or field; never a
Rust panic (``pyo3_runtime.PanicException`` derives from ``BaseException``), an abort or a hang
(sizes are bounded, runs are stopped by their callback after a few steps).

Profiles: ``ci`` (the default, a few examples per test, a few seconds in all) and ``dev``
(``ANCF_HYPOTHESIS=dev python -m pytest tests/test_hypothesis_*.py``: many more examples).
"""

from __future__ import annotations

import math
import re
import time
from pathlib import Path

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
import hypothesis_profiles  # noqa: E402
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import ancf  # noqa: E402

hypothesis_profiles.load(ci_examples=25)

#: The longest a single generated call may take (s): beyond it the call is taken as a hang.
MAX_CALL_S = 30.0

KINDS = ["brick", "hex8", "ancf_tet", "ancf_tet_qp", "tet4"]

#: Floats a user can type: ordinary ones, the edges of the range, and the non-finite ones.
wild_floats = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1.0, -1.0, 0.5, 0.49999, 1e-300, 1e300, -1e300, math.nan]),
)
#: Integers around the edges: negative, zero, small, and past the limits (never an allocation
#: that big: the libraries refuse these before allocating). Within i64: an int past it is
#: `test_huge_numbers_are_refused_by_name`'s (below).
wild_ints = st.one_of(
    st.integers(-3, 6),
    st.sampled_from([10**7, 2**31, 2**40, 2**63 - 1, -(2**63)]),
)
#: Also past i64, for the arguments that take them (`Mesh.box`'s cells).
wild_big_ints = st.one_of(wild_ints, st.sampled_from([2**63, 2**64, -(2**70), 10**30]))


def outcome(call, names, allow_type_error=True):
    """Run ``call()``: its result, or None if it raised an AncfError (a TypeError when allowed)
    naming one of ``names`` (case-insensitive); any other exception, a panic included, fails."""
    t0 = time.perf_counter()
    try:
        return call()
    except ancf.AncfError as err:
        msg = str(err).lower()
        assert any(n.lower() in msg for n in names), f"{type(err).__name__} names none of {names}"
        return None
    except TypeError as err:
        if not allow_type_error:
            raise
        msg = str(err).lower()
        assert any(n.lower() in msg for n in names), f"TypeError names none of {names}: {err}"
        return None
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as err:  # pyo3_runtime.PanicException and anything else
        pytest.fail(f"{type(err).__module__}.{type(err).__name__}: {err}")
    finally:
        dt = time.perf_counter() - t0
        assert dt < MAX_CALL_S, f"the call took {dt:.1f} s"


# ---------------------------------------------------------------- Mesh.from_arrays / Mesh.box


@st.composite
def mesh_arrays(draw):
    """Arrays near a valid mesh: a small box mesh whose nodes are moved, whose connectivity is
    permuted or shifted, with nodes added or removed, NaNs, wrong shapes or dtypes."""
    kind = draw(st.sampled_from([*KINDS, "hex27", ""]))
    base_kind = kind if kind in KINDS else "brick"
    cells = draw(st.tuples(st.integers(1, 2), st.integers(1, 2), st.integers(1, 1)))
    m = ancf.Mesh.box((1.0, 0.5, 0.25), cells, element=base_kind)
    nodes = m.nodes.copy()
    elements = m.elements.copy()
    n = len(nodes)
    for _ in range(draw(st.integers(0, 3))):
        op = draw(
            st.sampled_from(
                ["move", "nan", "swap", "index", "drop_node", "add_node", "drop_col", "flip"]
            )
        )
        if op == "move":
            i = draw(st.integers(0, len(nodes) - 1))
            nodes[i] += draw(st.sampled_from([0.1, -0.3, 1.0, -2.0, 1e-12]))
        elif op == "nan" and len(nodes):
            nodes.flat[draw(st.integers(0, nodes.size - 1))] = draw(wild_floats)
        elif op == "swap":
            e = draw(st.integers(0, len(elements) - 1))
            a, b = draw(st.integers(0, elements.shape[1] - 1)), draw(st.integers(0, 7))
            b %= elements.shape[1]
            elements[e, [a, b]] = elements[e, [b, a]]
        elif op == "index":
            e = draw(st.integers(0, len(elements) - 1))
            a = draw(st.integers(0, elements.shape[1] - 1))
            elements[e, a] = draw(st.integers(-2, n + 2))
        elif op == "drop_node" and len(nodes) > 1:
            nodes = nodes[:-1]
        elif op == "add_node":
            nodes = np.vstack([nodes, nodes[:1] + draw(st.sampled_from([0.0, 5.0]))])
        elif op == "drop_col":
            elements = elements[:, :-1]
        elif op == "flip":
            elements = elements[:, ::-1].copy()
    reference = None
    if draw(st.booleans()):
        dpn = 3 if base_kind == "tet4" else 12
        size = len(nodes) * dpn + draw(st.sampled_from([0, 0, 0, -1, 1]))
        straight = m.reference_state()
        reference = np.resize(straight, size) + draw(st.sampled_from([0.0, 0.01, 1.0]))
        if size and draw(st.booleans()):
            reference[draw(st.integers(0, size - 1))] = draw(wild_floats)
    shape = draw(st.sampled_from(["ok", "ok", "ok", "flat", "float", "empty", "list"]))
    if shape == "flat":
        nodes = nodes.ravel()
    elif shape == "float":
        elements = elements.astype(float) + 0.5
    elif shape == "empty":
        elements = elements[:0]
    elif shape == "list":
        nodes, elements = nodes.tolist(), elements.tolist()
    return kind, nodes, elements, reference


MESH_NAMES = ["node", "element", "reference_state", "kind", "mesh", "shape", "jacobian"]


@given(mesh_arrays())
def test_from_arrays_never_panics(args):
    kind, nodes, elements, reference = args
    mesh = outcome(lambda: ancf.Mesh.from_arrays(kind, nodes, elements, reference), MESH_NAMES)
    if mesh is None:
        return
    # what a user does next with an accepted mesh
    e0 = mesh.reference_state()
    centre = (0.25, 0.25, 0.25) if mesh.kind in ("ancf_tet", "ancf_tet_qp", "tet4") else (0.5,) * 3
    r = outcome(lambda: mesh.evaluate(0, centre, e0), ["element", "xi", "reference"])
    if r is not None:
        outcome(lambda: mesh.locate(r[0]), ["point"])
    model = outcome(
        lambda: ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e6, 0.3, 1000.0)),
        ["element", "jacobian", "mesh", "quadrature"],
    )
    if model is not None:
        f = outcome(lambda: model.internal_forces(e0), ["element", "e"])
        if f is not None:
            assert f.shape == (mesh.n_dofs,)


@given(
    size=st.one_of(st.tuples(wild_floats, wild_floats, wild_floats), st.just((1.0, 1.0))),
    cells=st.one_of(
        st.tuples(st.integers(-1, 3), st.integers(-1, 2), st.integers(-1, 2)),
        st.tuples(wild_big_ints, st.just(1), st.just(1)),
        st.tuples(wild_big_ints, wild_ints, wild_ints).filter(
            lambda c: all(x <= 3 for x in c) or any(abs(x) >= 10**7 for x in c)
        ),
    ),
    element=st.sampled_from([*KINDS, "Brick", "nope"]),
    origin=st.one_of(st.none(), st.tuples(wild_floats, wild_floats, wild_floats)),
    tets_per_cell=wild_ints,
)
def test_box_never_panics(size, cells, element, origin, tets_per_cell):
    mesh = outcome(
        lambda: ancf.Mesh.box(size, cells, element, origin, tets_per_cell),
        ["size", "cells", "element", "origin", "tets_per_cell"],
    )
    if mesh is not None:
        assert mesh.n_elements >= 1
        assert np.isfinite(mesh.nodes).all()


# ---------------------------------------------------------------- Scene.from_dict


def _scene_dicts():
    from pathlib import Path

    d = Path(ancf.__file__).parent / "scenes"
    return {p.stem: ancf.Scene.from_file(p).to_dict() for p in sorted(d.glob("*.toml"))}


BASE_SCENES = _scene_dicts()

wild_values = st.one_of(
    wild_floats,
    wild_ints,
    st.none(),
    st.booleans(),
    st.text(max_size=8),
    st.lists(wild_floats, max_size=4),
    st.lists(wild_ints, max_size=4),
    st.dictionaries(st.text(max_size=6), st.integers(), max_size=2),
)


def _paths(obj, prefix=()):
    """Every (path, value) in a nested dict/list."""
    yield prefix, obj
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _paths(v, (*prefix, i))


@st.composite
def mutated_scene(draw):
    import copy

    name = draw(st.sampled_from(sorted(BASE_SCENES)))
    d = copy.deepcopy(BASE_SCENES[name])
    paths = [p for p, _ in _paths(d) if p]
    mutations = []
    for _ in range(draw(st.integers(1, 2))):
        path = draw(st.sampled_from(paths))
        parent = d
        try:
            for k in path[:-1]:
                parent = parent[k]
            op = draw(st.sampled_from(["set", "set", "set", "delete", "add"]))
            if op == "delete" and isinstance(parent, dict):
                del parent[path[-1]]
            elif op == "add" and isinstance(parent, dict):
                key = draw(st.sampled_from(["extra", "typo", "t_end", "dt", "cells", "axis"]))
                parent[key] = draw(wild_values)
                path = (*path[:-1], key)
            else:
                parent[path[-1]] = draw(wild_values)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed or replaced the parent
        mutations.append(path)
    return name, d, mutations


def _field_names(path):
    """The names a message about a field at `path` may use: its keys and its dotted forms."""
    keys = [str(k) for k in path if isinstance(k, str)]
    return keys or ["scene"]


@given(mutated_scene())
def test_scene_from_dict_never_panics(case):
    _, d, mutations = case
    names = [n for p in mutations for n in _field_names(p)]
    # a changed field may invalidate another one that depends on it (dt against t_end, a probe's
    # element count): the message then names that one
    names += ["dynamics", "mesh", "material", "scene", "probe", "body", "joint", "container"]
    scene = outcome(lambda: ancf.Scene.from_dict(d), names)
    if scene is not None:
        back = ancf.Scene.from_dict(scene.to_dict())
        assert back.to_dict() == scene.to_dict()


# ---------------------------------------------------------------- materials

SOLID_ARGS = {"young_modulus": 1e6, "poisson_ratio": 0.3, "density": 1000.0, "damping": 0.0}
FLUID_ARGS = {
    "density": 1000.0,
    "viscosity": 1e-3,
    "bulk_modulus": 1e6,
    "bulk_viscosity": 0.0,
    "incompressibility": "penalty",
    "pressure_stabilization": None,
    "hourglass_modulus": 0.0,
}
INCOMPRESSIBILITY = ["penalty", "mixed", "mixed_constant", "mixed_quadratic", "mixed_cubic"]


@st.composite
def material_case(draw):
    cls = draw(st.sampled_from([ancf.SaintVenantKirchhoff, ancf.NeoHookean, ancf.NewtonianFluid]))
    args = dict(FLUID_ARGS if cls is ancf.NewtonianFluid else SOLID_ARGS)
    bad = draw(st.sampled_from(sorted(args)))
    if bad == "incompressibility":
        args[bad] = draw(
            st.one_of(
                st.sampled_from([*INCOMPRESSIBILITY, "Mixed"]), st.text(min_size=0, max_size=6)
            )
        )
    else:
        args[bad] = draw(st.one_of(wild_floats, wild_ints))
    return cls, args, bad


@given(material_case(), st.lists(wild_floats, min_size=9, max_size=9))
def test_material_constructors_never_panic(case, f):
    cls, args, bad = case
    law = outcome(lambda: cls(**args), [bad])
    if law is None:
        return
    F = np.array(f).reshape(3, 3)
    outcome(lambda: law.second_pk(F), ["F", "deformation", "gradient", "J"])
    outcome(lambda: law.second_pk(F, F), ["F", "F_dot", "deformation", "gradient", "J"])
    outcome(lambda: law.energy_density(F), ["F", "deformation", "gradient", "J"])


# ---------------------------------------------------------------- Constraints builders

MESH2 = ancf.Mesh.box((2.0, 0.2, 0.2), (2, 1, 1))
TETS = ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1), element="ancf_tet")

points = st.one_of(
    st.none(),
    st.tuples(wild_floats, wild_floats, wild_floats),
    st.sampled_from([(1.0, 0.1, 0.1), (1.0, 0.0, 0.0), (0.5, 0.5, 0.5), (1.0, 0.1)]),
)
small_ints = st.one_of(st.integers(-2, 14), wild_ints)
axes = st.one_of(st.none(), st.lists(small_ints, max_size=4))


@st.composite
def constraint_call(draw):
    mesh = draw(st.sampled_from([MESH2, TETS]))
    method = draw(
        st.sampled_from(
            [
                "curvature_continuity",
                "gradient_continuity",
                "position_continuity",
                "fix_node",
                "fix_dofs",
                "slip_plane",
                "prescribe_position",
                "curvature_continuity_on_interfaces",
            ]
        )
    )
    a, b = draw(small_ints), draw(small_ints)
    if method.endswith("_continuity"):
        # the site the three continuity calls share, drawn first
        site = dict(
            element_a=a,
            element_b=b,
            node=draw(st.one_of(st.none(), small_ints)),
            point=draw(points),
        )
    if method == "curvature_continuity":
        kw = dict(
            site,
            components=draw(st.lists(st.tuples(small_ints, small_ints), max_size=3)),
            axes=draw(axes),
            point_b=draw(points),
        )
    elif method == "gradient_continuity":
        kw = dict(
            site,
            gradients=draw(st.one_of(st.none(), st.lists(small_ints, max_size=4))),
            direction=draw(points),
            axes=draw(axes),
            point_b=draw(points),
        )
    elif method == "position_continuity":
        kw = dict(
            site,
            axes=draw(axes),
            point_b=draw(points),
        )
    elif method == "fix_node":
        kw = dict(node=a, position=draw(st.booleans()), gradients=draw(st.booleans()))
    elif method == "fix_dofs":
        dofs = draw(st.lists(st.one_of(st.integers(-2, mesh.n_dofs + 2), wild_ints), max_size=4))
        values = draw(st.one_of(st.none(), st.lists(wild_floats, max_size=5)))
        kw = dict(dofs=dofs, values=values)
    elif method == "slip_plane":
        kw = dict(
            nodes=draw(st.lists(small_ints, max_size=4)),
            normal=draw(st.tuples(wild_floats, wild_floats, wild_floats)),
            offset=draw(st.one_of(st.none(), wild_floats)),
        )
    elif method == "prescribe_position":
        kw = dict(
            element=a,
            axis=b,
            value=draw(wild_floats),
            node=draw(st.one_of(st.none(), small_ints)),
            point=draw(points),
        )
    else:
        kw = {}
    return mesh, method, kw


CONSTRAINT_NAMES = [
    "element",
    "node",
    "point",
    "components",
    "axes",
    "axis",
    "gradients",
    "direction",
    "dofs",
    "values",
    "nodes",
    "normal",
    "offset",
    "value",
    "interface",
]


@given(st.lists(constraint_call(), min_size=1, max_size=3))
def test_constraint_builders_never_panic(calls):
    c = ancf.Constraints(calls[0][0])
    for mesh, method, kw in calls:
        if mesh is not calls[0][0]:
            continue
        outcome(lambda m=method, kw=kw: getattr(c, m)(**kw), CONSTRAINT_NAMES)
    red = outcome(c.reduce, [*CONSTRAINT_NAMES, "constraint", "row", "redundant", "rank", "dof"])
    if red is not None:
        assert red.n_reduced <= red.n_full


# ---------------------------------------------------------------- Model.simulate

MODEL2 = ancf.Model(MESH2, ancf.SaintVenantKirchhoff(1.2e6, 0.3, 1500.0))
ROOT = MESH2.nodes_on_plane(0, 0.0)


def _state(draw, name):
    kind = draw(st.sampled_from(["none", "ok", "short", "nan"]))
    if kind == "none":
        return None
    base = MESH2.reference_state() if name == "initial_state" else np.zeros(MESH2.n_dofs)
    if kind == "short":
        return base[:-1]
    if kind == "nan":
        base = base.copy()
        base[draw(st.integers(0, MESH2.n_dofs - 1))] = draw(wild_floats)
    return base


@st.composite
def simulate_args(draw):
    kw = dict(
        t_end=draw(st.one_of(st.sampled_from([1e-3, 2e-3, 0.0]), wild_floats)),
        dt=draw(st.one_of(st.sampled_from([1e-3, 5e-4]), wild_floats)),
        clamped_nodes=draw(st.one_of(st.just(ROOT), st.lists(small_ints, max_size=3))),
    )
    optional = {
        "rho_inf": st.one_of(st.sampled_from([0.0, 0.5, 1.0]), wild_floats),
        "gravity": st.one_of(
            st.tuples(wild_floats, wild_floats, wild_floats), st.just((0.0, -9.81))
        ),
        "max_iterations": wild_ints,
        "tolerance": wild_floats,
        "states_every": wild_ints,
        "linear_solver": st.sampled_from(["direct", "iterative", "auto", "nope", ""]),
        "probes": st.sampled_from([[(2.0, 0.1, 0.1)], [(9.0, 0.0, 0.0)], [(math.nan, 0.0, 0.0)]]),
        "forces": st.sampled_from(["short", "nan", "ok"]),
    }
    for name in draw(st.lists(st.sampled_from(sorted(optional)), max_size=3, unique=True)):
        v = draw(optional[name])
        if name == "forces":
            f = np.zeros(MESH2.n_dofs)
            if v == "short":
                f = f[:-1]
            elif v == "nan":
                f[5] = math.nan
            v = f
        kw[name] = v
    for name in ("initial_state", "initial_velocity"):
        v = _state(draw, name)
        if v is not None:
            kw[name] = v
    return kw


@settings(max_examples=15)
@given(simulate_args())
def test_simulate_arguments_never_panic(kw):
    steps = []

    def stop_soon(info):
        steps.append(info)
        return len(steps) >= 3  # bounds a run whatever t_end / dt say

    names = [*kw, "probe", "newton", "converge", "singular", "non-finite", "step", "state"]
    out = outcome(lambda: MODEL2.simulate(callback=stop_soon, **kw), names)
    if out is not None:
        assert out["status"] in ("finished", "stopped", "completed", "ok")


# ---------------------------------------------------------------- ints past i64 / past 1e308

#: The numbers each compiled-module argument cannot hold: an int past i64 for an int argument,
#: an int past the float range (about 1.8e308) for a float one; both sides.
past_i64 = st.one_of(st.integers(min_value=2**63), st.integers(max_value=-(2**63) - 1))
past_float = st.one_of(st.integers(min_value=2**1024), st.integers(max_value=-(2**1024)))

_E2 = MODEL2.mesh.reference_state()
_RED = ancf.Constraints(MESH2).reduce()
_FIX = ancf.Constraints(MESH2)
_SCENE = ancf.Scene.from_file(
    Path(__file__).resolve().parents[1] / "scenes" / "pendulum_bricks_plain.toml"
)
_TF = ancf.TimeFunction.constant(1.0)
_XI = np.zeros(3)
_FLUID = (1000.0, 1e-3, 2e6, 0.0, "penalty", None, 0.0)


def _fluid(k, v):
    a = list(_FLUID)
    a[k] = v
    return ancf.NewtonianFluid(*a)


#: (argument name as the message must say it, int or float argument, call with the value).
#: Every int and float argument of the compiled module (the Python `Model` forwards to it).
BIG_ARGUMENT_CALLS = [
    # Mesh
    (
        "tets_per_cell",
        int,
        lambda v: ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1), "ancf_tet", None, v),
    ),
    ("element", int, lambda v: MESH2.evaluate(v, _XI, _E2)),
    ("element", int, lambda v: MESH2.curvature(v, _XI, _E2)),
    ("element_a", int, lambda v: MESH2.interface_jump(v, 1, _XI, _E2)),
    ("element_b", int, lambda v: MESH2.interface_jump(0, v, _XI, _E2)),
    ("element_a", int, lambda v: MESH2.max_interface_jump(v, 1, _E2)),
    ("element_b", int, lambda v: MESH2.max_interface_jump(0, v, _E2)),
    ("n", int, lambda v: MESH2.max_interface_jump(0, 1, _E2, n=v)),
    ("subdivisions", int, lambda v: MESH2.write_vtu("never-written.vtu", _E2, subdivisions=v)),
    ("axis", int, lambda v: MESH2.nodes_on_plane(v, 0.0)),
    ("value", float, lambda v: MESH2.nodes_on_plane(0, v)),
    # materials
    ("young_modulus", float, lambda v: ancf.SaintVenantKirchhoff(v, 0.3, 1000.0)),
    ("poisson_ratio", float, lambda v: ancf.SaintVenantKirchhoff(1e6, v, 1000.0)),
    ("density", float, lambda v: ancf.NeoHookean(1e6, 0.3, v)),
    ("damping", float, lambda v: ancf.NeoHookean(1e6, 0.3, 1000.0, v)),
    ("density", float, lambda v: _fluid(0, v)),
    ("viscosity", float, lambda v: _fluid(1, v)),
    ("bulk_modulus", float, lambda v: _fluid(2, v)),
    ("bulk_viscosity", float, lambda v: _fluid(3, v)),
    ("pressure_stabilization", float, lambda v: _fluid(5, v)),
    ("hourglass_modulus", float, lambda v: _fluid(6, v)),
    ("hourglass_amplitude", float, lambda v: ancf.NewtonianFluid(*_FLUID, hourglass_amplitude=v)),
    (
        "c10",
        float,
        lambda v: ancf.Material("mooney_rivlin", c10=v, c01=0.0, bulk_modulus=1e7, density=1.0),
    ),
    # Constraints / Reduction
    ("node", int, lambda v: _FIX.fix_node(v)),
    ("dofs[0]", int, lambda v: _FIX.fix_dofs([v])),
    ("values[1]", float, lambda v: _FIX.fix_dofs([0, 1], [0.0, v])),
    ("nodes[1]", int, lambda v: _FIX.slip_plane([0, v], (0.0, 0.0, 1.0))),
    ("offset", float, lambda v: _FIX.slip_plane([0], (0.0, 0.0, 1.0), v)),
    ("element_a", int, lambda v: _FIX.position_continuity(v, 1, node=0)),
    ("element_b", int, lambda v: _FIX.gradient_continuity(0, v, node=0)),
    ("node", int, lambda v: _FIX.curvature_continuity(0, 1, node=v)),
    ("components[0][1]", int, lambda v: _FIX.curvature_continuity(0, 1, 0, components=[(1, v)])),
    ("axes[0]", int, lambda v: _FIX.position_continuity(0, 1, node=0, axes=[v])),
    ("gradients[0]", int, lambda v: _FIX.gradient_continuity(0, 1, node=0, gradients=[v])),
    ("element", int, lambda v: _FIX.prescribe_position(v, 0, 0.0, node=0)),
    ("axis", int, lambda v: _FIX.prescribe_position(0, v, 0.0, node=0)),
    ("value", float, lambda v: _FIX.prescribe_position(0, 0, v, node=0)),
    ("t", float, lambda v: _RED.expand(np.zeros(_RED.n_reduced), v)),
    ("t", float, lambda v: _RED.e_p(v)),
    ("derivative", int, lambda v: _RED.e_p(0.0, v)),
    ("t", float, lambda v: _RED.violation(_E2, v)),
    # TimeFunction
    ("value", float, lambda v: ancf.TimeFunction.constant(v)),
    ("amplitude", float, lambda v: ancf.TimeFunction.harmonic(v, 1.0)),
    ("omega", float, lambda v: ancf.TimeFunction.harmonic(1.0, v)),
    ("phase", float, lambda v: ancf.TimeFunction.harmonic(1.0, 1.0, v)),
    ("offset", float, lambda v: ancf.TimeFunction.harmonic(1.0, 1.0, 0.0, v)),
    ("coefficients[1]", float, lambda v: ancf.TimeFunction.polynomial([1.0, v])),
    ("t[1]", float, lambda v: ancf.TimeFunction.table([0.0, v], [0.0, 1.0])),
    ("v[0]", float, lambda v: ancf.TimeFunction.table([0.0, 1.0], [v, 1.0])),
    ("t", float, lambda v: _TF(v)),
    # Model
    ("quadrature", int, lambda v: ancf.Model(MESH2, MODEL2.material, v)),
    ("height", float, lambda v: ancf.Model(MESH2, MODEL2.material, height=v)),
    ("subdivisions", int, lambda v: MODEL2.write_vtu("never-written.vtu", _E2, subdivisions=v)),
    ("axis", int, lambda v: MODEL2.traction_forces(v, 0.0, (0.0, 0.0, 1.0))),
    ("value", float, lambda v: MODEL2.traction_forces(0, v, (0.0, 0.0, 1.0))),
    ("t_end", float, lambda v: MODEL2.simulate(v, 1e-3)),
    ("dt", float, lambda v: MODEL2.simulate(1e-3, v)),
    ("clamped_nodes[0]", int, lambda v: MODEL2.simulate(1e-3, 1e-3, clamped_nodes=[v])),
    ("rho_inf", float, lambda v: MODEL2.simulate(1e-3, 1e-3, rho_inf=v)),
    ("max_iterations", int, lambda v: MODEL2.simulate(1e-3, 1e-3, max_iterations=v)),
    ("tolerance", float, lambda v: MODEL2.simulate(1e-3, 1e-3, tolerance=v)),
    ("states_every", int, lambda v: MODEL2.simulate(1e-3, 1e-3, states_every=v)),
    ("clamped_nodes[0]", int, lambda v: MODEL2.solve_static([v])),
    ("load_steps", int, lambda v: MODEL2.solve_static([0], load_steps=v)),
    ("fixed_dofs[0]", int, lambda v: MODEL2.solve_static([0], fixed_dofs=[v])),
    ("max_iterations", int, lambda v: MODEL2.solve_static([0], max_iterations=v)),
    ("tolerance", float, lambda v: MODEL2.solve_static([0], tolerance=v)),
    # parts
    ("quadrature", int, lambda v: ancf.Part(MESH2, MODEL2.material, name="p", quadrature=v)),
    ("height", float, lambda v: ancf.Part(MESH2, MODEL2.material, name="p", height=v)),
    ("part", int, lambda v: MODEL2.part_dofs(v)),
    ("part", int, lambda v: MODEL2.part_nodes(v)),
    ("part", int, lambda v: MODEL2.part_mesh(v)),
    ("part", int, lambda v: ancf.Constraints.for_model(MODEL2, v)),
    ("a", int, lambda v: ancf.Constraints.for_model(MODEL2).tie(MODEL2, v, 0)),
    ("b", int, lambda v: ancf.Constraints.for_model(MODEL2).join(MODEL2, 0, v, (0.5, 0.5, 0.5))),
    # Scene
    ("dt", float, lambda v: _SCENE.with_dynamics(dt=v)),
    ("rho_inf", float, lambda v: _SCENE.with_dynamics(rho_inf=v)),
    ("t_end", float, lambda v: _SCENE.with_dynamics(t_end=v)),
    ("output_every", int, lambda v: _SCENE.with_dynamics(output_every=v)),
]


def _refused_by_name(call, name, value):
    with pytest.raises(ancf.AncfError) as info:
        call(value)
    assert isinstance(info.value, ancf.InputError)
    msg = str(info.value)
    assert f"{name} must be" in msg, msg
    assert len(msg) < 300, msg  # a huge int is cut in the message


@pytest.mark.parametrize(
    "call",
    [
        lambda: ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1), "ancf_tet", None, 2**64),
        lambda: ancf.Constraints(MESH2).fix_node(2**64),
        lambda: MODEL2.simulate(t_end=1e-3, dt=1e-3, max_iterations=2**64),
        lambda: ancf.SaintVenantKirchhoff(10**400, 0.3, 1000.0),
    ],
    ids=["box-tets_per_cell", "fix_node-node", "simulate-max_iterations", "svk-young_modulus"],
)
def test_ints_past_i64_name_the_argument(call):
    """The issue's four cases: an InputError (an AncfError) naming the argument, with its range."""
    name = {0: "tets_per_cell", 1: "node", 2: "max_iterations", 3: "young_modulus"}
    with pytest.raises(ancf.InputError) as info:
        call()
    msg = str(info.value)
    assert any(f"{n} must be" in msg for n in name.values()), msg


def test_past_i64_message_gives_the_range_and_value():
    with pytest.raises(ancf.InputError) as info:
        ancf.Constraints(MESH2).fix_node(2**64)
    assert "node must be an integer in [-2^63, 2^63), got 18446744073709551616" in str(info.value)
    with pytest.raises(ancf.InputError, match="young_modulus must be a finite number, got 1000"):
        ancf.SaintVenantKirchhoff(10**400, 0.3, 1000.0)


def test_every_int_and_float_argument_is_listed():
    """The table above covers every argument the compiled layer converts with a named
    extractor (`#[pyo3(from_py_with = args::<kind>::<name>)]` in crates/ancf-py/src): a new int
    or float argument must join the table."""
    src = Path(__file__).resolve().parents[1] / "crates" / "ancf-py" / "src"
    if not src.is_dir():
        pytest.skip("no source tree")
    used = set()
    for f in src.glob("*.rs"):
        used |= set(re.findall(r"from_py_with = args::\w+::(\w+)", f.read_text()))
    listed = {n.split("[")[0] for n, _, _ in BIG_ARGUMENT_CALLS}
    assert len(used) >= 40, sorted(used)
    assert used <= listed, f"not in BIG_ARGUMENT_CALLS: {sorted(used - listed)}"


@settings(max_examples=60)
@given(case=st.sampled_from(BIG_ARGUMENT_CALLS), data=st.data())
def test_huge_numbers_are_refused_by_name(case, data):
    name, kind, call = case
    value = data.draw(past_i64 if kind is int else past_float)
    _refused_by_name(call, name, value)


@pytest.mark.parametrize("case", BIG_ARGUMENT_CALLS, ids=lambda c: c[0])
def test_each_argument_refuses_a_huge_number_by_name(case):
    """Every argument once (the hypothesis test samples them): 2**64 for an int argument,
    -(10**400) for a float one."""
    name, kind, call = case
    _refused_by_name(call, name, 2**64 if kind is int else -(10**400))


def test_numpy_integer_scalars():
    """np.int64 works where an int does; np.uint64(2**64 - 1) is refused by name."""
    c = ancf.Constraints(MESH2)
    c.fix_node(np.int64(1))
    c.fix_dofs([np.int64(0), np.uint64(2)], [np.float64(0.0), np.int64(1)])
    assert c.n_rows > 0
    m = ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1), "ancf_tet", None, np.int64(5))
    assert m.n_elements == 5
    assert ancf.SaintVenantKirchhoff(np.int64(10**6), 0.3, np.float32(1000.0)).young_modulus == 1e6
    with pytest.raises(ancf.InputError, match=r"node must be an integer in \[-2\^63, 2\^63\)"):
        c.fix_node(np.uint64(2**64 - 1))
    with pytest.raises(ancf.InputError, match=r"dofs\[1\] must be an integer"):
        c.fix_dofs([0, np.uint64(2**64 - 1)])
    with pytest.raises(ancf.InputError, match="max_iterations must be an integer"):
        MODEL2.simulate(1e-3, 1e-3, max_iterations=np.uint64(2**64 - 1))


def test_uint64_connectivity_past_i64_names_elements():
    """A uint64 connectivity entry past i64 (found while fixing the scalars): named, an
    InputError, not pyo3's OverflowError."""
    m = ancf.Mesh.box((1.0, 1.0, 1.0), (1, 1, 1))
    elements = m.elements.astype(np.uint64)
    elements[0, 0] = 2**64 - 1
    with pytest.raises(ancf.InputError, match="elements must hold integers in"):
        ancf.Mesh.from_arrays("brick", m.nodes, elements)


def test_wrong_types_stay_type_errors_naming_the_argument():
    """A value of another type is still a TypeError (``except TypeError`` keeps working), now
    naming the argument in its message."""
    with pytest.raises(TypeError, match="node must be an integer, got 'a' \\(str\\)"):
        ancf.Constraints(MESH2).fix_node("a")
    with pytest.raises(TypeError, match="young_modulus must be a number"):
        ancf.SaintVenantKirchhoff("x", 0.3, 1000.0)
    with pytest.raises(TypeError, match="dofs must be a sequence of integers"):
        ancf.Constraints(MESH2).fix_dofs("01")
    with pytest.raises(TypeError, match=r"dofs\[0\] must be an integer"):
        ancf.Constraints(MESH2).fix_dofs([0.5])
