//! `ancf.Constraints` (a builder of linear constraints `C e = d(t)`: continuity of position,
//! gradients and curvature, fixed coordinates, slip planes, prescribed motion, raw rows) and
//! `ancf.Reduction`, the elimination `e = B q + e_p(t)` it reduces to.

use ancf_core::constraint::{PointJoint, TieKind};
use ancf_core::{At, Constraints, Mesh, Model, Quantity, Reduction};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

use crate::convert::*;
use crate::error::{input_error, IntoPy};
use crate::handle::model_of;
use crate::mesh::PyMesh;
use crate::part::part_index;
use crate::time_function::time_function_from;

/// The reference values of coordinates `dofs` of the reference state `reference` (a DOF past
/// the end gets a placeholder: the core rejects it, naming the DOF).
pub fn reference_values(reference: &[f64], dofs: &[usize]) -> Vec<f64> {
    dofs.iter()
        .map(|&d| reference.get(d).copied().unwrap_or(0.0))
        .collect()
}

/// Where on an element: exactly one of a node (of the element) or a reference point.
fn at_from(py: Python<'_>, node: Option<i64>, point: Option<&Bound<'_, PyAny>>) -> PyResult<At> {
    match (node, point) {
        (Some(n), None) => Ok(At::Node(index(py, n, "node")?)),
        (None, Some(p)) => Ok(At::Point(vec3(py, p, "point")?)),
        _ => Err(input_error(
            py,
            "give exactly one of node= or point=".into(),
        )),
    }
}

/// The curvatures `r_XiXj` of the 1-based pairs `components`.
fn curvatures(py: Python<'_>, components: &[(i64, i64)]) -> PyResult<Vec<Quantity>> {
    components
        .iter()
        .map(|&(i, j)| {
            if !(1..=3).contains(&i) || !(1..=3).contains(&j) {
                return Err(input_error(
                    py,
                    format!("components: curvature component ({i}, {j}) must use indices 1..3"),
                ));
            }
            Ok(Quantity::Curvature(
                Vector3::ith(i as usize - 1, 1.0),
                Vector3::ith(j as usize - 1, 1.0),
            ))
        })
        .collect()
}

/// The unit vector of the 1-based structure direction `j` of a gradient r_Xj.
fn gradient_direction(py: Python<'_>, j: i64) -> PyResult<Vector3<f64>> {
    let j = int_in(py, j, "gradients: gradient index", 1, 3)?;
    Ok(Vector3::ith(j - 1, 1.0))
}

/// A builder of linear constraints `C e = d(t)` on a mesh, or on a part of a model of several
/// (`Constraints.for_model`). See `ancf.Constraints`.
#[pyclass(name = "Constraints", module = "ancf._ancf", frozen)]
pub struct PyConstraints {
    pub inner: Mutex<Constraints>,
    /// The mesh the element, node and point arguments refer to (the part's).
    pub mesh: Arc<Mesh>,
    /// The model of `Constraints.for_model` (None: `Constraints(mesh)`).
    pub model: Option<Arc<Model>>,
}

/// The ends of a tie or joint: parts `a` and `b` (names or indices) of `model`.
fn two_parts(
    py: Python<'_>,
    model: &Model,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
) -> PyResult<(usize, usize)> {
    Ok((
        part_index(py, model, a, "a")?,
        part_index(py, model, b, "b")?,
    ))
}

impl PyConstraints {
    /// The number of global coordinates the rows refer to.
    pub fn n_full(&self) -> usize {
        self.inner
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .n_full()
    }

    /// The reference state of the coordinates the rows refer to (the model's, or the mesh's).
    fn reference(&self) -> &[f64] {
        match &self.model {
            Some(m) => m.reference_state(),
            None => self.mesh.reference_state(),
        }
    }

    /// `model` (an `ancf.Model`) if it is the one these constraints are for: the model of
    /// `for_model`, or for `Constraints(mesh)` any model with the mesh's coordinates.
    fn own_model(&self, py: Python<'_>, model: &Bound<'_, PyAny>) -> PyResult<Arc<Model>> {
        let m = model_of(model, "model")?;
        match &self.model {
            Some(own) if !Arc::ptr_eq(own, &m) => Err(input_error(
                py,
                "model: the constraints were built for another model (Constraints.for_model)"
                    .into(),
            )),
            _ if m.n_dofs() != self.n_full() => Err(input_error(
                py,
                format!(
                    "model: the constraints are for {} coordinates, the model has {}",
                    self.n_full(),
                    m.n_dofs()
                ),
            )),
            _ => Ok(m),
        }
    }

    /// A copy of the rows built so far.
    pub fn snapshot(&self) -> Constraints {
        self.inner.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }

    /// Run a builder call on the constraints; a call that fails adds no rows (the core adds
    /// rows one by one and may stop half-way, e.g. at the second of two axes).
    fn with<T>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut Constraints) -> ancf_core::Result<T>,
    ) -> PyResult<T> {
        let mut g = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let mut trial = g.clone();
        let out = f(&mut trial).py(py)?;
        *g = trial;
        Ok(out)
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
        let a = index(py, element_a, "element")?;
        let b = index(py, element_b, "element")?;
        let at = at_from(py, node, point)?;
        let at_b = match point_b {
            Some(p) => At::Point(vec3(py, p, "point_b")?),
            None => at,
        };
        let axes = match axes {
            Some(v) => {
                v.into_iter()
                    .map(|a| {
                        usize::try_from(a).ok().filter(|&a| a < 3).ok_or_else(|| {
                            input_error(py, format!("axes: axis {a} must be 0, 1 or 2"))
                        })
                    })
                    .collect::<PyResult<_>>()?
            }
            None => vec![0, 1, 2],
        };
        Ok((a, at, b, at_b, axes))
    }
}

#[pymethods]
impl PyConstraints {
    /// An empty set of constraints on `mesh`.
    #[new]
    fn new(mesh: &Bound<'_, PyMesh>) -> Self {
        let m = mesh.get().inner.clone();
        Self {
            inner: Mutex::new(Constraints::new(m.clone())),
            mesh: m,
            model: None,
        }
    }
    /// An empty set of constraints on a model (of several parts): the element, node and point
    /// arguments of the builder calls refer to part `part` (a name or an index), the rows to
    /// the model's coordinates (a raw DOF of `fix_dofs` or `linear` is global).
    #[staticmethod]
    #[pyo3(signature = (model, part = None))]
    fn for_model(
        py: Python<'_>,
        model: &Bound<'_, PyAny>,
        part: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let m = model_of(model, "model")?;
        let p = match part {
            Some(part) => part_index(py, &m, part, "part")?,
            None => 0,
        };
        Ok(Self {
            inner: Mutex::new(Constraints::for_model(&m, p)),
            mesh: m.part(p).mesh().clone(),
            model: Some(m),
        })
    }
    /// Tie parts `a` and `b` (names or indices) of `model` where they share faces (coincident
    /// nodes): `kind` "interface" (positions and the gradients along the interface, the
    /// default) or "full" (every coordinate). Returns the tied node pairs (n, 2) (part-local
    /// node numbers of a, of b).
    #[pyo3(signature = (model, a, b, kind = "interface"))]
    fn tie<'py>(
        &self,
        py: Python<'py>,
        model: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        b: &Bound<'py, PyAny>,
        kind: &str,
    ) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let m = self.own_model(py, model)?;
        let (a, b) = two_parts(py, &m, a, b)?;
        let kind = TieKind::from_name(kind).ok_or_else(|| {
            input_error(
                py,
                format!("kind must be \"interface\" or \"full\", got {kind:?}"),
            )
        })?;
        let tie = self.with(py, |c| c.tie_parts(&m, a, b, kind))?;
        let n = tie.nodes.len();
        let flat = tie
            .nodes
            .iter()
            .flat_map(|&(x, y)| [x as i64, y as i64])
            .collect();
        Ok(to_array2(py, flat, n, 2))
    }
    /// `quantity` of part `a`'s element `element_a` equal to part `b`'s element `element_b`'s
    /// at the reference point (3,) (`point_b`: another point on b): "position", "gradient"
    /// (along `direction` (3,), default each of r_X1, r_X2, r_X3) or "curvature" (the 1-based
    /// `components`, default r_X1X2 and r_X1X3), for the spatial components `axes` (default all
    /// three): continuity between elements of two parts (Eqs. 9-13). Returns the rows added.
    #[pyo3(
        signature = (model, a, element_a, b, element_b, point, quantity = "position", direction = None, components = vec![(1, 2), (1, 3)], axes = None, point_b = None),
        text_signature = "(self, /, model, a, element_a, b, element_b, point, quantity='position', direction=None, components=((1, 2), (1, 3)), axes=None, point_b=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn equate_across(
        &self,
        py: Python<'_>,
        model: &Bound<'_, PyAny>,
        a: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = args::int::element_a)] element_a: i64,
        b: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = args::int::element_b)] element_b: i64,
        point: &Bound<'_, PyAny>,
        quantity: &str,
        direction: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::pairs::components)] components: Vec<(i64, i64)>,
        #[pyo3(from_py_with = args::opt_ints::axes)] axes: Option<Vec<i64>>,
        point_b: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let m = self.own_model(py, model)?;
        let (pa, pb) = two_parts(py, &m, a, b)?;
        let (ea, at, eb, at_b, axes) =
            self.sites(py, element_a, element_b, None, Some(point), point_b, axes)?;
        let quantities = match quantity {
            "position" => vec![Quantity::Position],
            "gradient" => match direction {
                Some(d) => vec![Quantity::Gradient(Vector3::from(vec3(py, d, "direction")?))],
                None => (0..3)
                    .map(|j| Quantity::Gradient(Vector3::ith(j, 1.0)))
                    .collect(),
            },
            "curvature" => curvatures(py, &components)?,
            _ => {
                return Err(input_error(
                    py,
                    format!(
                        "quantity must be \"position\", \"gradient\" or \"curvature\", got \
                         {quantity:?}"
                    ),
                ))
            }
        };
        self.with(py, |c| {
            let mut n = 0;
            for q in quantities {
                n += c.equate_across(&m, q, (pa, ea, at), (pb, eb, at_b), &axes)?;
            }
            Ok(n)
        })
    }
    /// A point joint between parts `a` and `b` (names or indices) of `model` at the reference
    /// point (3,), located in each part: `kind` "spherical" (the positions equal) or "fixed"
    /// (the positions and the three gradients). Returns the rows added.
    #[pyo3(signature = (model, a, b, point, kind = "spherical"))]
    fn join(
        &self,
        py: Python<'_>,
        model: &Bound<'_, PyAny>,
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        point: &Bound<'_, PyAny>,
        kind: &str,
    ) -> PyResult<usize> {
        let m = self.own_model(py, model)?;
        let (a, b) = two_parts(py, &m, a, b)?;
        let x = vec3(py, point, "point")?;
        let joint = match kind {
            "spherical" => PointJoint::Spherical,
            "fixed" => PointJoint::Fixed,
            _ => {
                return Err(input_error(
                    py,
                    format!("kind must be \"spherical\" or \"fixed\", got {kind:?}"),
                ))
            }
        };
        self.with(py, |c| c.join_parts(&m, a, b, x, joint))
    }
    /// Number of constraint rows built so far.
    #[getter]
    fn n_rows(&self) -> usize {
        self.inner.lock().unwrap_or_else(|p| p.into_inner()).len()
    }
    /// Names of the rows built so far (one per row).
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
    /// r_XiXj (`components`: pairs (i, j), 1-based) of element_a equal to element_b's at a
    /// node or a reference point (3,); `axes` selects spatial components (default all three);
    /// `point_b` another point on element_b. Returns the rows added.
    #[pyo3(
        signature = (element_a, element_b, node = None, point = None, components = vec![(1, 2), (1, 3)], axes = None, point_b = None),
        text_signature = "(self, /, element_a, element_b, node=None, point=None, components=((1, 2), (1, 3)), axes=None, point_b=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn curvature_continuity(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = args::int::element_a)] element_a: i64,
        #[pyo3(from_py_with = args::int::element_b)] element_b: i64,
        #[pyo3(from_py_with = args::opt_int::node)] node: Option<i64>,
        point: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::pairs::components)] components: Vec<(i64, i64)>,
        #[pyo3(from_py_with = args::opt_ints::axes)] axes: Option<Vec<i64>>,
        point_b: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let (a, at, b, at_b, axes) =
            self.sites(py, element_a, element_b, node, point, point_b, axes)?;
        let quantities = curvatures(py, &components)?;
        self.with(py, |c| {
            let mut n = 0;
            for q in quantities {
                n += c.equate(q, a, at, b, at_b, &axes)?;
            }
            Ok(n)
        })
    }
    /// Gradients r_Xj (`gradients`: j 1-based, default all three) or the directional gradient
    /// along `direction` (3,) of element_a equal to element_b's at a node or reference point
    /// (3,). Returns the rows added.
    #[pyo3(signature = (element_a, element_b, node = None, point = None, gradients = None, direction = None, axes = None, point_b = None))]
    #[allow(clippy::too_many_arguments)]
    fn gradient_continuity(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = args::int::element_a)] element_a: i64,
        #[pyo3(from_py_with = args::int::element_b)] element_b: i64,
        #[pyo3(from_py_with = args::opt_int::node)] node: Option<i64>,
        point: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::opt_ints::gradients)] gradients: Option<Vec<i64>>,
        direction: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::opt_ints::axes)] axes: Option<Vec<i64>>,
        point_b: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let (a, at, b, at_b, axes) =
            self.sites(py, element_a, element_b, node, point, point_b, axes)?;
        let dirs: Vec<Vector3<f64>> = match (gradients, direction) {
            (Some(g), None) => g
                .into_iter()
                .map(|j| gradient_direction(py, j))
                .collect::<PyResult<_>>()?,
            (None, Some(d)) => vec![Vector3::from(vec3(py, d, "direction")?)],
            (None, None) => (0..3).map(|j| Vector3::ith(j, 1.0)).collect(),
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
    /// Position of element_a equal to element_b's at a node or reference point (3,), `axes`
    /// (default all three). Returns the rows added.
    #[pyo3(signature = (element_a, element_b, node = None, point = None, axes = None, point_b = None))]
    #[allow(clippy::too_many_arguments)]
    fn position_continuity(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = args::int::element_a)] element_a: i64,
        #[pyo3(from_py_with = args::int::element_b)] element_b: i64,
        #[pyo3(from_py_with = args::opt_int::node)] node: Option<i64>,
        point: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::opt_ints::axes)] axes: Option<Vec<i64>>,
        point_b: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let (a, at, b, at_b, axes) =
            self.sites(py, element_a, element_b, node, point, point_b, axes)?;
        self.with(py, |c| c.equate(Quantity::Position, a, at, b, at_b, &axes))
    }
    /// Hold node coordinates at their reference values: position and/or gradients.
    #[pyo3(signature = (node, position = true, gradients = true))]
    fn fix_node(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = args::int::node)] node: i64,
        position: bool,
        gradients: bool,
    ) -> PyResult<()> {
        let node = index(py, node, "node")?;
        let mut slots = Vec::new();
        if position {
            slots.push(0);
        }
        if gradients && self.mesh.dofs_per_node() == 12 {
            slots.extend([1, 2, 3]);
        }
        self.with(py, |c| c.fix_node(node, &slots))
    }
    /// Hold single coordinates at given values (default: their reference values).
    #[pyo3(signature = (dofs, values = None))]
    fn fix_dofs(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = args::ints::dofs)] dofs: Vec<i64>,
        #[pyo3(from_py_with = args::opt_floats::values)] values: Option<Vec<f64>>,
    ) -> PyResult<()> {
        let dofs = indices(py, &dofs, "dofs: DOF")?;
        if let Some(v) = &values {
            all_finite(py, v, &[v.len()], "values")?;
        }
        let v = values.unwrap_or_else(|| reference_values(self.reference(), &dofs));
        self.with(py, |c| c.fix_dofs(&dofs, &v))
    }
    /// Nodes slide on the plane n . r = offset(t) (offset a number or an ancf.TimeFunction).
    #[pyo3(signature = (nodes, normal, offset = None))]
    fn slip_plane(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = args::ints::nodes)] nodes: Vec<i64>,
        normal: &Bound<'_, PyAny>,
        offset: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let nodes = indices(py, &nodes, "nodes: node")?;
        let n = vec3(py, normal, "normal")?;
        let f = match offset {
            None => ancf_core::TimeFunction::Constant(0.0),
            Some(o) => time_function_from(py, o, "offset")?,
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
        #[pyo3(from_py_with = args::int::element)] element: i64,
        #[pyo3(from_py_with = args::int::axis)] axis: i64,
        value: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = args::opt_int::node)] node: Option<i64>,
        point: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let axis = int_in(py, axis, "axis", 0, 2)?;
        let e = index(py, element, "element")?;
        let at = at_from(py, node, point)?;
        let f = time_function_from(py, value, "value")?;
        self.with(py, |c| c.prescribe_position(e, at, axis, f))
    }
    /// Raw rows `C e = d`: C (m, n_dofs) dense or scipy.sparse, d (m,).
    #[allow(non_snake_case)]
    #[pyo3(signature = (C, d))]
    fn linear(&self, py: Python<'_>, C: &Bound<'_, PyAny>, d: &Bound<'_, PyAny>) -> PyResult<()> {
        let n = self.n_full();
        let coo = py
            .import("scipy.sparse")?
            .call_method1("coo_matrix", (C,))
            .map_err(|e| input_error(py, format!("C must be a 2D matrix of numbers ({e})")))?;
        let shape: (usize, usize) = coo.getattr("shape")?.extract()?;
        if shape.1 != n {
            return Err(input_error(
                py,
                format!("C must have {n} columns (the model's DOF), got shape {shape:?}"),
            ));
        }
        // scipy's COO indices lie inside the shape, checked above against the mesh
        let rows: Vec<usize> = coo.getattr("row")?.call_method0("tolist")?.extract()?;
        let cols: Vec<usize> = coo.getattr("col")?.call_method0("tolist")?.extract()?;
        let vals: Vec<f64> = coo
            .getattr("data")?
            .call_method0("tolist")?
            .extract()
            .map_err(|_| input_error(py, "C must hold real numbers".into()))?;
        all_finite(py, &vals, &[vals.len()], "C (nonzero entry)")?;
        let d = vector(py, d, "d", shape.0)?;
        let mut out: Vec<(Vec<(usize, f64)>, f64)> = d.iter().map(|&v| (Vec::new(), v)).collect();
        for ((r, c), v) in rows.into_iter().zip(cols).zip(vals) {
            out[r].0.push((c, v));
        }
        self.with(py, |cs| cs.linear(out))
    }
    /// Curvature continuity on every shared face (see the docs); returns the rows added.
    fn curvature_continuity_on_interfaces(&self, py: Python<'_>) -> PyResult<usize> {
        self.with(py, |c| c.curvature_continuity_on_interfaces())
    }
    /// Eliminate: e = B q + e_p(t) (a `Reduction`).
    fn reduce(&self, py: Python<'_>) -> PyResult<PyReduction> {
        let red = self.snapshot().reduce().py(py)?;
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
    /// Number of full coordinates.
    #[getter]
    fn n_full(&self) -> usize {
        self.inner.n_full
    }
    /// Number of reduced (independent) coordinates q.
    #[getter]
    fn n_reduced(&self) -> usize {
        self.inner.n_reduced
    }
    /// Rank of the constraint matrix (independent rows).
    #[getter]
    fn rank(&self) -> usize {
        self.inner.rank
    }
    /// The dropped (redundant) constraints, by name.
    #[getter]
    fn redundant(&self) -> Vec<String> {
        self.inner.redundant.clone()
    }
    /// Indices of the dropped (redundant) rows.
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
        #[pyo3(from_py_with = args::float::t)] t: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = finite(py, t, "t")?;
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
        #[pyo3(from_py_with = args::float::t)] t: f64,
        #[pyo3(from_py_with = args::int::derivative)] derivative: i64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = finite(py, t, "t")?;
        let derivative = int_in(py, derivative, "derivative", 0, 2)?;
        Ok(to_array1(py, self.inner.e_p(t, derivative)))
    }
    /// max |C e - d(t)|.
    #[pyo3(signature = (e, t = 0.0))]
    fn violation(
        &self,
        py: Python<'_>,
        e: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = args::float::t)] t: f64,
    ) -> PyResult<f64> {
        let t = finite(py, t, "t")?;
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
