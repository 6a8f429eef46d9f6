"""ancf: ANCF finite elements for soft and fluid bodies.

Global coordinates: node ``k`` owns ``e[12k:12k+12] = [r, r_X1, r_X2, r_X3]`` (position and its
gradients with respect to the structure coordinates X) for ANCF elements.

Quick start::

    import ancf
    mesh = ancf.Mesh.box((1.0, 0.1, 0.1), (8, 1, 1))
    model = ancf.Model(mesh, ancf.SaintVenantKirchhoff(1e7, 0.3, 1000.0))
    root = mesh.nodes_on_plane(0, 0.0)
    tip = model.traction_forces(0, 1.0, (0.0, 0.0, -100.0))
    e = model.solve_static(root, forces=tip)
    r, F = mesh.evaluate(7, (1.0, 0.5, 0.5), e)
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from . import _ancf, _progress, errors, io, scenes
from ._columns import NOT_PROBES
from ._status import Status
from .errors import *  # noqa: F403 (the exceptions, re-exported through errors.__all__)
from .errors import InputError
from .studies import Run, study

__all__ = [
    "Mesh",
    "Model",
    "Part",
    "Body",
    "Joint",
    "Constraints",
    "Reduction",
    "TimeFunction",
    "Scene",
    "work_precision",
    "scene_schema",
    "Material",
    "SaintVenantKirchhoff",
    "NeoHookean",
    "NewtonianFluid",
    *errors.__all__,
    "Status",
    "scenes",
    "study",
    "Run",
    "__version__",
]

__version__ = _ancf.__version__

#: A mesh of one element kind; build it with ``Mesh.box``, ``Mesh.from_arrays`` or
#: ``Mesh.from_file`` (meshio, see :mod:`ancf.io`).
Mesh = _ancf.Mesh
# File import is Python (numpy + meshio) ending in Mesh.from_arrays; attached here so that
# ``ancf.Mesh.from_file(path, tet_element="ancf_tet")`` keeps working.
Mesh.from_file = staticmethod(io.read_mesh)
#: Any registered law by its scene name with the scene's ``[material]`` fields as keyword
#: arguments: ``Material("neo_hookean", young_modulus=1e7, poisson_ratio=0.3, density=1000.0)``
#: (the base of the named classes below).
Material = _ancf.Material
#: St. Venant-Kirchhoff solid ``(young_modulus, poisson_ratio, density)``.
SaintVenantKirchhoff = _ancf.SaintVenantKirchhoff
#: Compressible Neo-Hookean solid ``(young_modulus, poisson_ratio, density)``.
NeoHookean = _ancf.NeoHookean
#: Newtonian fluid ``(density, viscosity, bulk_modulus, bulk_viscosity=0.0)``: Cauchy stress
#: ``-p I + 2 mu D + lambda_v tr(D) I`` with the penalty pressure ``p = -k (J - 1)``.
NewtonianFluid = _ancf.NewtonianFluid
#: Builder of linear constraints ``C e = d(t)`` on a mesh: position, gradient and curvature
#: continuity (per scalar component, at nodes or any reference points), fixed coordinates,
#: slip planes, raw rows; ``reduce()`` eliminates them: ``e = B q + e_p(t)``.
Constraints = _ancf.Constraints
#: Result of ``Constraints.reduce()``: ``n_full``, ``n_reduced``, ``rank``, ``B`` (scipy.sparse),
#: ``redundant`` (names of dropped rows), ``expand(q, t=0.0)``, ``project(e)``, ``e_p(t)``.
Reduction = _ancf.Reduction
#: Scalar function of time (constant, harmonic, polynomial, table) for constraint offsets.
TimeFunction = _ancf.TimeFunction
#: A scene file: ``Scene.from_file(path)``, ``scene.run(callback=None, states=False,
#: progress=False, out_dir=None)`` -> probe series as numpy arrays, the final state and the
#: summary; ``out_dir`` writes the files ``ancf run --out`` writes.
Scene = _ancf.Scene


def _tolerance(tolerance, tol):
    """The Newton tolerance from ``tolerance=`` or its older alias ``tol=`` (one of them)."""
    if tol is None:
        return tolerance
    if tolerance is not None:
        raise TypeError("give tolerance= or its alias tol=, not both")
    return tol


def _optional(convert, value):
    return None if value is None else convert(value)


def _int(value, name: str) -> int:
    """An integer argument (a bool or a float with a fraction is refused, naming ``name``)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        try:
            as_float = float(value)
        except (TypeError, ValueError):
            raise TypeError(f"{name} must be an integer, got {value!r}") from None
        if not as_float.is_integer():
            raise InputError(f"invalid input: {name} must be an integer, got {value!r}")
        return int(as_float)
    return int(value)


def _ints(values, name: str) -> list[int]:
    """A sequence of integers (node or DOF indices), naming ``name`` when it is not one."""
    if isinstance(values, (str, bytes)):
        raise TypeError(f"{name} must be a sequence of integers, got {values!r}")
    try:
        items = list(np.asarray(values).ravel()) if isinstance(values, np.ndarray) else list(values)
    except TypeError:
        raise TypeError(f"{name} must be a sequence of integers, got {values!r}") from None
    return [_int(v, f"{name}[{i}]") for i, v in enumerate(items)]


def _csc(parts) -> sp.csc_matrix:
    data, indices, indptr, shape = parts
    return sp.csc_matrix(
        (data, np.asarray(indices, dtype=np.int64), np.asarray(indptr, dtype=np.int64)), shape=shape
    )


class Part:
    """A mesh with its material and element technology, named: one part of a model of several
    (:meth:`Model.from_parts`). The arguments are those of :class:`Model` (the same conversion:
    a ``NewtonianFluid`` sized by ``gravity`` and ``height`` likewise).

    Parameters
    ----------
    mesh : Mesh
    material : Material
    name : str
        The part's name (keyword only): the parts of a model have distinct names, which
        ``Model.part_dofs``, ``Constraints.tie`` and the per-part VTU files use.
    quadrature, gravity, height : optional
        As for :class:`Model`.
    """

    def __init__(
        self, mesh, material, *, name: str, quadrature: int | None = None, gravity=None, height=None
    ):
        self.mesh = mesh
        self.material = material
        self._inner = _ancf.Part(
            mesh, material, name=name, quadrature=quadrature, gravity=gravity, height=height
        )

    @property
    def name(self) -> str:
        """The part's name."""
        return self._inner.name

    @property
    def n_dofs(self) -> int:
        """Number of nodal coordinates of the part."""
        return self._inner.n_dofs

    def __repr__(self) -> str:
        return f"Part({self.mesh!r}, {self.material!r}, name={self.name!r})"


class Body:
    """A rigid body for :meth:`Model.simulate` (``bodies=[...]``), as a scene's ``[[body]]``:
    ``mass`` (kg), ``inertia`` about its centre of mass in its axes (kg m^2: the principal
    moments (3,) or the tensor (3, 3)), ``position`` of the centre (3,) and ``orientation``
    (3, 3) whose columns are the body axes in world coordinates (default the identity). It
    starts at rest; the run's state holds its 12 natural coordinates ``[r, u1, u2, u3]`` after
    the model's (``out["state"][model.n_dofs + 12 * i:][:12]``)."""

    def __init__(self, mass: float, inertia, position, orientation=None, *, name: str = ""):
        self.mass = float(mass)
        i = np.asarray(inertia, dtype=float)
        if i.shape == (3,):
            i = np.diag(i)
        if i.shape != (3, 3):
            raise InputError(
                f"invalid input: inertia must have shape (3,) or (3, 3), got {i.shape}"
            )
        self.inertia = i
        self.position = np.asarray(position, dtype=float)
        if self.position.shape != (3,):
            raise InputError(
                f"invalid input: position must have shape (3,), got {self.position.shape}"
            )
        r = np.eye(3) if orientation is None else np.asarray(orientation, dtype=float)
        if r.shape != (3, 3):
            raise InputError(f"invalid input: orientation must have shape (3, 3), got {r.shape}")
        self.orientation = r
        self.name = name

    def _arg(self) -> tuple:
        return (
            self.mass,
            tuple(self.inertia.ravel()),
            tuple(self.position),
            tuple(self.orientation.ravel()),
        )

    def __repr__(self) -> str:
        return f"Body({self.name or '?'}, mass={self.mass}, position={self.position.tolist()})"


class Joint:
    """A joint of a :class:`Body` for :meth:`Model.simulate` (``joints=[...]``), as a scene's
    ``[[joint]]``: ``Joint("spherical", body, point, part="stiff")`` joins the body's point at
    the world point ``point`` (t = 0) to the material point ``point`` of that part (a name or
    an index; three linear rows, eliminated with the constraints); without ``part`` the body
    point is held at ``point`` (a ball joint to the ground). ``Joint("revolute", body, point,
    axis=...)``: about a ground axis through ``point``; ``Joint("fixed", body)``: welded to the
    ground. ``body`` is the :class:`Body` (one of ``bodies``) or its index."""

    def __init__(self, kind: str, body, point=None, *, part=None, axis=None):
        self.kind, self.body, self.point, self.part, self.axis = kind, body, point, part, axis

    def _arg(self, model, bodies: list, k: int) -> tuple:
        b = self.body
        if isinstance(b, Body):
            found = [i for i, x in enumerate(bodies) if x is b]
            if not found:
                raise InputError(f"invalid input: joints[{k}].body: {b!r} is not one of bodies")
            b = found[0]
        else:
            b = _int(b, f"joints[{k}].body")
        part = self.part
        if isinstance(part, str):
            if part not in model.parts:
                raise InputError(
                    f"invalid input: joints[{k}].part: the model has no part named {part!r} "
                    f"(its parts: {', '.join(map(repr, model.parts))})"
                )
            part = model.parts.index(part)
        elif part is not None:
            part = _int(part, f"joints[{k}].part")

        def vec(v, what):
            if v is None:
                return None
            a = np.asarray(v, dtype=float)
            if a.shape != (3,):
                raise InputError(f"invalid input: joints[{k}].{what} must have shape (3,)")
            return tuple(a)

        return (str(self.kind), b, part, vec(self.point, "point"), vec(self.axis, "axis"))

    def __repr__(self) -> str:
        return f"Joint({self.kind!r}, {self.body!r}, {self.point!r}, part={self.part!r})"


class Model:
    """A mesh with a material: mass matrix, forces, tangent and static solutions.

    A model of several parts (:meth:`Model.from_parts`) has the parts' coordinates side by side
    (part 0's first) and its nodes numbered likewise: ``clamped_nodes``, ``nodal_forces`` and
    ``probes`` are global (``part_nodes`` gives a part's node numbers), ``write_vtu`` writes one
    file per part, and ``Constraints.for_model(model, part)`` builds constraints and ties.

    Parameters
    ----------
    mesh : Mesh
    material : Material (SaintVenantKirchhoff, NeoHookean, NewtonianFluid, ...)
    quadrature : int, optional
        Gauss points per direction (default: the element's rule, 4 x 4 x 4 for the brick).
    gravity : array_like (3,), optional
        The run's gravity, for the element technology's defaults of a ``NewtonianFluid`` that
        leaves them unset (the scene's, from one core function: on a hex8 mesh
        ``"mixed_constant"``, ``pressure_stabilization=0`` and the hourglass modulus
        ``0.2 rho |g| h``, sized as the scene's ``loads.gravity`` sizes it; None: 0).
    height : float, optional
        The fluid's height h in that modulus (default: the mesh's extent in z, as a scene
        without a container).
    """

    def __init__(self, mesh, material, quadrature: int | None = None, gravity=None, height=None):
        self._mesh = mesh
        self._material = material
        self._parts: list[Part] | None = None
        self._inner = _ancf.Model(mesh, material, quadrature, gravity, height)

    @classmethod
    def from_parts(cls, parts) -> Model:
        """A model of the given :class:`Part` s (distinct names), their coordinates side by side
        in this order. A model of one part is the model ``Model(mesh, material)`` of its mesh
        and material (the same forces to the bit)."""
        parts = list(parts)
        for i, p in enumerate(parts):
            if not isinstance(p, Part):
                raise TypeError(f"parts[{i}] must be an ancf.Part, got {type(p).__name__}")
        self = cls.__new__(cls)
        self._parts = parts
        one = len(parts) == 1
        self._mesh = parts[0].mesh if one else None
        self._material = parts[0].material if one else None
        self._inner = _ancf.Model.from_parts([p._inner for p in parts])
        return self

    def _one(self, what: str):
        if self.n_parts > 1:
            raise InputError(
                f"invalid input: Model.{what}: the model has {self.n_parts} parts "
                f"({', '.join(map(repr, self.parts))}); ask the part (model.part_mesh(part))"
            )

    @property
    def mesh(self):
        """The mesh (of a model of one part; a model of several: ``part_mesh(part)``)."""
        self._one("mesh")
        return self._mesh

    @property
    def material(self):
        """The material (of a model of one part)."""
        self._one("material")
        return self._material

    @property
    def parts(self) -> list[str]:
        """The parts' names, in the order of their coordinates (``[""]`` for ``Model(mesh,
        material)``)."""
        return self._inner.parts

    @property
    def n_parts(self) -> int:
        """Number of parts."""
        return self._inner.n_parts

    @property
    def n_nodes(self) -> int:
        """Number of nodes of all parts."""
        return self._inner.n_nodes

    def part_dofs(self, part) -> slice:
        """The global coordinates of ``part`` (a name or an index) as a slice: ``e[model.part_dofs
        ("soft")]`` is that part's state (a view)."""
        start, stop = self._inner.part_dofs(part)
        return slice(start, stop)

    def part_nodes(self, part) -> range:
        """The global node numbers of ``part`` (a name or an index): its node ``i`` is the
        model's node ``model.part_nodes(part)[i]``."""
        start, stop = self._inner.part_nodes(part)
        return range(start, stop)

    def part_mesh(self, part):
        """The :class:`Mesh` of ``part`` (a name or an index)."""
        return self._inner.part_mesh(part)

    def probe(
        self,
        e,
        kind: str = "position",
        point=None,
        *,
        part=None,
        velocity=None,
        elements=None,
        direction=None,
    ) -> np.ndarray:
        """A scene probe of any kind at the reference point ``point`` of ``part`` (a name or an
        index; default the first part whose mesh holds the point), read at the state ``e``
        (n_dofs,) or at every row of ``e`` (k, n_dofs), e.g. ``out["states"]`` of a run: the
        values the scene's ``[[probe]]`` of that kind records, (n_values,) or (k, n_values).

        kind : ``"position"`` (x y z), ``"velocity"`` (vx vy vz; needs ``velocity``),
            ``"strain"`` (Green-Lagrange E11 E22 E33), ``"gradient_jump"`` (F_a - F_b across the
            element face through the point, dF11 .. dF33 row-major; ``elements=(a, b)`` or a
            ``direction`` across the face choose the pair), ``"mass_centre"`` (of the whole
            model: x y z vx vy vz, the velocity half NaN without ``velocity``), ``"pressure"``
            (J and the fluid's pressure p, on a ``NewtonianFluid`` part).
        """
        out = self._inner.probe(
            e,
            kind,
            point,
            part,
            velocity,
            None if elements is None else tuple(_ints(elements, "elements")),
            direction,
        )
        return out[0] if np.ndim(e) == 1 else out

    @property
    def n_dofs(self) -> int:
        """Number of nodal coordinates."""
        return self._inner.n_dofs

    @property
    def volume(self) -> float:
        """Reference volume."""
        return self._inner.volume

    def mass_matrix(self) -> sp.csc_matrix:
        """Constant consistent mass matrix, scipy.sparse (n_dofs, n_dofs)."""
        return _csc(self._inner.mass_matrix_csc())

    def tangent_stiffness(self, e) -> sp.csc_matrix:
        """Tangent stiffness dQ_int/de at state e (n_dofs,), scipy.sparse (n_dofs, n_dofs)."""
        return _csc(self._inner.tangent_stiffness_csc(e))

    def gravity_forces(self, g) -> np.ndarray:
        """Generalized gravity forces (n_dofs,) for the acceleration g (3,)."""
        return self._inner.gravity_forces(g)

    def internal_forces(self, e) -> np.ndarray:
        """Internal elastic forces (n_dofs,): the gradient of the strain energy at e (n_dofs,)."""
        return self._inner.internal_forces(e)

    def strain_energy(self, e) -> float:
        """Strain energy at state e (n_dofs,)."""
        return self._inner.strain_energy(e)

    def write_vtu(self, path, e, velocity=None, subdivisions: int = 4) -> None:
        """Write state e (n_dofs,) and, optionally, the velocity (n_dofs,) to a ParaView .vtu
        file. Point fields: ``displacement``, ``velocity`` (with a velocity),
        ``green_lagrange_strain``; for a fluid also ``pressure`` (the law's, the projected one
        under the mixed forms), ``J`` and ``D`` (the rate of deformation, with a velocity).
        Tensors have 9 components, row-major. A model of several parts writes one file per
        part, ``<stem>.<part>.vtu`` beside ``path`` (``frame.vtu``: ``frame.soft.vtu``, ...)."""
        self._inner.write_vtu(path, e, velocity, subdivisions)

    def traction_forces(self, axis: int, value: float, traction) -> np.ndarray:
        """Consistent generalized forces (n_dofs,) of a uniform traction (3,) (force per reference
        area) on every element face lying on the plane X[axis] = value."""
        return self._inner.traction_forces(axis, value, traction)

    def solve_static(
        self,
        clamped_nodes,
        nodal_forces=None,
        gravity=None,
        load_steps: int | None = None,
        *,
        forces=None,
        fixed_dofs=None,
        max_iterations: int | None = None,
        tolerance: float | None = None,
        tol: float | None = None,
        constraints=None,
        return_info: bool = False,
    ):
        """Static equilibrium by Newton with load stepping.

        Parameters
        ----------
        clamped_nodes : sequence of int
            Nodes whose 12 coordinates are held at their reference values (global node numbers
            of a model of several parts, see ``part_nodes``).
        nodal_forces : dict {node: (fx, fy, fz)}, optional
            Forces on nodal positions.
        gravity : (3,), optional
        load_steps : int, optional
            Load increments (default: the core's ``StaticOptions``, one step).
        forces : (n_dofs,), optional
            Any further generalized force vector (e.g. from ``traction_forces``).
        fixed_dofs : sequence of int, optional
            Further single coordinates held at their reference values.
        max_iterations : int, optional
            Newton iterations per load step (default: the core's ``StaticOptions``).
        tolerance : float, optional
            Newton tolerance on the residual norm, relative to the force scale (default: the
            core's ``StaticOptions``). ``tol=`` is accepted as an alias.
        constraints : Constraints, optional
            Linear constraints; the supports join them in one elimination and Newton runs in the
            reduced coordinates q (info then holds n_reduced, rank, redundant).
        return_info : bool
            Also return a dict (iterations, residual, wall_time, ...).

        Returns
        -------
        e : (n_dofs,) ndarray, or (e, info) with ``return_info=True``.

        Raises
        ------
        ConvergenceError
            Newton did not converge (the message gives the step, iterations and residual).
        RunInterrupted
            Ctrl-C: the solve stops at its next Newton iteration; ``.partial`` holds the state
            of the last converged load step (``"e"``), ``load_steps_done``, ``load_factor``,
            the iterations so far and ``status`` ("interrupted").
        """
        e, info = self._inner.solve_static(
            _ints(clamped_nodes, "clamped_nodes"),
            nodal_forces=nodal_forces,
            gravity=gravity,
            load_steps=_optional(lambda v: _int(v, "load_steps"), load_steps),
            forces=forces,
            fixed_dofs=_optional(lambda d: _ints(d, "fixed_dofs"), fixed_dofs),
            max_iterations=_optional(lambda v: _int(v, "max_iterations"), max_iterations),
            tolerance=_tolerance(tolerance, tol),
            constraints=constraints,
        )
        return (e, info) if return_info else e

    def simulate(
        self,
        t_end: float,
        dt: float,
        *,
        clamped_nodes=(),
        constraints=None,
        initial_state=None,
        initial_velocity=None,
        gravity=None,
        rho_inf: float | None = None,
        probes=None,
        forces=None,
        max_iterations: int | None = None,
        tolerance: float | None = None,
        tol: float | None = None,
        callback=None,
        progress: bool = False,
        states_every: int | None = None,
        linear_solver: str | None = None,
        bodies=None,
        joints=None,
    ) -> dict:
        """Implicit generalized-alpha dynamics (second order; rho_inf = 1 conserves energy,
        smaller values damp high frequencies) in the reduced coordinates of the constraints.

        Returns a dict of arrays over the steps: ``t`` (n,), ``kinetic``, ``strain_energy``
        (alias ``strain``), ``external_work``, ``dissipated`` (viscous), ``violation``
        (max |C e - d(t)|), ``newton`` (iterations per step), ``probes`` (n, n_probes, 3)
        positions of the reference points ``probes`` (n_probes, 3); ``state`` and ``velocity``
        (n_dofs,) at the end; with ``states_every=k`` also ``states`` (m, n_dofs) every k-th step
        at the times ``states_t`` (m,); and the summary ``steps``, ``rejected_steps``,
        ``newton_iterations``, ``factorizations``, ``wall_time``, ``t_final``, ``n_reduced``,
        ``smallest_step``, ``warnings`` (dt > t_end, more rejected than accepted steps, a step
        halved below dt / 8), ``status`` (an :class:`ancf.Status`: "finished" or "stopped"; it
        also equals the older "completed" / "ok"), at the top level and as ``out["summary"]``.

        ``callback(step_info)`` runs after every step with a dict (``t``, ``step``, ``newton``,
        ``kinetic``, ``strain_energy``, ``external_work``, ``dissipated``, ``violation``,
        ``state``, ``velocity`` (copies)); returning True stops the run, which then returns
        normally with status "stopped" (with every counter up to there). ``progress=True``
        shows a tqdm bar (if tqdm is installed). Ctrl-C raises ``ancf.RunInterrupted`` (a
        KeyboardInterrupt) within a step, with the result up to there as ``exc.partial``; a
        failed run raises its error (e.g. ``ancf.ConvergenceError``) with ``err.partial``
        likewise.

        ``rho_inf``, ``max_iterations`` (Newton iterations per step) and ``tolerance`` (Newton
        tolerance on the correction, relative; ``tol=`` is accepted as an alias) left None take
        the core's defaults (``DynamicOptions``). ``linear_solver`` is ``"auto"`` (default:
        sparse Cholesky / LU below 30000 reduced unknowns, preconditioned CG / BiCGStab above),
        ``"direct"`` or ``"iterative"``; the summary reports ``linear_solver`` and
        ``linear_iterations`` (Krylov iterations over the run).

        ``bodies`` (:class:`Body` s) and ``joints`` (:class:`Joint` s) add rigid bodies, joined
        to parts or to the ground, as a scene's ``[[body]]`` and ``[[joint]]`` (the integration
        of the augmented system); ``state`` and ``states`` then hold 12 coordinates per body
        after the model's.
        """
        close = None
        if progress:
            callback, close = _progress.wrap(callback, t_end, "simulate")
        try:
            return self._simulate(
                t_end,
                dt,
                clamped_nodes,
                constraints,
                initial_state,
                initial_velocity,
                gravity,
                rho_inf,
                probes,
                forces,
                max_iterations,
                _tolerance(tolerance, tol),
                callback,
                states_every,
                linear_solver,
                bodies=bodies,
                joints=joints,
            )
        finally:
            if close is not None:
                close()

    def _simulate(
        self,
        t_end,
        dt,
        clamped_nodes,
        constraints,
        initial_state,
        initial_velocity,
        gravity,
        rho_inf,
        probes,
        forces,
        max_iterations,
        tolerance,
        callback,
        states_every,
        linear_solver=None,
        bodies=None,
        joints=None,
    ) -> dict:
        if callback is not None and not callable(callback):
            raise TypeError(f"callback must be callable, got {callback!r}")
        bodies = list(bodies or [])
        for i, b in enumerate(bodies):
            if not isinstance(b, Body):
                raise TypeError(f"bodies[{i}] must be an ancf.Body, got {type(b).__name__}")
        joint_args = []
        for k, j in enumerate(joints or []):
            if not isinstance(j, Joint):
                raise TypeError(f"joints[{k}] must be an ancf.Joint, got {type(j).__name__}")
            joint_args.append(j._arg(self, bodies, k))
        return self._inner.simulate(
            t_end,
            dt,
            _ints(clamped_nodes, "clamped_nodes"),
            constraints=constraints,
            initial_state=initial_state,
            initial_velocity=initial_velocity,
            gravity=gravity,
            rho_inf=rho_inf,
            probes=probes,
            forces=forces,
            max_iterations=_optional(lambda v: _int(v, "max_iterations"), max_iterations),
            tolerance=tolerance,
            callback=callback,
            states_every=_optional(lambda v: _int(v, "states_every"), states_every),
            linear_solver=linear_solver,
            bodies=[b._arg() for b in bodies] or None,
            joints=joint_args or None,
        )

    def __repr__(self) -> str:
        if self.n_parts > 1:
            return f"Model.from_parts({self._parts!r}, n_dofs={self.n_dofs})"
        return f"Model({self._mesh!r}, {self._material!r}, n_dofs={self.n_dofs})"


def scene_schema() -> dict:
    """The JSON Schema (draft 7) of the scene format as a dict: every section and field with its
    type, ``description``, ``x-unit`` (SI unit), ``default`` and accepted values, generated from
    the Rust spec types (what ``ancf schema`` prints; the wheel ships it as
    ``ancf/scenes/scene.schema.json``, which the shipped scenes name on their first line for
    TOML editors)."""
    import json

    return json.loads(_ancf._scene_schema())


def work_precision(scene, dts, reference_dt, rho_inf=(0.8,), meshes=None):
    """Error against run time of a dynamic scene (the Python twin of ``ancf sweep``).

    Runs ``scene`` (an ``ancf.Scene``) with every step in ``dts``, every spectral radius in
    ``rho_inf`` and every mesh in ``meshes`` (``mesh.cells`` triples; default the scene's), and
    a reference run with ``reference_dt`` on the last mesh; the error is the largest difference of
    the probe values at ``t_end``. Returns a list of dicts (cells, rho_inf, dt, steps,
    newton_iterations, wall_time, error).
    """
    if meshes is None:
        meshes = [scene.to_dict()["mesh"]["cells"]]
    meshes = [tuple(m) for m in meshes]

    def final(cells, dt, rho):
        # (on another mesh the gradient jumps are found from their point, as `ancf sweep` does)
        out = scene.on_cells(cells).with_dynamics(dt=dt, rho_inf=rho).run()
        cols = [k for k in out if k not in NOT_PROBES]
        return np.array([out[k][-1] for k in cols]), out["summary"]

    ref, _ = final(meshes[-1], reference_dt, rho_inf[0])
    rows = []
    for cells in meshes:
        for rho in rho_inf:
            for dt in dts:
                v, s = final(cells, dt, rho)
                rows.append(
                    dict(
                        cells=cells,
                        rho_inf=rho,
                        dt=dt,
                        steps=s["steps"],
                        newton_iterations=s["newton_iterations"],
                        wall_time=s["wall_time"],
                        error=float(np.abs(v - ref).max()),
                    )
                )
    return rows
