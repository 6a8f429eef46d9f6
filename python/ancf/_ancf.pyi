"""Type stubs of the compiled module ancf._ancf (array shapes in the docstrings)."""

import os
from collections.abc import Callable, Sequence
from typing import Any, final

import numpy as np
import numpy.typing as npt
from numpy.typing import ArrayLike
from typing_extensions import Self, disjoint_base

__all__ = [
    "Mesh",
    "_is_hexahedral",
    "_is_tetrahedral",
    "_cli_main",
    "_scene_schema",
    "_rayon_inline",
    "Material",
    "SaintVenantKirchhoff",
    "NeoHookean",
    "NewtonianFluid",
    "Model",
    "Part",
    "Constraints",
    "Reduction",
    "TimeFunction",
    "Scene",
    "__version__",
    "TRAILING_COLUMNS",
]
__version__: str
TRAILING_COLUMNS: list[str]

#: ``callback(step_info) -> bool | None`` of the long runs (True stops the run).
_StepCallback = Callable[[dict[str, Any]], bool | None]

def _is_hexahedral(kind: str) -> bool:
    """Whether the element kind is hexahedral (InputError for an unknown kind)."""

def _is_tetrahedral(kind: str) -> bool:
    """Whether the element kind is tetrahedral (InputError for an unknown kind)."""

def _cli_main(argv: list[str]) -> int:
    """Run the ``ancf`` command line (program name first); its exit code (see ancf.__main__)."""

def _scene_schema() -> str:
    """The scene format's JSON Schema as JSON text (``ancf schema``'s output)."""

def _rayon_inline() -> bool:
    """Whether rayon's parallel loops run on the calling thread itself (one rayon thread)."""

@final
class Mesh:
    @staticmethod
    def box(
        size: ArrayLike,
        cells: tuple[int, int, int],
        element: str = "brick",
        origin: ArrayLike | None = None,
        tets_per_cell: int = 5,
    ) -> Mesh:
        """Box [origin, origin + size] split into cells (nx, ny, nz).
        element: "brick", "hex8" (the trilinear 8-node brick, 24 DOF), "ancf_tet", "ancf_tet_qp"
        or "tet4" (5 or 6 tetrahedra per cell)."""
    @staticmethod
    def from_arrays(
        kind: str, nodes: ArrayLike, elements: ArrayLike, reference_state: ArrayLike | None = None
    ) -> Mesh:
        """nodes (n_nodes, 3), elements (n_elements, nodes_per_element),
        reference_state (n_dofs,)."""
    @property
    def kind(self) -> str: ...
    @property
    def n_nodes(self) -> int: ...
    @property
    def n_dofs(self) -> int: ...
    @property
    def n_elements(self) -> int: ...
    @property
    def dofs_per_node(self) -> int: ...
    @property
    def nodes(self) -> npt.NDArray[np.float64]:
        """(n_nodes, 3) reference positions (structure coordinates)."""
    @property
    def elements(self) -> npt.NDArray[np.int64]:
        """(n_elements, nodes_per_element) node indices."""
    def reference_state(self) -> npt.NDArray[np.float64]:
        """(n_dofs,) stress-free state e_o."""
    def with_reference_state(self, reference_state: ArrayLike) -> Mesh:
        """The same mesh with another stress-free state (n_dofs,)."""
    def evaluate(
        self, element: int, xi: ArrayLike, e: ArrayLike, extrapolate: bool = False
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Position r (3,) and gradient matrix F (3, 3), columns r_X1, r_X2, r_X3, at element-local
        coordinates xi (3,) in [0, 1]^3 of state e (n_dofs,); outside the element an InputError
        unless extrapolate=True."""
    def locate(self, point: ArrayLike) -> tuple[int, npt.NDArray[np.float64]]:
        """Element and local coordinates xi (3,) of a reference point (3,)."""
    def curvature(
        self, element: int, xi: ArrayLike, e: ArrayLike, extrapolate: bool = False
    ) -> npt.NDArray[np.float64]:
        """(3, 3, 3) with [i, j, :] = r_XiXj at xi of element, state e (n_dofs,)."""
    def interface_jump(
        self, element_a: int, element_b: int, point: ArrayLike, e: ArrayLike
    ) -> npt.NDArray[np.float64]:
        """F_a - F_b (3, 3) at the reference point (3,)."""
    def max_interface_jump(
        self, element_a: int, element_b: int, e: ArrayLike, n: int = 20
    ) -> npt.NDArray[np.float64]:
        """Entrywise max |F_a - F_b| (3, 3) over a grid of the common face."""
    def with_mapped_reference(self, func: Any) -> Mesh:
        """func(nodes (n, 3)) -> (x (n, 3), J (n, 3, 3)): a curved stress-free reference."""
    @staticmethod
    def from_file(path: Any, tet_element: str = "ancf_tet", hex_element: str = "brick") -> Mesh:
        """gmsh .msh (or any meshio format): hexahedra -> hex_element ("brick" or "hex8"),
        tetrahedra -> tet_element.
        Defined in Python (``ancf.io.read_mesh``), attached to the class by ``import ancf``."""
    def write_vtu(self, path: Any, e: ArrayLike, subdivisions: int = 4) -> None:
        """ParaView .vtu of state e (n_dofs,); bricks subdivided, ANCF tets as quadratic tets."""
    def nodes_on_plane(self, axis: int, value: float) -> list[int]:
        """Nodes with reference coordinate X[axis] == value."""

@disjoint_base
class Material:
    def __new__(cls, model: str, **params: float | str | None) -> Self:
        """Any registered law by its scene name (``"saint_venant_kirchhoff"``,
        ``"neo_hookean"``, ``"newtonian_fluid"``, ...: the scene's ``model``) with the scene's
        ``[material]`` fields as keyword arguments, read by the scene's parser: an unknown or
        missing argument, or a value out of range, raises InputError (a ValueError) naming
        it. The base of the named law classes."""
    model: str
    params: dict[str, float | str]
    density: float
    def second_pk(self, F: ArrayLike, F_dot: ArrayLike | None = None) -> npt.NDArray[np.float64]:
        """Second Piola-Kirchhoff stress (3, 3) at F (3, 3) and its rate F_dot (default 0)."""
    def energy_density(self, F: ArrayLike) -> float: ...
    def pressure(self, F: ArrayLike) -> float:
        """The pressure ``-tr(sigma) / 3`` of the elastic stress (a fluid's penalty
        ``-k (det F - 1)``)."""

@final
class SaintVenantKirchhoff(Material):
    def __new__(
        cls, young_modulus: float, poisson_ratio: float, density: float, damping: float = 0.0
    ) -> Self:
        """``damping``: Kelvin-Voigt retardation time (s), modal damping ratio
        damping * omega / 2."""
    young_modulus: float
    poisson_ratio: float
    damping: float

@final
class NeoHookean(Material):
    def __new__(
        cls, young_modulus: float, poisson_ratio: float, density: float, damping: float = 0.0
    ) -> Self:
        """``damping``: Kelvin-Voigt retardation time (s), modal damping ratio
        damping * omega / 2."""
    young_modulus: float
    poisson_ratio: float
    damping: float

@final
class NewtonianFluid(Material):
    def __new__(
        cls,
        density: float,
        viscosity: float,
        bulk_modulus: float,
        bulk_viscosity: float = 0.0,
        incompressibility: str | None = None,
        pressure_stabilization: float | None = None,
        hourglass_modulus: float | None = None,
        hourglass: str = "barrier",
        hourglass_amplitude: float | None = None,
    ) -> Self:
        """Cauchy stress ``-p I + 2 mu D + lambda_v tr(D) I``, ``D = sym(F_dot F^-1)``, penalty
        pressure ``p = -k (J - 1)`` (energy ``k/2 (J - 1)^2``). incompressibility: "penalty"
        (pointwise, the default) or "mixed" (element pressure, linear; also "mixed_constant",
        "mixed_quadratic", "mixed_cubic"), with the pointwise stabilization modulus
        pressure_stabilization (Pa, default 1e6). hourglass_modulus: the hex8 mesh's
        Flanagan-Belytschko hourglass control G_hg (Pa, default 0 = none; about 0.2 rho g h with
        "mixed_constant" and pressure_stabilization=0). hourglass: the control's law,
        "barrier" (default: the linear control plus a barrier in the current corner Jacobians,
        acting below the corner Jacobian ratio 1 - hourglass_amplitude, default 0.5, unbounded
        as a corner goes to zero), "stiffening" (a quartic term stiffens a mode of amplitude
        eps by 1 + 3 (eps / hourglass_amplitude)^2, hourglass_amplitude default 0.1) or
        "linear" (the constant stiffness alone, which takes no hourglass_amplitude). Settings
        left None take the mesh's defaults in ``ancf.Model(mesh, fluid)``, as a scene's do (a
        hex8 mesh: "mixed_constant", pressure_stabilization 0, hourglass_modulus 0.2 rho |g| h
        with the Model's gravity and height); the fluid alone reads as "penalty" without
        hourglass control."""
    viscosity: float
    bulk_modulus: float
    bulk_viscosity: float
    incompressibility: str
    pressure_stabilization: float
    hourglass_modulus: float
    hourglass: str
    hourglass_amplitude: float | None

@final
class Model:
    def __new__(
        cls,
        mesh: Mesh,
        material: Any,
        quadrature: int | None = None,
        gravity: ArrayLike | None = None,
        height: float | None = None,
    ) -> Self:
        """quadrature: Gauss points per direction (bricks, 1..=64) or degree (tets: 2 or 6).
        gravity (3,) and height size the element technology's defaults of a NewtonianFluid
        that leaves them unset, as the scene's loads.gravity and container height do (the
        hex8 hourglass modulus 0.2 rho |g| h; gravity None: 0; height None: the mesh's extent
        in z)."""
    @staticmethod
    def from_parts(parts: Sequence[Any]) -> Model:
        """A model of the parts (``Part``s or ``ancf.Part``s, distinct names), their
        coordinates side by side in this order."""
    parts: list[str]
    n_parts: int
    n_nodes: int
    def part_dofs(self, part: str | int) -> tuple[int, int]:
        """The part's global coordinates (start, stop)."""
    def part_nodes(self, part: str | int) -> tuple[int, int]:
        """The part's global nodes (start, stop)."""
    def part_mesh(self, part: str | int) -> Mesh: ...
    def probe(
        self,
        e: ArrayLike,
        kind: str = "position",
        point: ArrayLike | None = None,
        part: str | int | None = None,
        velocity: ArrayLike | None = None,
        elements: tuple[int, int] | None = None,
        direction: ArrayLike | None = None,
    ) -> npt.NDArray[np.float64]:
        """(k, n_values): the probe of ``kind`` at ``point`` of ``part`` at each state."""
    n_dofs: int
    volume: float
    n_quadrature_points: int
    """(a model of several parts: an InputError; ask the part)"""
    def simulate(
        self,
        t_end: float,
        dt: float,
        clamped_nodes: Sequence[int] = (),
        constraints: Constraints | None = None,
        initial_state: ArrayLike | None = None,
        initial_velocity: ArrayLike | None = None,
        gravity: ArrayLike | None = None,
        rho_inf: float | None = None,
        probes: ArrayLike | None = None,
        forces: ArrayLike | None = None,
        max_iterations: int | None = None,
        tolerance: float | None = None,
        callback: _StepCallback | None = None,
        states_every: int | None = None,
        linear_solver: str | None = None,
        bodies: Sequence[
            tuple[
                float,
                tuple[float, float, float, float, float, float, float, float, float],
                tuple[float, float, float],
                tuple[float, float, float, float, float, float, float, float, float],
            ]
        ]
        | None = None,
        joints: Sequence[
            tuple[
                str,
                int,
                int | None,
                tuple[float, float, float] | None,
                tuple[float, float, float] | None,
            ]
        ]
        | None = None,
    ) -> dict[str, Any]:
        """Settings left None take the core's DynamicOptions defaults. See ``ancf.Model.simulate``
        for the result keys, the callback and Ctrl-C. ``bodies``: (mass, inertia row-major,
        position, orientation row-major) each; ``joints``: (kind, body, part or None, point,
        axis) each (``ancf.Body`` / ``ancf.Joint`` build them)."""
    def mass_matrix_csc(self) -> tuple[Any, list[int], list[int], tuple[int, int]]: ...
    def tangent_stiffness_csc(
        self, e: ArrayLike
    ) -> tuple[Any, list[int], list[int], tuple[int, int]]: ...
    def write_vtu(
        self,
        path: Any,
        e: ArrayLike,
        velocity: ArrayLike | None = None,
        subdivisions: int = 4,
    ) -> None: ...
    def gravity_forces(self, g: ArrayLike) -> npt.NDArray[np.float64]: ...
    def internal_forces(self, e: ArrayLike) -> npt.NDArray[np.float64]: ...
    def strain_energy(self, e: ArrayLike) -> float: ...
    def traction_forces(
        self, axis: int, value: float, traction: ArrayLike
    ) -> npt.NDArray[np.float64]: ...
    def solve_static(
        self,
        clamped_nodes: Sequence[int],
        nodal_forces: dict[int, ArrayLike] | None = None,
        gravity: ArrayLike | None = None,
        load_steps: int | None = None,
        forces: ArrayLike | None = None,
        fixed_dofs: Sequence[int] | None = None,
        max_iterations: int | None = None,
        tolerance: float | None = None,
        constraints: Constraints | None = None,
    ) -> tuple[npt.NDArray[np.float64], dict[str, Any]]:
        """Settings left None take the core's StaticOptions defaults."""

@final
class Part:
    def __new__(
        cls,
        mesh: Mesh,
        material: Any,
        *,
        name: str,
        quadrature: int | None = None,
        gravity: ArrayLike | None = None,
        height: float | None = None,
    ) -> Self:
        """A part of a model (``Model.from_parts``): the arguments of ``Model``, named."""
    name: str
    mesh: Mesh
    n_dofs: int
    n_quadrature_points: int

@final
class TimeFunction:
    @staticmethod
    def constant(value: float) -> TimeFunction: ...
    @staticmethod
    def harmonic(
        amplitude: float, omega: float, phase: float = 0.0, offset: float = 0.0
    ) -> TimeFunction: ...
    @staticmethod
    def polynomial(coefficients: Sequence[float]) -> TimeFunction: ...
    @staticmethod
    def table(t: Sequence[float], v: Sequence[float]) -> TimeFunction: ...
    def __call__(self, t: float) -> tuple[float, float, float]: ...

@final
class Reduction:
    n_full: int
    n_reduced: int
    rank: int
    redundant: list[str]
    redundant_rows: list[int]
    independent: list[int]
    B: Any
    """scipy.sparse (n_full, n_reduced)"""
    def expand(self, q: ArrayLike, t: float = 0.0) -> npt.NDArray[np.float64]:
        """e = B q + e_p(t), (n_full,)."""
    def project(self, e: ArrayLike) -> npt.NDArray[np.float64]: ...
    def e_p(self, t: float = 0.0, derivative: int = 0) -> npt.NDArray[np.float64]: ...
    def violation(self, e: ArrayLike, t: float = 0.0) -> float: ...

@final
class Constraints:
    def __new__(cls, mesh: Mesh) -> Self: ...
    @staticmethod
    def for_model(model: Any, part: str | int | None = None) -> Constraints:
        """Constraints on a model (``ancf.Model``): element, node and point arguments refer to
        part ``part`` (default 0), the rows to the model's coordinates."""
    def tie(
        self, model: Any, a: str | int, b: str | int, kind: str = "interface"
    ) -> npt.NDArray[np.int64]:
        """Tie parts a and b where they share faces ("interface" or "full"); the tied node
        pairs (n, 2), part-local."""
    def equate_across(
        self,
        model: Any,
        a: str | int,
        element_a: int,
        b: str | int,
        element_b: int,
        point: ArrayLike,
        quantity: str = "position",
        direction: ArrayLike | None = None,
        components: Sequence[tuple[int, int]] = ((1, 2), (1, 3)),
        axes: Sequence[int] | None = None,
        point_b: ArrayLike | None = None,
    ) -> int:
        """quantity ("position", "gradient" along direction or each r_Xj, "curvature" of the
        components) of part a's element_a equal to part b's element_b's at a reference point
        (point_b: another on b); the rows added."""
    def join(
        self, model: Any, a: str | int, b: str | int, point: ArrayLike, kind: str = "spherical"
    ) -> int:
        """A point joint ("spherical" or "fixed") between parts a and b at a reference point;
        the rows added."""
    n_rows: int
    names: list[str]
    def curvature_continuity(
        self,
        element_a: int,
        element_b: int,
        node: int | None = None,
        point: ArrayLike | None = None,
        components: Sequence[tuple[int, int]] = ((1, 2), (1, 3)),
        axes: Sequence[int] | None = None,
        point_b: ArrayLike | None = None,
    ) -> int:
        """r_XiXj (pairs 1-based) of element_a equal to element_b's at a node or reference point;
        axes selects spatial components (default all three); point_b another point (same element
        allowed)."""
    def gradient_continuity(
        self,
        element_a: int,
        element_b: int,
        node: int | None = None,
        point: ArrayLike | None = None,
        gradients: Sequence[int] | None = None,
        direction: ArrayLike | None = None,
        axes: Sequence[int] | None = None,
        point_b: ArrayLike | None = None,
    ) -> int: ...
    def position_continuity(
        self,
        element_a: int,
        element_b: int,
        node: int | None = None,
        point: ArrayLike | None = None,
        axes: Sequence[int] | None = None,
        point_b: ArrayLike | None = None,
    ) -> int: ...
    def fix_node(self, node: int, position: bool = True, gradients: bool = True) -> None: ...
    def fix_dofs(self, dofs: Sequence[int], values: Sequence[float] | None = None) -> None: ...
    def slip_plane(
        self, nodes: Sequence[int], normal: ArrayLike, offset: float | TimeFunction | None = None
    ) -> None: ...
    def linear(self, C: Any, d: ArrayLike) -> None:
        """Raw rows: C (m, n_dofs) dense or scipy.sparse, d (m,)."""
    def curvature_continuity_on_interfaces(self) -> int: ...
    def prescribe_position(
        self,
        element: int,
        axis: int,
        value: float | TimeFunction,
        node: int | None = None,
        point: ArrayLike | None = None,
    ) -> None: ...
    def reduce(self) -> Reduction: ...

@final
class Scene:
    @staticmethod
    def from_file(path: Any) -> Scene: ...
    @staticmethod
    def from_toml(text: str) -> Scene: ...
    @staticmethod
    def from_dict(d: dict[str, Any]) -> Scene:
        """The scene file's sections as a dict (``mesh``, ``material``, ``body``, ``joint``,
        ...)."""
    def to_dict(self) -> dict[str, Any]: ...
    is_dynamic: bool
    def with_dynamics(
        self,
        dt: float | None = None,
        rho_inf: float | None = None,
        t_end: float | None = None,
        output_every: int | None = None,
    ) -> Scene: ...
    def on_cells(self, cells: Sequence[int]) -> Scene:
        """A copy on the mesh of ``cells`` (nx, ny, nz): on another mesh the probes' element
        indices are dropped, so each gradient jump is found from its point on the new mesh."""
    def run(
        self,
        callback: _StepCallback | None = None,
        states: bool = False,
        progress: bool = False,
        out_dir: str | os.PathLike[str] | None = None,
        resume: bool = False,
    ) -> dict[str, Any]:
        """Dynamic: t (n,), one (n,) array per probe column, state (n,), with states=True states
        (n, n_state), and summary; static: e (alias state) and summary. callback(step_info) at
        every row (True stops the run); progress=True: a tqdm bar; Ctrl-C raises
        ancf.RunInterrupted with .partial. out_dir: write the files ``ancf run --out`` writes
        (with checkpoint.bin every output.checkpoint_every steps and at early stops);
        resume=True: continue the run in out_dir from its checkpoint (``ancf run --resume``)."""
