//! Python bindings of `ancf-core`, compiled as the private module `ancf._ancf`.
//!
//! Thin by design: every method converts its arguments (shape checks naming the argument),
//! calls the core, and converts back. The public surface is `python/ancf/__init__.py`.

mod convert;
mod error;

use ancf_core::curvature::curvature;
use ancf_core::interface::{interface_jump, max_interface_jump};
use ancf_core::loads::{nodes_on_plane, traction_forces};
use ancf_core::quadrature::rule_for;
use ancf_core::{
    At, Constraints, ElementKind, Material, Mesh, Model, NeoHookean, Quantity, Reduction,
    SaintVenantKirchhoff, StaticOptions, StaticProblem, TimeFunction,
};
use convert::*;
use error::{input_error, IntoPy};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;
use std::sync::Mutex;

fn kind_from(py: Python<'_>, name: &str) -> PyResult<ElementKind> {
    ElementKind::from_name(name).ok_or_else(|| {
        input_error(
            py,
            format!(
                "unknown element kind {name:?}; known: {}",
                ElementKind::known_names()
            ),
        )
    })
}

/// A mesh of ANCF (or conventional) elements. See `ancf.Mesh`.
#[pyclass(name = "Mesh", module = "ancf._ancf", frozen)]
pub struct PyMesh {
    pub inner: Arc<Mesh>,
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
        Ok(Self {
            inner: Arc::new(Mesh::box_mesh_tets(size, c, kind, origin, tets_per_cell).py(py)?),
        })
    }

    /// Read a gmsh `.msh` (or any format meshio reads): hexahedra become bricks, tetrahedra
    /// `tet_element` ("ancf_tet", "ancf_tet_qp" or "tet4"). A file with both is an error, as
    /// are lower-dimensional cells only (surface meshes).
    #[staticmethod]
    #[pyo3(signature = (path, tet_element = "ancf_tet"))]
    fn from_file(py: Python<'_>, path: &Bound<'_, PyAny>, tet_element: &str) -> PyResult<Self> {
        let tet_kind = kind_from(py, tet_element)?;
        if !tet_kind.is_tet() {
            return Err(input_error(
                py,
                format!("tet_element must be a tetrahedral kind, got {tet_element:?}"),
            ));
        }
        let meshio = py.import("meshio").map_err(|_| {
            input_error(
                py,
                "Mesh.from_file needs the meshio package (pip install meshio)".into(),
            )
        })?;
        let m = meshio.call_method1("read", (path,)).map_err(|e| {
            error::to_py(
                py,
                ancf_core::AncfError::Input(format!("cannot read mesh file {path}: {e}")),
            )
        })?;
        let nodes = points(py, &m.getattr("points")?, "points")?;
        let mut hex: Vec<Vec<usize>> = Vec::new();
        let mut tet: Vec<Vec<usize>> = Vec::new();
        for block in m.getattr("cells")?.try_iter()? {
            let block = block?;
            let ty: String = block.getattr("type")?.extract()?;
            let data = index_rows(py, &block.getattr("data")?, "cells")?;
            match ty.as_str() {
                "hexahedron" => hex.extend(data),
                "tetra" => tet.extend(data),
                _ => {}
            }
        }
        let (kind, elements) = match (hex.is_empty(), tet.is_empty()) {
            (false, true) => (ElementKind::Brick3843, hex),
            (true, false) => (tet_kind, tet),
            (false, false) => {
                return Err(error::to_py(
                    py,
                    ancf_core::AncfError::Mesh(format!(
                    "{path} mixes {} hexahedra and {} tetrahedra; a mesh holds one element kind",
                    hex.len(),
                    tet.len()
                )),
                ))
            }
            (true, true) => {
                return Err(error::to_py(
                    py,
                    ancf_core::AncfError::Mesh(format!(
                        "{path} has no hexahedra or 4-node tetrahedra"
                    )),
                ))
            }
        };
        // Points not used by any volume cell (geometry vertices, surface-only nodes) are dropped.
        let mut map = vec![usize::MAX; nodes.len()];
        let mut kept = Vec::new();
        let elements: Vec<Vec<usize>> = elements
            .into_iter()
            .map(|c| {
                c.into_iter()
                    .map(|n| {
                        if n < map.len() && map[n] == usize::MAX {
                            map[n] = kept.len();
                            kept.push(nodes[n]);
                        }
                        map.get(n).copied().unwrap_or(usize::MAX)
                    })
                    .collect()
            })
            .collect();
        Ok(Self {
            inner: Arc::new(Mesh::new(kind, kept, elements, None).py(py)?),
        })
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
        Ok(Self { inner: Arc::new(m) })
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
        Ok(Self {
            inner: Arc::new(Mesh::new(kind, nodes, elements, reference).py(py)?),
        })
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
        Ok(Self { inner: Arc::new(m) })
    }
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        element: i64,
        xi: &Bound<'py, PyAny>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>)> {
        let el = element_index(py, element, self.inner.n_elements())?;
        let xi = vec3(py, xi, "xi")?;
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let (r, f) = self.inner.evaluate(el, xi, &e).py(py)?;
        let fv: Vec<f64> = (0..3)
            .flat_map(|i| (0..3).map(move |j| f[(i, j)]))
            .collect();
        Ok((
            to_array1(py, r.as_slice().to_vec()),
            to_array2(py, fv, 3, 3),
        ))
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
    ) -> PyResult<Bound<'py, numpy::PyArray3<f64>>> {
        let el = element_index(py, element, self.inner.n_elements())?;
        let xi = vec3(py, xi, "xi")?;
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let c = curvature(&self.inner, el, xi, &e).py(py)?;
        let v: Vec<f64> = (0..3)
            .flat_map(|i| (0..3).flat_map(move |j| (0..3).map(move |k| c[i][j][k])))
            .collect();
        Ok(numpy::IntoPyArray::into_pyarray(
            numpy::ndarray::Array3::from_shape_vec((3, 3, 3), v).expect("27"),
            py,
        ))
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
        let (a, b) = (
            element_index(py, element_a, self.inner.n_elements())?,
            element_index(py, element_b, self.inner.n_elements())?,
        );
        let x = vec3(py, point, "point")?;
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let d = interface_jump(&self.inner, a, b, x, &e).py(py)?;
        Ok(to_array2(
            py,
            (0..3)
                .flat_map(|i| (0..3).map(move |j| d[(i, j)]))
                .collect(),
            3,
            3,
        ))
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
        let (a, b) = (
            element_index(py, element_a, self.inner.n_elements())?,
            element_index(py, element_b, self.inner.n_elements())?,
        );
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let d = max_interface_jump(&self.inner, a, b, &e, n).py(py)?;
        Ok(to_array2(
            py,
            (0..3)
                .flat_map(|i| (0..3).map(move |j| d[(i, j)]))
                .collect(),
            3,
            3,
        ))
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
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        ancf_core::vtk::write_vtu(&path, &self.inner, &e, subdivisions).py(py)
    }
    fn nodes_on_plane<'py>(
        &self,
        py: Python<'py>,
        axis: usize,
        value: f64,
    ) -> PyResult<Vec<usize>> {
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

fn element_index(py: Python<'_>, element: i64, n: usize) -> PyResult<usize> {
    if element < 0 || element as usize >= n {
        return Err(input_error(
            py,
            format!("element {element} does not exist (the mesh has {n} elements)"),
        ));
    }
    Ok(element as usize)
}

macro_rules! material_class {
    ($py:ident, $name:literal, $core:ty) => {
        #[doc = concat!("`ancf.", $name, "(young_modulus, poisson_ratio, density, damping=0.0)`; `damping` is the Kelvin-Voigt retardation time (s)")]
        #[pyclass(name = $name, module = "ancf._ancf", frozen)]
        pub struct $py {
            pub inner: Arc<$core>,
        }
        #[pymethods]
        impl $py {
            #[new]
            #[pyo3(signature = (young_modulus, poisson_ratio, density, damping = 0.0))]
            fn new(
                py: Python<'_>,
                young_modulus: f64,
                poisson_ratio: f64,
                density: f64,
                damping: f64,
            ) -> PyResult<Self> {
                Ok(Self {
                    inner: Arc::new(
                        <$core>::new(young_modulus, poisson_ratio, density)
                            .and_then(|m| m.with_damping(damping))
                            .py(py)?,
                    ),
                })
            }
            #[getter]
            fn damping(&self) -> f64 {
                self.inner.damping
            }
            #[getter]
            fn young_modulus(&self) -> f64 {
                self.inner.young_modulus
            }
            #[getter]
            fn poisson_ratio(&self) -> f64 {
                self.inner.poisson_ratio
            }
            #[getter]
            fn density(&self) -> f64 {
                self.inner.density
            }
            /// Second Piola-Kirchhoff stress at deformation gradient F (3, 3).
            fn second_pk<'py>(
                &self,
                py: Python<'py>,
                f: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyArray2<f64>>> {
                let (v, shape) = f64_array(py, f, "F")?;
                if shape != [3, 3] {
                    return Err(input_error(
                        py,
                        format!("F must have shape (3, 3), got {shape:?}"),
                    ));
                }
                let fm = nalgebra::Matrix3::from_row_slice(&v);
                let s = self.inner.second_pk(&fm, &nalgebra::Matrix3::zeros());
                let sv: Vec<f64> = (0..3)
                    .flat_map(|i| (0..3).map(move |j| s[(i, j)]))
                    .collect();
                Ok(to_array2(py, sv, 3, 3))
            }
            /// Strain energy density W(F).
            fn energy_density(&self, py: Python<'_>, f: &Bound<'_, PyAny>) -> PyResult<f64> {
                let (v, shape) = f64_array(py, f, "F")?;
                if shape != [3, 3] {
                    return Err(input_error(
                        py,
                        format!("F must have shape (3, 3), got {shape:?}"),
                    ));
                }
                Ok(self
                    .inner
                    .energy_density(&nalgebra::Matrix3::from_row_slice(&v)))
            }
            fn __repr__(&self) -> String {
                format!(
                    "{}(young_modulus={}, poisson_ratio={}, density={})",
                    $name, self.inner.young_modulus, self.inner.poisson_ratio, self.inner.density
                )
            }
        }
    };
}

material_class!(PySvk, "SaintVenantKirchhoff", SaintVenantKirchhoff);
material_class!(PyNeoHookean, "NeoHookean", NeoHookean);

fn material_from(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Arc<dyn Material>> {
    if let Ok(m) = obj.cast::<PySvk>() {
        return Ok(m.get().inner.clone());
    }
    if let Ok(m) = obj.cast::<PyNeoHookean>() {
        return Ok(m.get().inner.clone());
    }
    Err(input_error(
        py,
        "material must be ancf.SaintVenantKirchhoff or ancf.NeoHookean".into(),
    ))
}

/// A mesh with a material (`ancf.Model` wraps it and returns scipy matrices).
#[pyclass(name = "Model", module = "ancf._ancf", frozen)]
pub struct PyModel {
    inner: Arc<Model>,
}

type Csc<'py> = (
    Bound<'py, PyArray1<f64>>,
    Vec<usize>,
    Vec<usize>,
    (usize, usize),
);

fn csc<'py>(py: Python<'py>, m: &ancf_core::CscMatrix) -> Csc<'py> {
    (
        to_array1(py, m.values.clone()),
        m.row_idx.clone(),
        m.col_ptr.clone(),
        (m.nrows, m.ncols),
    )
}

#[pymethods]
impl PyModel {
    /// Generalized-alpha dynamics in the reduced coordinates of `constraints` (plus clamps).
    /// Returns a dict of numpy arrays: t (n,), kinetic, strain, external_work, dissipated, violation,
    /// newton (n,), probes (n, n_probes, 3) positions of the probe points, and the run summary.
    #[pyo3(signature = (t_end, dt, clamped_nodes = Vec::new(), constraints = None, initial_state = None, initial_velocity = None, gravity = None, rho_inf = 0.8, probes = None, forces = None, max_iterations = 12, tol = 1e-10))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        t_end: f64,
        dt: f64,
        clamped_nodes: Vec<usize>,
        constraints: Option<&Bound<'py, PyConstraints>>,
        initial_state: Option<&Bound<'py, PyAny>>,
        initial_velocity: Option<&Bound<'py, PyAny>>,
        gravity: Option<&Bound<'py, PyAny>>,
        rho_inf: f64,
        probes: Option<&Bound<'py, PyAny>>,
        forces: Option<&Bound<'py, PyAny>>,
        max_iterations: usize,
        tol: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mesh = self.inner.mesh().clone();
        let n = mesh.n_dofs();
        let mut all = match constraints {
            Some(c) => c
                .get()
                .inner
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .clone(),
            None => Constraints::new(mesh.clone()),
        };
        let slots: Vec<usize> = (0..mesh.dofs_per_node() / 3).collect();
        for nd in clamped_nodes {
            all.fix_node(nd, &slots).py(py)?;
        }
        let red = all.reduce().py(py)?;
        let e0 = match initial_state {
            Some(e) => vector(py, e, "initial_state", n)?,
            None => mesh.reference_state().to_vec(),
        };
        let v0 = match initial_velocity {
            Some(v) => vector(py, v, "initial_velocity", n)?,
            None => vec![0.0; n],
        };
        let pts = match probes {
            Some(p) => points(py, p, "probes")?,
            None => Vec::new(),
        };
        let located: Vec<(usize, [f64; 3])> = pts
            .iter()
            .map(|p| mesh.locate(*p))
            .collect::<ancf_core::Result<_>>()
            .py(py)?;
        let opts = ancf_core::dynamics::DynamicOptions {
            dt,
            t_end,
            rho_inf,
            max_iterations,
            tolerance: tol,
            gravity: gravity.map(|g| vec3(py, g, "gravity")).transpose()?,
            forces: forces.map(|f| vector(py, f, "forces", n)).transpose()?,
            ..Default::default()
        };
        let mut rec: Vec<[f64; 7]> = Vec::new();
        let mut probe_pos: Vec<f64> = Vec::new();
        let result = py.detach(|| {
            self.inner
                .simulate(&red, &e0, &v0, &opts, &mut |info, e, _| {
                    rec.push([
                        info.t,
                        info.kinetic,
                        info.strain,
                        info.external_work,
                        info.constraint_violation,
                        info.newton_iterations as f64,
                        info.dissipated,
                    ]);
                    for (el, xi) in &located {
                        let r = mesh.evaluate(*el, *xi, e)?.0;
                        probe_pos.extend_from_slice(r.as_slice());
                    }
                    Ok(())
                })
        });
        let out = PyDict::new(py);
        let col = |k: usize| rec.iter().map(|r| r[k]).collect::<Vec<f64>>();
        out.set_item("t", to_array1(py, col(0)))?;
        out.set_item("kinetic", to_array1(py, col(1)))?;
        out.set_item("strain", to_array1(py, col(2)))?;
        out.set_item("external_work", to_array1(py, col(3)))?;
        out.set_item("violation", to_array1(py, col(4)))?;
        out.set_item("newton", to_array1(py, col(5)))?;
        out.set_item("dissipated", to_array1(py, col(6)))?;
        let np = pts.len();
        let steps = rec.len();
        let probes_arr = numpy::IntoPyArray::into_pyarray(
            numpy::ndarray::Array3::from_shape_vec((steps, np, 3), probe_pos)
                .expect("probe layout"),
            py,
        );
        out.set_item("probes", probes_arr)?;
        out.set_item("n_reduced", red.n_reduced)?;
        match result {
            Ok(sum) => {
                out.set_item("steps", sum.steps)?;
                out.set_item("rejected_steps", sum.rejected_steps)?;
                out.set_item("newton_iterations", sum.newton_iterations)?;
                out.set_item("factorizations", sum.factorizations)?;
                out.set_item("wall_time", sum.wall_time)?;
                Ok(out)
            }
            // keep what was computed: the error carries the partial series
            Err(e) => {
                let err = error::to_py(py, e);
                err.value(py).setattr("partial", out)?;
                Err(err)
            }
        }
    }

    #[new]
    #[pyo3(signature = (mesh, material, quadrature = None))]
    fn new(
        py: Python<'_>,
        mesh: &Bound<'_, PyMesh>,
        material: &Bound<'_, PyAny>,
        quadrature: Option<usize>,
    ) -> PyResult<Self> {
        let mesh = mesh.get().inner.clone();
        let mat = material_from(py, material)?;
        let kind = mesh.kind();
        let model = match quadrature {
            None => Model::new(mesh, mat),
            Some(n) => rule_for(kind, n).and_then(|rule| Model::with_rule(mesh, mat, rule)),
        }
        .py(py)?;
        Ok(Self {
            inner: Arc::new(model),
        })
    }
    #[getter]
    fn n_dofs(&self) -> usize {
        self.inner.n_dofs()
    }
    #[getter]
    fn volume(&self) -> f64 {
        self.inner.volume()
    }
    #[getter]
    fn n_quadrature_points(&self) -> usize {
        self.inner.rule().len()
    }
    fn mass_matrix_csc<'py>(&self, py: Python<'py>) -> Csc<'py> {
        let m = py.detach(|| self.inner.mass_matrix().clone());
        csc(py, &m)
    }
    fn tangent_stiffness_csc<'py>(
        &self,
        py: Python<'py>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<Csc<'py>> {
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let k = py.detach(|| self.inner.tangent_stiffness(&e)).py(py)?;
        Ok(csc(py, &k))
    }
    fn gravity_forces<'py>(
        &self,
        py: Python<'py>,
        g: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let g = vec3(py, g, "g")?;
        Ok(to_array1(py, self.inner.gravity_forces(g)))
    }
    fn internal_forces<'py>(
        &self,
        py: Python<'py>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let f = py.detach(|| self.inner.internal_forces(&e)).py(py)?;
        Ok(to_array1(py, f))
    }
    fn strain_energy(&self, py: Python<'_>, e: &Bound<'_, PyAny>) -> PyResult<f64> {
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        py.detach(|| self.inner.strain_energy(&e)).py(py)
    }
    fn traction_forces<'py>(
        &self,
        py: Python<'py>,
        axis: usize,
        value: f64,
        traction: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = vec3(py, traction, "traction")?;
        let f = traction_forces(self.inner.mesh(), axis, value, &|_| t).py(py)?;
        Ok(to_array1(py, f))
    }
    #[pyo3(signature = (clamped_nodes, nodal_forces = None, gravity = None, load_steps = 1, forces = None, fixed_dofs = None, max_iterations = 25, tol = 1e-10, constraints = None))]
    #[allow(clippy::too_many_arguments)]
    fn solve_static<'py>(
        &self,
        py: Python<'py>,
        clamped_nodes: Vec<i64>,
        nodal_forces: Option<&Bound<'py, PyDict>>,
        gravity: Option<&Bound<'py, PyAny>>,
        load_steps: i64,
        forces: Option<&Bound<'py, PyAny>>,
        fixed_dofs: Option<Vec<i64>>,
        max_iterations: usize,
        tol: f64,
        constraints: Option<&Bound<'py, PyConstraints>>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyDict>)> {
        let n_nodes = self.inner.mesh().n_nodes();
        let n = self.inner.n_dofs();
        let mut clamp = Vec::with_capacity(clamped_nodes.len());
        for c in clamped_nodes {
            if c < 0 || c as usize >= n_nodes {
                return Err(input_error(
                    py,
                    format!("clamped node {c} does not exist (the mesh has {n_nodes} nodes)"),
                ));
            }
            clamp.push(c as usize);
        }
        let mut fixed = self.inner.node_dofs(&clamp).py(py)?;
        for d in fixed_dofs.unwrap_or_default() {
            if d < 0 || d as usize >= n {
                return Err(input_error(
                    py,
                    format!("fixed DOF {d} does not exist (the model has {n} DOF)"),
                ));
            }
            fixed.push(d as usize);
        }
        fixed.sort_unstable();
        fixed.dedup();
        let mut nf = Vec::new();
        if let Some(d) = nodal_forces {
            for (k, v) in d.iter() {
                let node: i64 = k.extract().map_err(|_| {
                    input_error(py, format!("nodal_forces key {k} is not a node index"))
                })?;
                if node < 0 || node as usize >= n_nodes {
                    return Err(input_error(
                        py,
                        format!("nodal force on node {node}, but the mesh has {n_nodes} nodes"),
                    ));
                }
                nf.push((
                    node as usize,
                    vec3(py, &v, &format!("nodal_forces[{node}]"))?,
                ));
            }
        }
        if load_steps < 1 {
            return Err(input_error(
                py,
                format!("load_steps must be at least 1, got {load_steps}"),
            ));
        }
        let problem = StaticProblem {
            fixed_dofs: fixed,
            nodal_forces: nf,
            forces: forces.map(|f| vector(py, f, "forces", n)).transpose()?,
            gravity: gravity.map(|g| vec3(py, g, "gravity")).transpose()?,
        };
        let opts = StaticOptions {
            load_steps: load_steps as usize,
            max_iterations,
            tolerance: tol,
            initial: None,
        };
        let info = PyDict::new(py);
        let sol = match constraints {
            None => py
                .detach(|| self.inner.solve_static(&problem, &opts))
                .py(py)?,
            Some(c) => {
                let c = c.get();
                if !Arc::ptr_eq(&c.mesh, self.inner.mesh()) && c.mesh.n_dofs() != n {
                    return Err(input_error(
                        py,
                        "the constraints belong to another mesh".into(),
                    ));
                }
                // supports become rows of the same elimination
                let mut all = c.inner.lock().unwrap_or_else(|p| p.into_inner()).clone();
                let eo = self.inner.mesh().reference_state().to_vec();
                let vals: Vec<f64> = problem.fixed_dofs.iter().map(|&d| eo[d]).collect();
                all.fix_dofs(&problem.fixed_dofs, &vals).py(py)?;
                let red = all.reduce().py(py)?;
                info.set_item("n_reduced", red.n_reduced)?;
                info.set_item("rank", red.rank)?;
                info.set_item("redundant", red.redundant.len())?;
                let p2 = StaticProblem {
                    fixed_dofs: Vec::new(),
                    ..problem
                };
                py.detach(|| self.inner.solve_static_reduced(&p2, &red, &opts))
                    .py(py)?
            }
        };
        info.set_item("iterations", sol.iterations)?;
        info.set_item("iterations_per_step", sol.iterations_per_step.clone())?;
        info.set_item("residual", sol.residual)?;
        info.set_item("residual_scale", sol.residual_scale)?;
        info.set_item("wall_time", sol.wall_time)?;
        info.set_item("n_free", sol.n_free)?;
        Ok((to_array1(py, sol.e), info))
    }
}

/// A scalar function of time for constraint right-hand sides.
#[pyclass(name = "TimeFunction", module = "ancf._ancf", frozen)]
pub struct PyTimeFunction {
    inner: TimeFunction,
}

#[pymethods]
impl PyTimeFunction {
    #[staticmethod]
    fn constant(value: f64) -> Self {
        Self {
            inner: TimeFunction::Constant(value),
        }
    }
    /// `offset + amplitude sin(omega t + phase)`
    #[staticmethod]
    #[pyo3(signature = (amplitude, omega, phase = 0.0, offset = 0.0))]
    fn harmonic(amplitude: f64, omega: f64, phase: f64, offset: f64) -> Self {
        Self {
            inner: TimeFunction::Harmonic {
                offset,
                amplitude,
                omega,
                phase,
            },
        }
    }
    /// `sum_k c[k] t^k`
    #[staticmethod]
    fn polynomial(coefficients: Vec<f64>) -> Self {
        Self {
            inner: TimeFunction::Polynomial(coefficients),
        }
    }
    /// Piecewise linear through (t, v).
    #[staticmethod]
    fn table(py: Python<'_>, t: Vec<f64>, v: Vec<f64>) -> PyResult<Self> {
        let f = TimeFunction::Table { t, v };
        f.validate().py(py)?;
        Ok(Self { inner: f })
    }
    /// (value, first derivative, second derivative) at t.
    fn __call__(&self, t: f64) -> (f64, f64, f64) {
        let v = self.inner.eval(t);
        (v[0], v[1], v[2])
    }
}

fn at_from(py: Python<'_>, node: Option<i64>, point: Option<&Bound<'_, PyAny>>) -> PyResult<At> {
    match (node, point) {
        (Some(n), None) => {
            if n < 0 {
                return Err(input_error(py, format!("node {n} does not exist")));
            }
            Ok(At::Node(n as usize))
        }
        (None, Some(p)) => Ok(At::Point(vec3(py, p, "point")?)),
        _ => Err(input_error(
            py,
            "give exactly one of node= or point=".into(),
        )),
    }
}

fn axes_from(py: Python<'_>, axes: Option<Vec<i64>>) -> PyResult<Vec<usize>> {
    match axes {
        None => Ok(vec![0, 1, 2]),
        Some(a) => a
            .into_iter()
            .map(|v| {
                if (0..3).contains(&v) {
                    Ok(v as usize)
                } else {
                    Err(input_error(py, format!("axes must be 0, 1 or 2, got {v}")))
                }
            })
            .collect(),
    }
}

/// A builder of linear constraints `C e = d(t)` on a mesh. See `ancf.Constraints`.
#[pyclass(name = "Constraints", module = "ancf._ancf", frozen)]
pub struct PyConstraints {
    inner: Mutex<Constraints>,
    mesh: Arc<Mesh>,
}

impl PyConstraints {
    fn with<T>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut Constraints) -> ancf_core::Result<T>,
    ) -> PyResult<T> {
        let mut g = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        f(&mut g).py(py)
    }
    fn elements(&self, py: Python<'_>, a: i64, b: i64) -> PyResult<(usize, usize)> {
        let n = self.mesh.n_elements();
        Ok((element_index(py, a, n)?, element_index(py, b, n)?))
    }

    /// The two sites of a continuity condition and its axes: (element a, where on a, element b,
    /// where on b (`point_b`, else the same), axes).
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn sites(
        &self,
        py: Python<'_>,
        element_a: i64,
        element_b: i64,
        node: Option<i64>,
        point: Option<&Bound<'_, PyAny>>,
        point_b: Option<&Bound<'_, PyAny>>,
        axes: Option<Vec<i64>>,
    ) -> PyResult<(usize, At, usize, At, Vec<usize>)> {
        let (a, b) = self.elements(py, element_a, element_b)?;
        let at = at_from(py, node, point)?;
        let at_b = match point_b {
            Some(p) => At::Point(vec3(py, p, "point_b")?),
            None => at,
        };
        Ok((a, at, b, at_b, axes_from(py, axes)?))
    }
}

#[pymethods]
impl PyConstraints {
    #[new]
    fn new(mesh: &Bound<'_, PyMesh>) -> Self {
        let m = mesh.get().inner.clone();
        Self {
            inner: Mutex::new(Constraints::new(m.clone())),
            mesh: m,
        }
    }
    #[getter]
    fn n_rows(&self) -> usize {
        self.inner.lock().unwrap_or_else(|p| p.into_inner()).len()
    }
    #[getter]
    fn names(&self) -> Vec<String> {
        self.inner
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .rows()
            .iter()
            .map(|r| r.name.clone())
            .collect()
    }
    #[pyo3(signature = (element_a, element_b, node = None, point = None, components = vec![(1, 2), (1, 3)], axes = None, point_b = None))]
    #[allow(clippy::too_many_arguments)]
    fn curvature_continuity(
        &self,
        py: Python<'_>,
        element_a: i64,
        element_b: i64,
        node: Option<i64>,
        point: Option<&Bound<'_, PyAny>>,
        components: Vec<(usize, usize)>,
        axes: Option<Vec<i64>>,
        point_b: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let (a, at, b, at_b, axes) =
            self.sites(py, element_a, element_b, node, point, point_b, axes)?;
        for &(i, j) in &components {
            if !(1..=3).contains(&i) || !(1..=3).contains(&j) {
                return Err(input_error(
                    py,
                    format!("curvature component ({i}, {j}) must use indices 1..3"),
                ));
            }
        }
        self.with(py, |c| {
            let mut n = 0;
            for &(i, j) in &components {
                let q = Quantity::Curvature(
                    nalgebra::Vector3::ith(i - 1, 1.0),
                    nalgebra::Vector3::ith(j - 1, 1.0),
                );
                n += c.equate(q, a, at, b, at_b, &axes)?;
            }
            Ok(n)
        })
    }
    #[pyo3(signature = (element_a, element_b, node = None, point = None, gradients = None, direction = None, axes = None, point_b = None))]
    #[allow(clippy::too_many_arguments)]
    fn gradient_continuity(
        &self,
        py: Python<'_>,
        element_a: i64,
        element_b: i64,
        node: Option<i64>,
        point: Option<&Bound<'_, PyAny>>,
        gradients: Option<Vec<usize>>,
        direction: Option<&Bound<'_, PyAny>>,
        axes: Option<Vec<i64>>,
        point_b: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let (a, at, b, at_b, axes) =
            self.sites(py, element_a, element_b, node, point, point_b, axes)?;
        let dirs: Vec<nalgebra::Vector3<f64>> = match (gradients, direction) {
            (Some(g), None) => g
                .into_iter()
                .map(|j| {
                    if (1..=3).contains(&j) {
                        Ok(nalgebra::Vector3::ith(j - 1, 1.0))
                    } else {
                        Err(input_error(
                            py,
                            format!("gradient index {j} must be 1, 2 or 3"),
                        ))
                    }
                })
                .collect::<PyResult<_>>()?,
            (None, Some(d)) => vec![nalgebra::Vector3::from(vec3(py, d, "direction")?)],
            (None, None) => (0..3).map(|j| nalgebra::Vector3::ith(j, 1.0)).collect(),
            _ => {
                return Err(input_error(
                    py,
                    "give gradients= or direction=, not both".into(),
                ))
            }
        };
        self.with(py, |c| {
            let mut n = 0;
            for d in dirs {
                n += c.equate(Quantity::Gradient(d), a, at, b, at_b, &axes)?;
            }
            Ok(n)
        })
    }
    #[pyo3(signature = (element_a, element_b, node = None, point = None, axes = None, point_b = None))]
    #[allow(clippy::too_many_arguments)]
    fn position_continuity(
        &self,
        py: Python<'_>,
        element_a: i64,
        element_b: i64,
        node: Option<i64>,
        point: Option<&Bound<'_, PyAny>>,
        axes: Option<Vec<i64>>,
        point_b: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let (a, at, b, at_b, axes) =
            self.sites(py, element_a, element_b, node, point, point_b, axes)?;
        self.with(py, |c| c.equate(Quantity::Position, a, at, b, at_b, &axes))
    }
    /// Hold node coordinates at their reference values: position and/or gradients.
    #[pyo3(signature = (node, position = true, gradients = true))]
    fn fix_node(&self, py: Python<'_>, node: i64, position: bool, gradients: bool) -> PyResult<()> {
        if node < 0 {
            return Err(input_error(py, format!("node {node} does not exist")));
        }
        let mut slots = Vec::new();
        if position {
            slots.push(0);
        }
        if gradients && self.mesh.dofs_per_node() == 12 {
            slots.extend([1, 2, 3]);
        }
        self.with(py, |c| c.fix_node(node as usize, &slots))
    }
    /// Hold single coordinates at given values (default: their reference values).
    #[pyo3(signature = (dofs, values = None))]
    fn fix_dofs(&self, py: Python<'_>, dofs: Vec<usize>, values: Option<Vec<f64>>) -> PyResult<()> {
        let n = self.mesh.n_dofs();
        if let Some(&d) = dofs.iter().find(|&&d| d >= n) {
            return Err(input_error(
                py,
                format!("DOF {d} does not exist (the mesh has {n} DOF)"),
            ));
        }
        let v = values.unwrap_or_else(|| {
            dofs.iter()
                .map(|&d| self.mesh.reference_state()[d])
                .collect()
        });
        self.with(py, |c| c.fix_dofs(&dofs, &v))
    }
    /// Nodes slide on the plane n . r = offset(t) (offset a number or an ancf.TimeFunction).
    #[pyo3(signature = (nodes, normal, offset = None))]
    fn slip_plane(
        &self,
        py: Python<'_>,
        nodes: Vec<usize>,
        normal: &Bound<'_, PyAny>,
        offset: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let n = vec3(py, normal, "normal")?;
        let f = match offset {
            None => TimeFunction::Constant(0.0),
            Some(o) => {
                if let Ok(tf) = o.cast::<PyTimeFunction>() {
                    tf.get().inner.clone()
                } else {
                    TimeFunction::Constant(o.extract::<f64>().map_err(|_| {
                        input_error(py, "offset must be a number or an ancf.TimeFunction".into())
                    })?)
                }
            }
        };
        self.with(py, |c| c.slip_plane(&nodes, n, f))
    }
    /// Prescribe a position component (axis 0-2) of a material point of an element:
    /// r_axis = value(t), value a number or an ancf.TimeFunction (a spherical joint to a body
    /// whose motion is prescribed).
    #[pyo3(signature = (element, axis, value, node = None, point = None))]
    fn prescribe_position(
        &self,
        py: Python<'_>,
        element: i64,
        axis: usize,
        value: &Bound<'_, PyAny>,
        node: Option<i64>,
        point: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let e = element_index(py, element, self.mesh.n_elements())?;
        let at = at_from(py, node, point)?;
        let f = if let Ok(tf) = value.cast::<PyTimeFunction>() {
            tf.get().inner.clone()
        } else {
            TimeFunction::Constant(value.extract::<f64>().map_err(|_| {
                input_error(py, "value must be a number or an ancf.TimeFunction".into())
            })?)
        };
        self.with(py, |c| c.prescribe_position(e, at, axis, f))
    }
    /// Raw rows: C (m, n_dofs) dense or scipy.sparse, d (m,).
    fn linear(&self, py: Python<'_>, c: &Bound<'_, PyAny>, d: &Bound<'_, PyAny>) -> PyResult<()> {
        let n = self.mesh.n_dofs();
        let coo = py
            .import("scipy.sparse")?
            .call_method1("coo_matrix", (c,))?;
        let shape: (usize, usize) = coo.getattr("shape")?.extract()?;
        if shape.1 != n {
            return Err(input_error(
                py,
                format!("C must have {n} columns (the mesh's DOF), got shape {shape:?}"),
            ));
        }
        let rows: Vec<i64> = coo.getattr("row")?.call_method0("tolist")?.extract()?;
        let cols: Vec<i64> = coo.getattr("col")?.call_method0("tolist")?.extract()?;
        let vals: Vec<f64> = coo.getattr("data")?.call_method0("tolist")?.extract()?;
        let d = vector(py, d, "d", shape.0)?;
        let mut out: Vec<(Vec<(usize, f64)>, f64)> = d.iter().map(|&v| (Vec::new(), v)).collect();
        for ((r, c), v) in rows.into_iter().zip(cols).zip(vals) {
            out[r as usize].0.push((c as usize, v));
        }
        self.with(py, |cs| cs.linear(out))
    }
    /// Curvature continuity on every shared face (see the docs); returns the rows added.
    fn curvature_continuity_on_interfaces(&self, py: Python<'_>) -> PyResult<usize> {
        self.with(py, |c| c.curvature_continuity_on_interfaces())
    }
    /// Eliminate: e = B q + e_p(t).
    fn reduce(&self, py: Python<'_>) -> PyResult<PyReduction> {
        let red = self.with(py, |c| c.reduce())?;
        Ok(PyReduction {
            inner: Arc::new(red),
        })
    }
}

/// `e = B q + e_p(t)`: the result of `Constraints.reduce()`.
#[pyclass(name = "Reduction", module = "ancf._ancf", frozen)]
pub struct PyReduction {
    inner: Arc<Reduction>,
}

#[pymethods]
impl PyReduction {
    #[getter]
    fn n_full(&self) -> usize {
        self.inner.n_full
    }
    #[getter]
    fn n_reduced(&self) -> usize {
        self.inner.n_reduced
    }
    #[getter]
    fn rank(&self) -> usize {
        self.inner.rank
    }
    /// The dropped (redundant) constraints, by name.
    #[getter]
    fn redundant(&self) -> Vec<String> {
        self.inner.redundant.clone()
    }
    #[getter]
    fn redundant_rows(&self) -> Vec<usize> {
        self.inner.redundant_rows.clone()
    }
    /// Full index of each reduced coordinate (n_reduced,).
    #[getter]
    fn independent(&self) -> Vec<usize> {
        self.inner.independent.clone()
    }
    /// B, scipy.sparse (n_full, n_reduced).
    #[getter]
    #[allow(non_snake_case)]
    fn B<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let b = &self.inner.b;
        let sp = py.import("scipy.sparse")?;
        sp.call_method1(
            "csc_matrix",
            (
                (
                    to_array1(py, b.values.clone()),
                    b.row_idx.clone(),
                    b.col_ptr.clone(),
                ),
                (b.nrows, b.ncols),
            ),
        )
    }
    /// e = B q + e_p(t), (n_full,).
    #[pyo3(signature = (q, t = 0.0))]
    fn expand<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        t: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = vector(py, q, "q", self.inner.n_reduced)?;
        Ok(to_array1(py, self.inner.expand(&q, t).py(py)?))
    }
    /// The reduced coordinates (n_reduced,) of a full state.
    fn project<'py>(
        &self,
        py: Python<'py>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let e = vector(py, e, "e", self.inner.n_full)?;
        Ok(to_array1(py, self.inner.project(&e)))
    }
    /// e_p(t) (derivative = 0), its velocity (1) or acceleration (2), (n_full,).
    #[pyo3(signature = (t = 0.0, derivative = 0))]
    fn e_p<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        derivative: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if derivative > 2 {
            return Err(input_error(py, "derivative must be 0, 1 or 2".into()));
        }
        Ok(to_array1(py, self.inner.e_p(t, derivative)))
    }
    /// max |C e - d(t)|.
    #[pyo3(signature = (e, t = 0.0))]
    fn violation(&self, py: Python<'_>, e: &Bound<'_, PyAny>, t: f64) -> PyResult<f64> {
        let e = vector(py, e, "e", self.inner.n_full)?;
        Ok(self.inner.violation(&e, t))
    }
    fn __repr__(&self) -> String {
        format!(
            "Reduction(n_full={}, n_reduced={}, rank={}, redundant={})",
            self.inner.n_full,
            self.inner.n_reduced,
            self.inner.rank,
            self.inner.redundant.len()
        )
    }
}

/// A scene file (TOML): `Scene.from_file(path)`, `Scene.from_toml(text)`,
/// `Scene.from_dict(d)`, `scene.run()`.
#[pyclass(name = "Scene", module = "ancf._ancf", frozen)]
pub struct PyScene {
    inner: ancf_core::scene::Scene,
}

#[pymethods]
impl PyScene {
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: ancf_core::scene::Scene::from_file(&path).py(py)?,
        })
    }
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        Ok(Self {
            inner: ancf_core::scene::Scene::from_toml(text).py(py)?,
        })
    }
    /// A scene from a dict with the scene file's sections (`{"mesh": {...}, "body": [...]}`),
    /// e.g. built in Python or read with `tomllib`.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
        Ok(Self {
            inner: ancf_core::scene::Scene::from_json(&text).py(py)?,
        })
    }
    /// The scene as a dict (all fields, defaults filled in): edit it and pass it back to
    /// `Scene.from_dict`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.inner.to_json().py(py)?;
        py.import("json")?.call_method1("loads", (text,))
    }
    #[getter]
    fn is_dynamic(&self) -> bool {
        self.inner.dynamics.is_some()
    }
    /// A copy with other dynamic settings (any left None keep their value).
    #[pyo3(signature = (dt = None, rho_inf = None, t_end = None, output_every = None))]
    fn with_dynamics(
        &self,
        py: Python<'_>,
        dt: Option<f64>,
        rho_inf: Option<f64>,
        t_end: Option<f64>,
        output_every: Option<usize>,
    ) -> PyResult<Self> {
        let mut s = self.inner.clone();
        let d = s.dynamics.as_mut().ok_or_else(|| {
            error::to_py(
                py,
                ancf_core::AncfError::Scene("the scene has no [dynamics] section".into()),
            )
        })?;
        if let Some(v) = dt {
            d.dt = v;
        }
        if let Some(v) = rho_inf {
            d.rho_inf = v;
        }
        if let Some(v) = t_end {
            d.t_end = v;
        }
        if let Some(v) = output_every {
            d.output_every = v;
        }
        s.output.vtu_every = 0;
        Ok(Self { inner: s })
    }
    /// Run the scene. Dynamic: a dict with `t` (n,), one (n,) array per probe column (names as in
    /// probes.csv, e.g. `A_x`, `B_dF11`) and `summary`. Static: `e` (n_dofs,) and `summary`.
    fn run<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        if self.inner.dynamics.is_some() {
            let cols = self.inner.probe_columns();
            let mut t: Vec<f64> = Vec::new();
            let mut data: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
            let rep = py
                .detach(|| {
                    self.inner.run_dynamic(&mut |_, ti, v, _| {
                        t.push(ti);
                        for (d, x) in data.iter_mut().zip(v) {
                            d.push(*x);
                        }
                        Ok(())
                    })
                })
                .py(py)?;
            out.set_item("t", to_array1(py, t))?;
            for (c, d) in cols.into_iter().zip(data) {
                out.set_item(c, to_array1(py, d))?;
            }
            // every field of the run summary (as in summary.json), plus `wall_time`
            let text = ancf_core::scene::report_json(&rep).py(py)?;
            let summary = py.import("json")?.call_method1("loads", (text,))?;
            summary.set_item("wall_time", rep.wall_time_s)?;
            out.set_item("summary", summary)?;
        } else {
            let (rep, sol, _) = py.detach(|| self.inner.run_static()).py(py)?;
            out.set_item("e", to_array1(py, sol.e))?;
            let summary = PyDict::new(py);
            summary.set_item("n_dofs", rep.n_dofs)?;
            summary.set_item("newton_iterations", rep.newton_iterations)?;
            summary.set_item("tip_displacement", rep.tip_displacement.to_vec())?;
            summary.set_item("wall_time", rep.wall_time_s)?;
            out.set_item("summary", summary)?;
        }
        Ok(out)
    }
}

#[pymodule]
fn _ancf(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMesh>()?;
    m.add_class::<PySvk>()?;
    m.add_class::<PyNeoHookean>()?;
    m.add_class::<PyModel>()?;
    m.add_class::<PyConstraints>()?;
    m.add_class::<PyReduction>()?;
    m.add_class::<PyTimeFunction>()?;
    m.add_class::<PyScene>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
