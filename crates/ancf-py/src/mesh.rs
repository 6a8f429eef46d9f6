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

/// `Mesh.evaluate`'s result: r (3,) and F (3, 3).
type PositionAndGradient<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// Whether the element kind `kind` is tetrahedral (for `ancf.io`, which maps a file's
/// tetrahedra onto it); an unknown name is an `InputError` listing the known ones.
#[pyfunction]
pub fn _is_tetrahedral(py: Python<'_>, kind: &str) -> PyResult<bool> {
    Ok(kind_from(py, kind)?.is_tet())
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
}

#[pymethods]
impl PyMesh {
    #[staticmethod]
    #[pyo3(signature = (size, cells, element = "brick", origin = None, tets_per_cell = 5))]
    fn r#box(
        py: Python<'_>,
        size: &Bound<'_, PyAny>,
        cells: (i64, i64, i64),
        element: &str,
        origin: Option<&Bound<'_, PyAny>>,
        tets_per_cell: usize,
    ) -> PyResult<Self> {
        let size = vec3(py, size, "size")?;
        let origin = match origin {
            Some(o) => vec3(py, o, "origin")?,
            None => [0.0; 3],
        };
        let mut c = [0usize; 3];
        for (d, v) in [cells.0, cells.1, cells.2].into_iter().enumerate() {
            if v < 1 {
                return Err(input_error(
                    py,
                    format!("cells[{d}] must be at least 1, got {v}"),
                ));
            }
            c[d] = v as usize;
        }
        let kind = kind_from(py, element)?;
        Ok(Self::wrap(
            Mesh::box_mesh_tets(size, c, kind, origin, tets_per_cell).py(py)?,
        ))
    }

    #[staticmethod]
    #[pyo3(signature = (kind, nodes, elements, reference_state = None))]
    fn from_arrays(
        py: Python<'_>,
        kind: &str,
        nodes: &Bound<'_, PyAny>,
        elements: &Bound<'_, PyAny>,
        reference_state: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let kind = kind_from(py, kind)?;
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

    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind().name()
    }
    #[getter]
    fn n_nodes(&self) -> usize {
        self.inner.n_nodes()
    }
    #[getter]
    fn n_dofs(&self) -> usize {
        self.inner.n_dofs()
    }
    #[getter]
    fn n_elements(&self) -> usize {
        self.inner.n_elements()
    }
    #[getter]
    fn dofs_per_node(&self) -> usize {
        self.inner.dofs_per_node()
    }
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<f64> = self.inner.nodes().iter().flatten().copied().collect();
        to_array2(py, v, self.inner.n_nodes(), 3)
    }
    #[getter]
    fn elements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let npe = self.inner.element().n_nodes();
        let v = self
            .inner
            .connectivity()
            .iter()
            .map(|&i| i as i64)
            .collect();
        to_index_array2(py, v, self.inner.n_elements(), npe)
    }
    fn reference_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_array1(py, self.inner.reference_state().to_vec())
    }
    fn with_reference_state(
        &self,
        py: Python<'_>,
        reference_state: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let r = vector(py, reference_state, "reference_state", self.inner.n_dofs())?;
        let m = (*self.inner).clone().with_reference(r).py(py)?;
        Ok(Self::wrap(m))
    }
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        element: i64,
        xi: &Bound<'py, PyAny>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<PositionAndGradient<'py>> {
        let el = index(py, element, "element")?;
        let xi = vec3(py, xi, "xi")?;
        let e = self.state(py, e)?;
        let (r, f) = self.inner.evaluate(el, xi, &e).py(py)?;
        Ok((to_array1(py, r.as_slice().to_vec()), from_matrix3(py, &f)))
    }
    fn locate<'py>(
        &self,
        py: Python<'py>,
        point: &Bound<'py, PyAny>,
    ) -> PyResult<(usize, Bound<'py, PyArray1<f64>>)> {
        let x = vec3(py, point, "point")?;
        let (e, xi) = self.inner.locate(x).py(py)?;
        Ok((e, to_array1(py, xi.to_vec())))
    }
    /// Curvature vectors (3, 3, 3): `[i, j, :] = r_XiXj` at xi of element.
    fn curvature<'py>(
        &self,
        py: Python<'py>,
        element: i64,
        xi: &Bound<'py, PyAny>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let el = index(py, element, "element")?;
        let xi = vec3(py, xi, "xi")?;
        let e = self.state(py, e)?;
        let c = curvature(&self.inner, el, xi, &e).py(py)?;
        let v: Vec<f64> = c
            .iter()
            .flat_map(|row| row.iter().flat_map(|r| r.iter().copied()))
            .collect();
        Ok(to_array3(py, v, (3, 3, 3)))
    }
    /// `F_a - F_b` (3, 3) at the reference point X on the common face of two elements.
    fn interface_jump<'py>(
        &self,
        py: Python<'py>,
        element_a: i64,
        element_b: i64,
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
    /// common face; column j is the jump of r_Xj.
    #[pyo3(signature = (element_a, element_b, e, n = 20))]
    fn max_interface_jump<'py>(
        &self,
        py: Python<'py>,
        element_a: i64,
        element_b: i64,
        e: &Bound<'py, PyAny>,
        n: usize,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let a = index(py, element_a, "element")?;
        let b = index(py, element_b, "element")?;
        let e = self.state(py, e)?;
        let d = max_interface_jump(&self.inner, a, b, &e, n).py(py)?;
        Ok(from_matrix3(py, &d))
    }
    /// Write state e (n_dofs,) to a ParaView .vtu file, bricks subdivided n per direction.
    #[pyo3(signature = (path, e, subdivisions = 4))]
    fn write_vtu(
        &self,
        py: Python<'_>,
        path: std::path::PathBuf,
        e: &Bound<'_, PyAny>,
        subdivisions: usize,
    ) -> PyResult<()> {
        let e = self.state(py, e)?;
        ancf_core::vtk::write_vtu(&path, &self.inner, &e, subdivisions).py(py)
    }
    fn nodes_on_plane(&self, py: Python<'_>, axis: usize, value: f64) -> PyResult<Vec<usize>> {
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
