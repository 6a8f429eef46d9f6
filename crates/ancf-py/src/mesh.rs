//! `ancf.Mesh`: box meshes, meshes from arrays, curved references, evaluation of a state at
//! element points (position, gradient, curvature, interface jumps), ParaView output.
//!
//! File import (`Mesh.from_file`, via meshio) lives in Python (`python/ancf/io.py`) and ends in
//! `Mesh.from_arrays`.

use ancf_core::curvature::curvature;
use ancf_core::interface::{interface_jump, max_interface_jump};
use ancf_core::loads::nodes_on_plane;
use ancf_core::Mesh;
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use std::sync::Arc;

use crate::convert::*;
use crate::error::{input_error, IntoPy};

/// A mesh of ANCF (or conventional) elements. See `ancf.Mesh`.
#[pyclass(name = "Mesh", module = "ancf._ancf", frozen)]
pub struct PyMesh {
    pub inner: Arc<Mesh>,
}

/// The largest face grid of `max_interface_jump` (n^2 evaluations).
const MAX_FACE_GRID: usize = 1000;
/// The largest VTU subdivision (n^3 points per brick).
pub(crate) const MAX_SUBDIVISIONS: usize = 64;

/// `Mesh.evaluate`'s result: r (3,) and F (3, 3).
type PositionAndGradient<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// Whether the element kind `kind` is tetrahedral (for `ancf.io`, which maps a file's
/// tetrahedra onto it); an unknown name is an `InputError` listing the known ones.
#[pyfunction]
pub fn _is_tetrahedral(py: Python<'_>, kind: &str) -> PyResult<bool> {
    Ok(kind_from(py, kind, "kind")?.is_tet())
}

/// Whether the element kind `kind` is hexahedral ("brick" or "hex8", for `ancf.io`, which maps
/// a file's hexahedra onto it); an unknown name is an `InputError` listing the known ones.
#[pyfunction]
pub fn _is_hexahedral(py: Python<'_>, kind: &str) -> PyResult<bool> {
    Ok(kind_from(py, kind, "kind")?.is_hex())
}

/// `cells` (nx, ny, nz): three integers of at least 1 (the size limit is the core's).
pub(crate) fn cells_from(py: Python<'_>, cells: &Bound<'_, PyAny>) -> PyResult<[usize; 3]> {
    let items: Vec<Bound<'_, PyAny>> = cells.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "cells must be a sequence of three integers (nx, ny, nz), got {cells}"
        ))
    })?;
    if items.len() != 3 {
        return Err(input_error(
            py,
            format!(
                "cells must have three entries (nx, ny, nz), got {}",
                items.len()
            ),
        ));
    }
    let mut c = [0usize; 3];
    for (d, item) in items.iter().enumerate() {
        if item.is_instance_of::<pyo3::types::PyBool>()
            || item.is_instance_of::<pyo3::types::PyFloat>()
        {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "cells[{d}] must be an integer, got {item}"
            )));
        }
        let v: i64 = item.extract().map_err(|e: PyErr| {
            if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(py) {
                input_error(py, format!("cells[{d}] = {item} is too large"))
            } else {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "cells[{d}] must be an integer, got {item}"
                ))
            }
        })?;
        c[d] = int_in(py, v, &format!("cells[{d}]"), 1, usize::MAX)?;
    }
    Ok(c)
}

impl PyMesh {
    fn wrap(mesh: Mesh) -> Self {
        Self {
            inner: Arc::new(mesh),
        }
    }
    fn state(&self, py: Python<'_>, e: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        vector(py, e, "e", self.inner.n_dofs())
    }
    /// Element-local coordinates (3,), inside the reference element (tolerance 1e-9) unless
    /// `extrapolate`: a point outside used to be extrapolated silently.
    fn local(
        &self,
        py: Python<'_>,
        xi: &Bound<'_, PyAny>,
        extrapolate: bool,
    ) -> PyResult<[f64; 3]> {
        let xi = vec3(py, xi, "xi")?;
        if !extrapolate && !self.inner.element().contains(xi, 1e-9) {
            return Err(input_error(
                py,
                format!(
                    "xi {xi:?} lies outside the {} reference element (pass extrapolate=True to evaluate there)",
                    self.inner.kind().name()
                ),
            ));
        }
        Ok(xi)
    }
}

#[pymethods]
impl PyMesh {
    /// Box `[origin, origin + size]` (size, origin (3,)) split into cells (nx, ny, nz).
    /// element: "brick", "hex8" (trilinear 8-node brick), "ancf_tet", "ancf_tet_qp" or "tet4"
    /// (tets_per_cell = 5 or 6 tetrahedra per cell). Meshes above `MAX_DOFS` (2e7 DOF) are refused with an `InputError` naming cells.
    #[staticmethod]
    #[pyo3(signature = (size, cells, element = "brick", origin = None, tets_per_cell = 5))]
    fn r#box(
        py: Python<'_>,
        size: &Bound<'_, PyAny>,
        cells: &Bound<'_, PyAny>,
        element: &str,
        origin: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::int::tets_per_cell)] tets_per_cell: i64,
    ) -> PyResult<Self> {
        let size = vec3(py, size, "size")?;
        let origin = match origin {
            Some(o) => vec3(py, o, "origin")?,
            None => [0.0; 3],
        };
        let c = cells_from(py, cells)?;
        let kind = kind_from(py, element, "element")?;
        // only tetrahedral kinds split cells; bricks ignore the setting
        let per_cell = if kind.is_tet() {
            match tets_per_cell {
                5 | 6 => tets_per_cell as usize,
                n => {
                    return Err(input_error(
                        py,
                        format!("tets_per_cell must be 5 or 6, got {n}"),
                    ))
                }
            }
        } else {
            5
        };
        Ok(Self::wrap(
            Mesh::box_mesh_tets(size, c, kind, origin, per_cell).py(py)?,
        ))
    }

    /// A mesh of `kind` from nodes (n_nodes, 3), elements (n_elements, nodes_per_element) of
    /// node indices and an optional curved stress-free state reference_state (n_dofs,).
    #[staticmethod]
    #[pyo3(signature = (kind, nodes, elements, reference_state = None))]
    fn from_arrays(
        py: Python<'_>,
        kind: &str,
        nodes: &Bound<'_, PyAny>,
        elements: &Bound<'_, PyAny>,
        reference_state: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let kind = kind_from(py, kind, "kind")?;
        let nodes = points(py, nodes, "nodes")?;
        let elements = index_rows(py, elements, "elements")?;
        let reference = match reference_state {
            Some(r) => Some(f64_array(py, r, "reference_state")?.0),
            None => None,
        };
        Ok(Self::wrap(
            Mesh::new(kind, nodes, elements, reference).py(py)?,
        ))
    }

    /// The same mesh with a curved stress-free reference from a map of the structure
    /// coordinates: `func(nodes)` with nodes (n_nodes, 3) returns `(x, J)`, the mapped positions
    /// (n_nodes, 3) and Jacobians dx/dX (n_nodes, 3, 3).
    fn with_mapped_reference(&self, py: Python<'_>, func: &Bound<'_, PyAny>) -> PyResult<Self> {
        let n = self.inner.n_nodes();
        let v: Vec<f64> = self.inner.nodes().iter().flatten().copied().collect();
        let out = func.call1((to_array2(py, v, n, 3),))?;
        let (x, j): (Bound<'_, PyAny>, Bound<'_, PyAny>) = out
            .extract()
            .map_err(|_| input_error(py, "the reference map must return a pair (x, J)".into()))?;
        let (xv, xs) = f64_array(py, &x, "x")?;
        let (jv, js) = f64_array(py, &j, "J")?;
        if xs != [n, 3] {
            return Err(input_error(
                py,
                format!("the mapped positions must have shape ({n}, 3), got {xs:?}"),
            ));
        }
        if js != [n, 3, 3] {
            return Err(input_error(
                py,
                format!("the mapped Jacobians must have shape ({n}, 3, 3), got {js:?}"),
            ));
        }
        let lookup = |k: usize, _: [f64; 3]| {
            (
                [xv[3 * k], xv[3 * k + 1], xv[3 * k + 2]],
                nalgebra::Matrix3::from_row_slice(&jv[9 * k..9 * k + 9]),
            )
        };
        let m = (*self.inner)
            .clone()
            .with_mapped_reference(&lookup)
            .py(py)?;
        Ok(Self::wrap(m))
    }

    /// The element kind's name ("brick", "ancf_tet", ...).
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind().name()
    }
    /// Number of nodes.
    #[getter]
    fn n_nodes(&self) -> usize {
        self.inner.n_nodes()
    }
    /// Number of nodal coordinates (12 per node for ANCF kinds, 3 for tet4).
    #[getter]
    fn n_dofs(&self) -> usize {
        self.inner.n_dofs()
    }
    /// Number of elements.
    #[getter]
    fn n_elements(&self) -> usize {
        self.inner.n_elements()
    }
    /// Coordinates per node: 12 (position and three gradients) or 3.
    #[getter]
    fn dofs_per_node(&self) -> usize {
        self.inner.dofs_per_node()
    }
    /// (n_nodes, 3) reference positions (structure coordinates).
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<f64> = self.inner.nodes().iter().flatten().copied().collect();
        to_array2(py, v, self.inner.n_nodes(), 3)
    }
    /// (n_elements, nodes_per_element) node indices.
    #[getter]
    fn elements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let npe = self.inner.element().n_nodes();
        let v = self
            .inner
            .connectivity()
            .iter()
            .map(|&i| i as i64)
            .collect();
        to_array2(py, v, self.inner.n_elements(), npe)
    }
    /// (n_dofs,) stress-free state e_o; node k: e_o[12k:12k+12] = [r, r_X1, r_X2, r_X3].
    fn reference_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_array1(py, self.inner.reference_state().to_vec())
    }
    /// The same mesh with another stress-free state reference_state (n_dofs,).
    fn with_reference_state(
        &self,
        py: Python<'_>,
        reference_state: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let r = vector(py, reference_state, "reference_state", self.inner.n_dofs())?;
        let m = (*self.inner).clone().with_reference(r).py(py)?;
        Ok(Self::wrap(m))
    }
    /// Position r (3,) and gradient matrix F (3, 3) (columns r_X1, r_X2, r_X3) at element-local
    /// coordinates xi (3,) of `element` (bricks: [0, 1]^3; tetrahedra: the unit simplex), state
    /// e (n_dofs,). A xi outside the element is an `InputError` unless `extrapolate=True`.
    #[pyo3(signature = (element, xi, e, extrapolate = false))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::int::element)] element: i64,
        xi: &Bound<'py, PyAny>,
        e: &Bound<'py, PyAny>,
        extrapolate: bool,
    ) -> PyResult<PositionAndGradient<'py>> {
        let el = index(py, element, "element")?;
        let xi = self.local(py, xi, extrapolate)?;
        let e = self.state(py, e)?;
        let (r, f) = self.inner.evaluate(el, xi, &e).py(py)?;
        Ok((to_array1(py, r.as_slice().to_vec()), from_matrix3(py, &f)))
    }
    /// The element and local coordinates xi (3,) of a reference point (3,).
    fn locate<'py>(
        &self,
        py: Python<'py>,
        point: &Bound<'py, PyAny>,
    ) -> PyResult<(usize, Bound<'py, PyArray1<f64>>)> {
        let x = vec3(py, point, "point")?;
        let (e, xi) = self.inner.locate(x).py(py)?;
        Ok((e, to_array1(py, xi.to_vec())))
    }
    /// Curvature vectors (3, 3, 3): `[i, j, :] = r_XiXj` at xi (3,) of element, state
    /// e (n_dofs,). A xi outside the element is an `InputError` unless `extrapolate=True`.
    #[pyo3(signature = (element, xi, e, extrapolate = false))]
    fn curvature<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::int::element)] element: i64,
        xi: &Bound<'py, PyAny>,
        e: &Bound<'py, PyAny>,
        extrapolate: bool,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let el = index(py, element, "element")?;
        let xi = self.local(py, xi, extrapolate)?;
        let e = self.state(py, e)?;
        let c = curvature(&self.inner, el, xi, &e).py(py)?;
        let v: Vec<f64> = c
            .iter()
            .flat_map(|row| row.iter().flat_map(|r| r.iter().copied()))
            .collect();
        Ok(to_array3(py, v, (3, 3, 3)))
    }
    /// `F_a - F_b` (3, 3) at the reference point X (3,) on the common face of two elements,
    /// state e (n_dofs,).
    fn interface_jump<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::int::element_a)] element_a: i64,
        #[pyo3(from_py_with = args::int::element_b)] element_b: i64,
        point: &Bound<'py, PyAny>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let a = index(py, element_a, "element")?;
        let b = index(py, element_b, "element")?;
        let x = vec3(py, point, "point")?;
        let e = self.state(py, e)?;
        let d = interface_jump(&self.inner, a, b, x, &e).py(py)?;
        Ok(from_matrix3(py, &d))
    }
    /// Entrywise max of |F_a - F_b| (3, 3) over an n x n grid (triangles: n per edge) of the
    /// common face (n in 1..=1000); column j is the jump of r_Xj; state e (n_dofs,).
    #[pyo3(signature = (element_a, element_b, e, n = 20))]
    fn max_interface_jump<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::int::element_a)] element_a: i64,
        #[pyo3(from_py_with = args::int::element_b)] element_b: i64,
        e: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = args::int::n)] n: i64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = int_in(py, n, "n", 1, MAX_FACE_GRID)?;
        let a = index(py, element_a, "element")?;
        let b = index(py, element_b, "element")?;
        let e = self.state(py, e)?;
        let d = max_interface_jump(&self.inner, a, b, &e, n).py(py)?;
        Ok(from_matrix3(py, &d))
    }
    /// Write state e (n_dofs,) to a ParaView .vtu file, bricks subdivided `subdivisions`
    /// (1..=64) per direction; ANCF tetrahedra as quadratic tetrahedra.
    #[pyo3(signature = (path, e, subdivisions = 4))]
    fn write_vtu(
        &self,
        py: Python<'_>,
        path: std::path::PathBuf,
        e: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = args::int::subdivisions)] subdivisions: i64,
    ) -> PyResult<()> {
        let subdivisions = int_in(py, subdivisions, "subdivisions", 1, MAX_SUBDIVISIONS)?;
        let e = self.state(py, e)?;
        ancf_core::vtk::write_vtu(&path, &self.inner, &e, subdivisions).py(py)
    }
    /// Nodes (list of int) with reference coordinate X[axis] == value (axis 0, 1 or 2).
    fn nodes_on_plane(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = args::int::axis)] axis: i64,
        #[pyo3(from_py_with = args::float::value)] value: f64,
    ) -> PyResult<Vec<usize>> {
        let axis = int_in(py, axis, "axis", 0, 2)?;
        let value = finite(py, value, "value")?;
        nodes_on_plane(&self.inner, axis, value).py(py)
    }
    fn __repr__(&self) -> String {
        format!(
            "Mesh(kind={:?}, n_nodes={}, n_elements={}, n_dofs={})",
            self.inner.kind().name(),
            self.inner.n_nodes(),
            self.inner.n_elements(),
            self.inner.n_dofs()
        )
    }
}
