"""A battery of bad values fed to every binding: negative, huge, NaN, infinity, wrong type, wrong
shape, out of range. Each must raise an ``ancf.AncfError`` subclass (or a ``TypeError`` for a
wrong type) whose message names the argument; never a Rust panic (``PanicException`` derives
from ``BaseException``, so ``pytest.raises`` below does not catch it and the case fails), never a
crash of the interpreter, never a silent result.

Each case is ``(id, call, pattern)``: ``call()`` must raise, and ``pattern`` (a regular
expression, case-insensitive) must occur in the message.
"""

import math
import re
from pathlib import Path

import numpy as np
import pytest

import ancf

DATA = Path(__file__).parent / "data"

NAN, INF = math.nan, math.inf
HUGE = 10**12


def _mesh():
    return ancf.Mesh.box((2.0, 0.2, 0.2), (2, 1, 1))


MESH = _mesh()
MAT = ancf.SaintVenantKirchhoff(1.2e6, 0.3, 1500.0)
MODEL = ancf.Model(MESH, MAT)
E0 = MESH.reference_state()
ROOT = MESH.nodes_on_plane(0, 0.0)
RED = ancf.Constraints(MESH).reduce()
N = MESH.n_dofs


def _with(a, i, v):
    b = np.array(a, dtype=float)
    b.flat[i] = v
    return b


def _box(**kw):
    args = dict(size=(1.0, 0.1, 0.1), cells=(2, 1, 1))
    args.update(kw)
    return lambda: ancf.Mesh.box(**args)


def _static(*args, **kw):
    return lambda: MODEL.solve_static(*args, **kw)


def _sim(**kw):
    args = dict(t_end=1e-3, dt=1e-3, clamped_nodes=ROOT)
    args.update(kw)
    return lambda: MODEL.simulate(**args)


def _c(method, *args, **kw):
    return lambda: getattr(ancf.Constraints(MESH), method)(*args, **kw)


MESH_CASES = [
    ("box-size-nan", _box(size=(NAN, 0.1, 0.1)), r"size\[0\]"),
    ("box-size-inf", _box(size=(1.0, INF, 0.1)), r"size\[1\]"),
    ("box-size-neg", _box(size=(1.0, 0.1, -1.0)), r"size\[2\]"),
    ("box-size-shape", _box(size=(1.0, 0.1)), r"size"),
    ("box-size-type", _box(size="abc"), r"size"),
    ("box-cells-neg", _box(cells=(-1, 1, 1)), r"cells"),
    ("box-cells-zero", _box(cells=(1, 0, 1)), r"cells"),
    ("box-cells-overflow", _box(cells=(HUGE, HUGE, 1)), r"cells.*limit"),
    ("box-cells-huge", _box(cells=(100000, 100000, 1000)), r"cells.*GB"),
    ("box-cells-i64max", _box(cells=(2**63 - 1, 1, 1)), r"cells"),
    ("box-cells-shape", _box(cells=(1, 1)), r"cells"),
    ("box-cells-type", _box(cells=(1.5, 1, 1)), r"cells"),
    ("box-element", _box(element="nope"), r"element"),
    ("box-origin-nan", _box(origin=(0.0, NAN, 0.0)), r"origin\[1\]"),
    ("box-tets-neg", _box(element="ancf_tet", tets_per_cell=-1), r"tets_per_cell"),
    ("box-tets-huge", _box(element="ancf_tet", tets_per_cell=HUGE), r"tets_per_cell"),
    (
        "arrays-nodes-nan",
        lambda: ancf.Mesh.from_arrays("brick", _with(MESH.nodes, 4, NAN), MESH.elements),
        r"nodes\[1, 1\]",
    ),
    (
        "arrays-nodes-shape",
        lambda: ancf.Mesh.from_arrays("brick", MESH.nodes[:, :2], MESH.elements),
        r"nodes",
    ),
    (
        "arrays-elements-neg",
        lambda: ancf.Mesh.from_arrays("brick", MESH.nodes, -MESH.elements),
        r"elements",
    ),
    (
        "arrays-elements-float",
        lambda: ancf.Mesh.from_arrays("brick", MESH.nodes, MESH.elements * 1.5),
        r"elements",
    ),
    (
        "arrays-elements-range",
        lambda: ancf.Mesh.from_arrays("brick", MESH.nodes, MESH.elements + 99),
        r"element 0 refers to node",
    ),
    (
        "arrays-kind",
        lambda: ancf.Mesh.from_arrays("hex27", MESH.nodes, MESH.elements),
        r"kind",
    ),
    (
        "arrays-reference-nan",
        lambda: ancf.Mesh.from_arrays("brick", MESH.nodes, MESH.elements, _with(E0, 3, NAN)),
        r"reference_state\[3\]",
    ),
    ("evaluate-element-neg", lambda: MESH.evaluate(-1, (0.5, 0.5, 0.5), E0), r"element"),
    ("evaluate-element-huge", lambda: MESH.evaluate(HUGE, (0.5, 0.5, 0.5), E0), r"element"),
    ("evaluate-xi-nan", lambda: MESH.evaluate(0, (NAN, 0.5, 0.5), E0), r"xi"),
    ("evaluate-xi-outside", lambda: MESH.evaluate(0, (2.0, 0.5, 0.5), E0), r"xi.*outside"),
    ("evaluate-xi-shape", lambda: MESH.evaluate(0, (0.5, 0.5), E0), r"xi"),
    ("evaluate-e-nan", lambda: MESH.evaluate(0, (0.5, 0.5, 0.5), _with(E0, 7, NAN)), r"e\[7\]"),
    ("evaluate-e-shape", lambda: MESH.evaluate(0, (0.5, 0.5, 0.5), E0[:-1]), r"\be\b"),
    ("curvature-xi-outside", lambda: MESH.curvature(0, (0.5, -0.5, 0.5), E0), r"xi"),
    ("curvature-element", lambda: MESH.curvature(7, (0.5, 0.5, 0.5), E0), r"element"),
    ("locate-nan", lambda: MESH.locate((NAN, 0.0, 0.0)), r"point"),
    ("locate-outside", lambda: MESH.locate((5.0, 0.0, 0.0)), r"point"),
    ("jump-element", lambda: MESH.interface_jump(0, -1, (1.0, 0.1, 0.1), E0), r"element"),
    ("jump-point-nan", lambda: MESH.interface_jump(0, 1, (NAN, 0.1, 0.1), E0), r"point"),
    ("maxjump-n-neg", lambda: MESH.max_interface_jump(0, 1, E0, n=-1), r"\bn\b"),
    ("maxjump-n-zero", lambda: MESH.max_interface_jump(0, 1, E0, n=0), r"\bn\b"),
    ("maxjump-n-huge", lambda: MESH.max_interface_jump(0, 1, E0, n=HUGE), r"\bn\b"),
    ("maxjump-element", lambda: MESH.max_interface_jump(0, HUGE, E0), r"element"),
    ("vtu-subdiv-zero", lambda: MESH.write_vtu("/nonexistent/x.vtu", E0, 0), r"subdivisions"),
    ("vtu-subdiv-neg", lambda: MESH.write_vtu("/nonexistent/x.vtu", E0, -2), r"subdivisions"),
    ("vtu-subdiv-huge", lambda: MESH.write_vtu("/nonexistent/x.vtu", E0, HUGE), r"subdivisions"),
    ("vtu-e-nan", lambda: MESH.write_vtu("/nonexistent/x.vtu", _with(E0, 0, NAN)), r"e\[0\]"),
    ("plane-axis-neg", lambda: MESH.nodes_on_plane(-1, 0.0), r"axis"),
    ("plane-axis-range", lambda: MESH.nodes_on_plane(3, 0.0), r"axis"),
    ("plane-value-nan", lambda: MESH.nodes_on_plane(0, NAN), r"value"),
    ("with-reference-nan", lambda: MESH.with_reference_state(_with(E0, 1, INF)), r"reference"),
    (
        "mapped-reference-shape",
        lambda: MESH.with_mapped_reference(lambda x: (x[:, :2], np.zeros((len(x), 3, 3)))),
        r"mapped positions",
    ),
    (
        "mapped-reference-nan",
        lambda: MESH.with_mapped_reference(lambda x: (x * NAN, np.zeros((len(x), 3, 3)))),
        r"\bx\b",
    ),
]

GOOD_MATERIAL = dict(young_modulus=1e6, poisson_ratio=0.3, density=1000.0)
MATERIAL_CASES = [
    (f"{cls.__name__}-{k}-{v}", (lambda c=cls, k=k, v=v: c(**{**GOOD_MATERIAL, k: v})), k)
    for cls in (ancf.SaintVenantKirchhoff, ancf.NeoHookean)
    for k, bad in [
        ("young_modulus", [NAN, INF, -1.0]),
        ("poisson_ratio", [NAN, 0.5, -1.0]),
        ("density", [NAN, -INF, 0.0]),
        ("damping", [NAN, INF, -1.0]),
    ]
    for v in bad
] + [
    ("second_pk-shape", lambda: MAT.second_pk(F=np.eye(2)), r"\bF\b"),
    ("second_pk-nan", lambda: MAT.second_pk(F=np.eye(3) * NAN), r"F\[0, 0\]"),
    ("energy_density-type", lambda: MAT.energy_density(F="eye"), r"\bF\b"),
    ("energy_density-inf", lambda: MAT.energy_density(F=_with(np.eye(3), 4, INF)), r"F\[1, 1\]"),
]

MODEL_CASES = [
    ("model-quadrature-neg", lambda: ancf.Model(MESH, MAT, quadrature=-1), r"quadrature"),
    ("model-quadrature-zero", lambda: ancf.Model(MESH, MAT, quadrature=0), r"quadrature"),
    ("model-quadrature-huge", lambda: ancf.Model(MESH, MAT, quadrature=HUGE), r"quadrature"),
    ("model-material-type", lambda: ancf.Model(MESH, "steel"), r"material"),
    ("model-mesh-type", lambda: ancf.Model("mesh", MAT), r"mesh"),
    ("tangent-nan", lambda: MODEL.tangent_stiffness(_with(E0, 2, NAN)), r"e\[2\]"),
    ("tangent-shape", lambda: MODEL.tangent_stiffness(E0[:5]), r"\be\b"),
    ("gravity-inf", lambda: MODEL.gravity_forces((0, 0, INF)), r"\bg\b"),
    ("internal-nan", lambda: MODEL.internal_forces(_with(E0, 0, NAN)), r"\be\["),
    ("energy-shape", lambda: MODEL.strain_energy(np.zeros((N, 2))), r"\be\b"),
    ("traction-axis", lambda: MODEL.traction_forces(-1, 1.0, (0, 0, 1.0)), r"axis"),
    ("traction-axis-range", lambda: MODEL.traction_forces(5, 1.0, (0, 0, 1.0)), r"axis"),
    ("traction-value", lambda: MODEL.traction_forces(0, NAN, (0, 0, 1.0)), r"value"),
    ("traction-nan", lambda: MODEL.traction_forces(0, 2.0, (0, 0, NAN)), r"traction"),
    ("static-clamped-neg", _static([-1]), r"clamped_nodes"),
    ("static-clamped-huge", _static([HUGE]), r"clamped_nodes"),
    ("static-clamped-str", _static("left"), r"clamped_nodes"),
    ("static-clamped-float", _static([0.5]), r"clamped_nodes"),
    ("static-no-supports", _static([]), r"no supports"),
    ("static-nodal-neg", _static(ROOT, nodal_forces={-1: (0, 0, 1.0)}), r"nodal_forces"),
    ("static-nodal-key", _static(ROOT, nodal_forces={"a": (0, 0, 1.0)}), r"nodal_forces"),
    ("static-nodal-nan", _static(ROOT, nodal_forces={3: (0, NAN, 1.0)}), r"nodal_forces\[3\]"),
    ("static-nodal-range", _static(ROOT, nodal_forces={HUGE: (0, 0, 1.0)}), r"nodal_forces"),
    ("static-gravity-inf", _static(ROOT, gravity=(0, 0, INF)), r"gravity"),
    ("static-gravity-shape", _static(ROOT, gravity=(0, 0)), r"gravity"),
    ("static-load-steps-neg", _static(ROOT, load_steps=-1), r"load_steps"),
    ("static-load-steps-zero", _static(ROOT, load_steps=0), r"load_steps"),
    ("static-load-steps-huge", _static(ROOT, load_steps=HUGE), r"load_steps"),
    ("static-forces-nan", _static(ROOT, forces=_with(np.zeros(N), 9, NAN)), r"forces\[9\]"),
    ("static-forces-shape", _static(ROOT, forces=np.zeros(3)), r"forces"),
    ("static-fixed-neg", _static(ROOT, fixed_dofs=[-1]), r"fixed_dofs"),
    ("static-fixed-huge", _static(ROOT, fixed_dofs=[HUGE]), r"fixed_dofs"),
    ("static-maxit-neg", _static(ROOT, max_iterations=-1), r"max_iterations"),
    ("static-tol-nan", _static(ROOT, tolerance=NAN), r"tolerance"),
    ("static-tol-neg", _static(ROOT, tolerance=-1.0), r"tolerance"),
    ("static-tol-zero", _static(ROOT, tolerance=0.0), r"tolerance"),
    ("sim-tol-neg", _sim(tolerance=-1.0), r"tolerance"),
    ("static-constraints-type", _static(ROOT, constraints="c"), r"constraints"),
    ("sim-t_end-nan", _sim(t_end=NAN), r"t_end"),
    ("sim-t_end-inf", _sim(t_end=INF), r"t_end"),
    ("sim-t_end-neg", _sim(t_end=-1.0), r"t_end"),
    ("sim-dt-nan", _sim(dt=NAN), r"\bdt\b"),
    ("sim-dt-zero", _sim(dt=0.0), r"\bdt\b"),
    ("sim-dt-neg", _sim(dt=-1e-3), r"\bdt\b"),
    ("sim-dt-type", _sim(dt="fast"), r"\bdt\b"),
    ("sim-clamped-neg", _sim(clamped_nodes=[-1]), r"clamped_nodes"),
    ("sim-clamped-huge", _sim(clamped_nodes=[HUGE]), r"clamped_nodes"),
    ("sim-state-nan", _sim(initial_state=_with(E0, 5, NAN)), r"initial_state\[5\]"),
    ("sim-state-shape", _sim(initial_state=E0[:3]), r"initial_state"),
    ("sim-velocity-inf", _sim(initial_velocity=_with(np.zeros(N), 0, INF)), r"initial_velocity"),
    ("sim-gravity-inf", _sim(gravity=[0, 0, INF]), r"gravity\[2\]"),
    ("sim-gravity-nan", _sim(gravity=[NAN, 0, 0]), r"gravity\[0\]"),
    ("sim-rho-nan", _sim(rho_inf=NAN), r"rho_inf"),
    ("sim-rho-range", _sim(rho_inf=2.0), r"rho_inf"),
    ("sim-probes-nan", _sim(probes=[(NAN, 0, 0)]), r"probes"),
    ("sim-probes-shape", _sim(probes=[(1.0, 0.1)]), r"probes"),
    ("sim-probes-outside", _sim(probes=[(5.0, 5.0, 5.0)]), r"probes"),
    ("sim-forces-nan", _sim(forces=_with(np.zeros(N), 1, NAN)), r"forces\[1\]"),
    ("sim-maxit-neg", _sim(max_iterations=-1), r"max_iterations"),
    ("sim-maxit-huge", _sim(max_iterations=HUGE), r"max_iterations"),
    ("sim-tol-inf", _sim(tolerance=INF), r"tolerance"),
    ("sim-callback-type", _sim(callback=3), r"callback"),
    ("sim-states-every-zero", _sim(states_every=0), r"states_every"),
    ("sim-states-every-neg", _sim(states_every=-2), r"states_every"),
]

CONSTRAINT_CASES = [
    ("cc-element-neg", _c("curvature_continuity", -1, 1, node=1), r"element"),
    ("cc-element-huge", _c("curvature_continuity", 0, HUGE, node=1), r"element"),
    ("cc-node-neg", _c("curvature_continuity", 0, 1, node=-1), r"node"),
    ("cc-node-range", _c("curvature_continuity", 0, 1, node=HUGE), r"node"),
    ("cc-point-nan", _c("curvature_continuity", 0, 1, point=(NAN, 0, 0)), r"point"),
    ("cc-none", _c("curvature_continuity", 0, 1), r"node= or point="),
    ("cc-components", _c("curvature_continuity", 0, 1, node=1, components=[(0, 1)]), r"compon"),
    ("cc-components-neg", _c("curvature_continuity", 0, 1, node=1, components=[(-1, 2)]), r"comp"),
    ("cc-axes-neg", _c("curvature_continuity", 0, 1, node=1, axes=[-1]), r"axes"),
    ("cc-axes-range", _c("curvature_continuity", 0, 1, node=1, axes=[3]), r"axes"),
    ("cc-point_b-nan", _c("curvature_continuity", 0, 1, node=1, point_b=(0, INF, 0)), r"point_b"),
    ("gc-gradients", _c("gradient_continuity", 0, 1, node=1, gradients=[0]), r"gradient"),
    ("gc-gradients-neg", _c("gradient_continuity", 0, 1, node=1, gradients=[-1]), r"gradient"),
    ("gc-direction-nan", _c("gradient_continuity", 0, 1, node=1, direction=(NAN, 0, 0)), r"dir"),
    ("pc-element", _c("position_continuity", 0, 9, node=1), r"element"),
    ("fix-node-neg", _c("fix_node", -1), r"node"),
    ("fix-node-huge", _c("fix_node", HUGE), r"node"),
    ("fix-dofs-neg", _c("fix_dofs", [-1]), r"dofs"),
    ("fix-dofs-huge", _c("fix_dofs", [HUGE]), r"dof"),
    ("fix-dofs-values-nan", _c("fix_dofs", [0], [NAN]), r"values"),
    ("slip-nodes-neg", _c("slip_plane", [-1], (0, 0, 1.0)), r"nodes"),
    ("slip-normal-nan", _c("slip_plane", [0], (0, 0, NAN)), r"normal"),
    ("slip-normal-zero", _c("slip_plane", [0], (0, 0, 0.0)), r"normal"),
    ("slip-offset-nan", _c("slip_plane", [0], (0, 0, 1.0), offset=NAN), r"offset"),
    ("slip-offset-type", _c("slip_plane", [0], (0, 0, 1.0), offset="x"), r"offset"),
    ("prescribe-axis-neg", _c("prescribe_position", 0, -1, 0.0, node=0), r"axis"),
    ("prescribe-axis-range", _c("prescribe_position", 0, 3, 0.0, node=0), r"axis"),
    ("prescribe-value-inf", _c("prescribe_position", 0, 0, INF, node=0), r"value"),
    ("prescribe-element", _c("prescribe_position", HUGE, 0, 0.0, node=0), r"element"),
    ("linear-C-cols", _c("linear", C=np.ones((1, 3)), d=[0.0]), r"\bC\b"),
    ("linear-C-nan", _c("linear", C=_with(np.zeros((1, N)), 0, NAN), d=[0.0]), r"\bC\b"),
    ("linear-C-type", _c("linear", C="abc", d=[0.0]), r"\bC\b"),
    ("linear-d-nan", _c("linear", C=np.eye(1, N), d=[NAN]), r"\bd\["),
    ("linear-d-shape", _c("linear", C=np.eye(1, N), d=[0.0, 1.0]), r"\bd\b"),
    ("expand-q-shape", lambda: RED.expand(np.zeros(3)), r"\bq\b"),
    ("expand-q-nan", lambda: RED.expand(_with(np.zeros(RED.n_reduced), 0, NAN)), r"q\[0\]"),
    ("expand-t-nan", lambda: RED.expand(np.zeros(RED.n_reduced), t=NAN), r"\bt\b"),
    ("project-e-nan", lambda: RED.project(_with(E0, 0, NAN)), r"e\[0\]"),
    ("e_p-t-inf", lambda: RED.e_p(INF), r"\bt\b"),
    ("e_p-derivative-neg", lambda: RED.e_p(0.0, -1), r"derivative"),
    ("e_p-derivative-range", lambda: RED.e_p(0.0, 3), r"derivative"),
    ("violation-t-nan", lambda: RED.violation(E0, NAN), r"\bt\b"),
]

TIME_FUNCTION_CASES = [
    ("tf-constant-nan", lambda: ancf.TimeFunction.constant(NAN), r"value"),
    ("tf-harmonic-amplitude", lambda: ancf.TimeFunction.harmonic(NAN, 1.0), r"amplitude"),
    ("tf-harmonic-omega", lambda: ancf.TimeFunction.harmonic(1.0, INF), r"omega"),
    ("tf-harmonic-phase", lambda: ancf.TimeFunction.harmonic(1.0, 1.0, phase=NAN), r"phase"),
    ("tf-harmonic-offset", lambda: ancf.TimeFunction.harmonic(1.0, 1.0, offset=INF), r"offset"),
    ("tf-polynomial-nan", lambda: ancf.TimeFunction.polynomial([1.0, NAN]), r"coefficients\[1\]"),
    ("tf-table-decreasing", lambda: ancf.TimeFunction.table([1, 0], [0, 1]), r"increase"),
    ("tf-table-lengths", lambda: ancf.TimeFunction.table([0, 1], [0]), r"length"),
    ("tf-table-empty", lambda: ancf.TimeFunction.table([], []), r"length"),
    ("tf-table-nan", lambda: ancf.TimeFunction.table([0, NAN], [0, 1]), r"\bt\[1\]"),
    ("tf-table-v-inf", lambda: ancf.TimeFunction.table([0, 1], [0, INF]), r"\bv\[1\]"),
    ("tf-call-nan", lambda: ancf.TimeFunction.constant(1.0)(NAN), r"\bt\b"),
    ("tf-table-type", lambda: ancf.TimeFunction.table("ab", [0, 1]), r"\bt\b"),
]

PENDULUM = (DATA / "short_bar_dynamic.toml").read_text()


def _scene_dict(section, key, value):
    d = ancf.Scene.from_toml(PENDULUM).to_dict()
    d[section][key] = value
    return lambda: ancf.Scene.from_dict(d)


SCENE = ancf.Scene.from_toml(PENDULUM)

SCENE_CASES = [
    ("scene-toml", lambda: ancf.Scene.from_toml("[mesh]\ncells = 3"), r"cells|mesh"),
    ("scene-file", lambda: ancf.Scene.from_file("/nonexistent/scene.toml"), r"scene\.toml"),
    ("scene-dict-density-nan", _scene_dict("material", "density", NAN), r"material\.density"),
    ("scene-dict-dt-inf", _scene_dict("dynamics", "dt", INF), r"dynamics\.dt"),
    ("scene-dict-size-nan", _scene_dict("mesh", "size", [1.0, NAN, 0.1]), r"mesh\.size\[1\]"),
    ("scene-dict-cells-neg", _scene_dict("mesh", "cells", [-1, 1, 1]), r"cells"),
    (
        "scene-dict-cells-huge",
        lambda: _scene_dict("mesh", "cells", [HUGE, HUGE, 1])().run(),
        r"cells",
    ),
    ("scene-dict-type", lambda: ancf.Scene.from_dict({"mesh": object()}), r"scene dict"),
    ("scene-with-dt-nan", lambda: SCENE.with_dynamics(dt=NAN), r"\bdt\b"),
    ("scene-with-t_end-inf", lambda: SCENE.with_dynamics(t_end=INF), r"t_end"),
    ("scene-with-output-neg", lambda: SCENE.with_dynamics(output_every=-1), r"output_every"),
    ("scene-with-output-zero", lambda: SCENE.with_dynamics(output_every=0), r"output_every"),
    ("scene-with-rho-nan", lambda: SCENE.with_dynamics(rho_inf=NAN), r"rho_inf"),
    ("scene-run-callback", lambda: SCENE.run(callback=5), r"callback"),
]

ALL_CASES = (
    MESH_CASES + MATERIAL_CASES + MODEL_CASES + CONSTRAINT_CASES + TIME_FUNCTION_CASES + SCENE_CASES
)


@pytest.mark.parametrize("call, pattern", [c[1:] for c in ALL_CASES], ids=[c[0] for c in ALL_CASES])
def test_bad_input_raises_a_named_error(call, pattern):
    with pytest.raises((ancf.AncfError, TypeError)) as info:
        call()
    # pyo3 names a failed argument conversion in a note ("while processing 'dt'"), shown
    # under the message in a traceback
    msg = " ".join([str(info.value), *getattr(info.value, "__notes__", [])])
    assert "Error {" not in msg and "Some(" not in msg, f"a Rust debug dump: {msg}"
    assert re.search(pattern, msg, re.IGNORECASE), msg


def test_a_wrong_type_is_a_type_error_or_an_input_error():
    """Wrong types: a TypeError (pyo3's, naming the argument) or an InputError (ours)."""
    with pytest.raises(TypeError, match="cells"):
        ancf.Mesh.box((1, 0.1, 0.1), "abc")
    with pytest.raises(ancf.InputError, match="size"):
        ancf.Mesh.box("abc", (1, 1, 1))


def test_huge_box_is_refused_with_the_size_it_would_take():
    """The issue's two reproductions: a capacity-overflow panic and an aborted interpreter."""
    with pytest.raises(ancf.InputError, match=r"cells.*the limit is 20000000 DOF"):
        ancf.Mesh.box((1, 0.1, 0.1), (10**12, 10**12, 1))
    with pytest.raises(ancf.InputError, match=r"100\d+ nodes and \d+ DOF \(about [\d.]+ GB\)"):
        ancf.Mesh.box((1, 0.1, 0.1), (100000, 100000, 1000))


def test_evaluate_extrapolates_only_on_request():
    """Outside [0, 1]^3 (tolerance 1e-9) evaluate refuses unless extrapolate=True; on the boundary
    it evaluates."""
    e = E0
    r, _ = MESH.evaluate(0, (1.0 + 1e-12, 0.5, 0.5), e)
    assert np.allclose(r, (1.0, 0.1, 0.1))
    r, _ = MESH.evaluate(0, (2.0, 0.5, 0.5), e, extrapolate=True)
    assert np.allclose(r, (2.0, 0.1, 0.1))


def test_time_function_table_message_is_plain():
    with pytest.raises(ancf.InputError) as info:
        ancf.TimeFunction.table([1, 0], [0, 1])
    assert str(info.value).startswith("invalid input: time function table: the times must increase")


# The same bad values through a TOML file (the CLI), a dict (`Scene.from_dict`, the JSON path)
# and `Model.simulate`'s arguments: each is refused naming the same field / argument and the
# value, in one style: `<field> must be <rule>, got <value>`; the TOML file's error adds
# `(<file>:<line>)`, the line and a caret (issue 24 point 7).
SAME_RANGES = [
    # (field in [dynamics], bad value, what the message says after the field)
    ("dt", 0.0, r"must be positive and finite, got 0"),
    ("dt", -1e-3, r"must be positive and finite, got -0\.001"),
    ("t_end", 0.0, r"must be positive and finite, got 0"),
    ("t_end", -1.0, r"must be positive and finite, got -1"),
    ("rho_inf", 1.5, r"must be in \[0, 1\], got 1\.5"),
    ("tolerance", 2.0, r"must be in \(0, 1\), got 2"),
]


def _toml_value(x):
    return repr(float(x))


@pytest.mark.parametrize(
    "field, value, rule", SAME_RANGES, ids=[f"{f}={v}" for f, v, _ in SAME_RANGES]
)
def test_cli_dict_and_python_refuse_the_same_values(tmp_path, field, value, rule):
    import subprocess
    import sys

    text = PENDULUM
    if f"{field} = " in text:
        text = re.sub(rf"^{field} = .*$", f"{field} = {_toml_value(value)}", text, flags=re.M)
    else:
        text = text.replace("[dynamics]\n", f"[dynamics]\n{field} = {_toml_value(value)}\n")
    path = tmp_path / "scene.toml"
    path.write_text(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if s.startswith(f"{field} = "))
    # the CLI (the wheel's `ancf`, the Rust CLI's code)
    cmd = [sys.executable, "-m", "ancf", "check", str(path)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1, proc.stderr
    cite = rf"dynamics\.{field} {rule} \({re.escape(str(path))}:{line}\)"
    assert re.search(cite, proc.stderr), proc.stderr
    assert f"{line} | {field} = " in proc.stderr and "^" in proc.stderr, proc.stderr
    # Scene.from_toml and Scene.from_dict (JSON)
    with pytest.raises(ancf.SceneError, match=rf"dynamics\.{field} {rule}"):
        ancf.Scene.from_toml(text)
    d = ancf.Scene.from_toml(PENDULUM).to_dict()
    d["dynamics"][field] = value
    with pytest.raises(ancf.SceneError, match=rf"dynamics\.{field} {rule}") as info:
        ancf.Scene.from_dict(d)
    assert "line" not in str(info.value), info.value
    # the Python API's argument of the same name
    with pytest.raises(ancf.InputError, match=rf"(?<![.\w]){field} {rule}"):
        _sim(**{field: value})()


def test_scene_errors_speak_no_serde():
    """No serde type names (`usize`, `f64`, "invalid type") in any scene message."""
    d = ancf.Scene.from_toml(PENDULUM).to_dict()
    cases = [
        (("mesh", "cells", [-1, 1, 1]), r"mesh\.cells\[0\] must be a positive integer, got -1"),
        (("material", "density", "a"), r"material\.density must be a number, got \"a\""),
        (
            ("dynamics", "output_every", 1.5),
            r"dynamics\.output_every must be a positive integer, got 1\.5",
        ),
        (
            ("dynamics", "dtt", 1.0),
            r"dynamics\.dtt is not a field of \[dynamics\] \(did you mean `dt`\?\)",
        ),
    ]
    for (section, key, value), pattern in cases:
        e = {k: (dict(v) if isinstance(v, dict) else v) for k, v in d.items()}
        e[section][key] = value
        with pytest.raises(ancf.SceneError) as info:
            ancf.Scene.from_dict(e)
        msg = str(info.value)
        assert re.search(pattern, msg), msg
        for word in ("usize", "f64", "invalid type", "invalid value"):
            assert word not in msg, msg
