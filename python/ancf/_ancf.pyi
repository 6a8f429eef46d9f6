"""Type stubs of the compiled module ancf._ancf (array shapes in the docstrings)."""

from typing import Any, Sequence

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
__version__: str

class Mesh:
    @staticmethod
    def box(
        size: ArrayLike, cells: tuple[int, int, int], element: str = "brick", origin: ArrayLike | None = None
    ) -> Mesh:
        """Box [origin, origin + size] split into cells (nx, ny, nz). element: "brick"."""
    @staticmethod
    def from_arrays(kind: str, nodes: ArrayLike, elements: ArrayLike, reference_state: ArrayLike | None = None) -> Mesh:
        """nodes (n_nodes, 3), elements (n_elements, nodes_per_element), reference_state (n_dofs,)."""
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
        self, element: int, xi: ArrayLike, e: ArrayLike
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Position r (3,) and gradient matrix F (3, 3), columns r_X1, r_X2, r_X3, at element-local
        coordinates xi (3,) in [0, 1]^3 of state e (n_dofs,)."""
    def locate(self, point: ArrayLike) -> tuple[int, npt.NDArray[np.float64]]:
        """Element and local coordinates xi (3,) of a reference point (3,)."""
    def nodes_on_plane(self, axis: int, value: float) -> list[int]:
        """Nodes with reference coordinate X[axis] == value."""

class SaintVenantKirchhoff:
    def __init__(self, young_modulus: float, poisson_ratio: float, density: float) -> None: ...
    young_modulus: float
    poisson_ratio: float
    density: float
    def second_pk(self, F: ArrayLike) -> npt.NDArray[np.float64]:
        """Second Piola-Kirchhoff stress (3, 3) at F (3, 3)."""
    def energy_density(self, F: ArrayLike) -> float: ...

class NeoHookean:
    def __init__(self, young_modulus: float, poisson_ratio: float, density: float) -> None: ...
    young_modulus: float
    poisson_ratio: float
    density: float
    def second_pk(self, F: ArrayLike) -> npt.NDArray[np.float64]: ...
    def energy_density(self, F: ArrayLike) -> float: ...

class Model:
    def __init__(self, mesh: Mesh, material: Any, quadrature: int | None = None) -> None: ...
    n_dofs: int
    volume: float
    n_quadrature_points: int
    def mass_matrix_csc(self) -> tuple[Any, list[int], list[int], tuple[int, int]]: ...
    def tangent_stiffness_csc(self, e: ArrayLike) -> tuple[Any, list[int], list[int], tuple[int, int]]: ...
    def gravity_forces(self, g: ArrayLike) -> npt.NDArray[np.float64]: ...
    def internal_forces(self, e: ArrayLike) -> npt.NDArray[np.float64]: ...
    def strain_energy(self, e: ArrayLike) -> float: ...
    def traction_forces(self, axis: int, value: float, traction: ArrayLike) -> npt.NDArray[np.float64]: ...
    def solve_static(
        self,
        clamped_nodes: Sequence[int],
        nodal_forces: dict[int, ArrayLike] | None = None,
        gravity: ArrayLike | None = None,
        load_steps: int = 1,
        forces: ArrayLike | None = None,
        fixed_dofs: Sequence[int] | None = None,
        max_iterations: int = 25,
        tol: float = 1e-10,
    ) -> tuple[npt.NDArray[np.float64], dict[str, Any]]: ...
