//! numpy <-> Rust conversion with shape checks that name the argument.
//!
//! Checked here: shapes, integer signs and ranges of settings, finiteness of every number and
//! array (so a NaN is named where it enters), names of element kinds; ranges the core knows
//! (a node index past the mesh) are checked by the core, which names the argument.

use ancf_core::ElementKind;
use nalgebra::Matrix3;
use numpy::ndarray::{Array2, Array3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyOverflowError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::error::input_error;

/// An element kind by name ("brick", "ancf_tet", ...); `arg` names the argument.
pub fn kind_from(py: Python<'_>, name: &str, arg: &str) -> PyResult<ElementKind> {
    ElementKind::from_name(name).ok_or_else(|| {
        input_error(
            py,
            format!(
                "{arg}: unknown element kind {name:?}; known: {}",
                ElementKind::known_names()
            ),
        )
    })
}

/// A Python integer used as an index (`what` names it: "element", "clamped node"). Python
/// callers pass signed integers, so a negative one is rejected here; an index past the end is
/// the core's to reject (it knows the sizes and says them).
pub fn index(py: Python<'_>, value: i64, what: &str) -> PyResult<usize> {
    usize::try_from(value).map_err(|_| input_error(py, format!("{what} {value} does not exist")))
}

/// A Python integer count or setting in `lo..=hi` (`name` names it in the error): Python
/// callers pass signed integers, so `usize` parameters would turn a negative one into an
/// `OverflowError` naming nothing.
pub fn int_in(py: Python<'_>, value: i64, name: &str, lo: usize, hi: usize) -> PyResult<usize> {
    match usize::try_from(value) {
        Ok(v) if (lo..=hi).contains(&v) => Ok(v),
        _ if hi == usize::MAX => Err(input_error(
            py,
            match lo {
                0 => format!("{name} must be a non-negative integer, got {value}"),
                1 => format!("{name} must be a positive integer, got {value}"),
                _ => format!("{name} must be at least {lo}, got {value}"),
            },
        )),
        _ => Err(input_error(
            py,
            format!("{name} must be in {lo}..={hi}, got {value}"),
        )),
    }
}

/// An optional [`int_in`].
pub fn opt_int_in(
    py: Python<'_>,
    value: Option<i64>,
    name: &str,
    lo: usize,
    hi: usize,
) -> PyResult<Option<usize>> {
    value.map(|v| int_in(py, v, name, lo, hi)).transpose()
}

/// A finite number (`name` names it): NaN or infinity in a setting is refused at the door
/// rather than surfacing later as a singular matrix or a failed Newton iteration.
pub fn finite(py: Python<'_>, value: f64, name: &str) -> PyResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(input_error(
            py,
            format!("{name} must be a finite number, got {value}"),
        ))
    }
}

/// An optional [`finite`].
pub fn opt_finite(py: Python<'_>, value: Option<f64>, name: &str) -> PyResult<Option<f64>> {
    value.map(|v| finite(py, v, name)).transpose()
}

/// Every entry of `v` finite, else an error naming `name[index]` (`shape`: its array shape, for
/// a multi-index).
pub fn all_finite(py: Python<'_>, v: &[f64], shape: &[usize], name: &str) -> PyResult<()> {
    let Some(flat) = v.iter().position(|x| !x.is_finite()) else {
        return Ok(());
    };
    let mut idx = vec![0usize; shape.len()];
    let mut rest = flat;
    for (d, &n) in shape.iter().enumerate().rev() {
        if n > 0 {
            idx[d] = rest % n;
            rest /= n;
        }
    }
    let at = idx
        .iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    Err(input_error(
        py,
        format!("{name}[{at}] is not finite (got {})", v[flat]),
    ))
}

/// A short `repr` of a Python value for an error message (a huge int is cut, and one past
/// Python's digit limit for `str` still gets a message).
fn shown(obj: &Bound<'_, PyAny>) -> String {
    let text = obj
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| format!("a {} too large to print", type_name(obj)));
    if text.chars().count() > 60 {
        let head: String = text.chars().take(40).collect();
        format!(
            "{head}... ({} digits)",
            text.chars().filter(char::is_ascii_digit).count()
        )
    } else {
        text
    }
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "value".into())
}

/// `obj` extracted as `T`, with pyo3's errors named: an `OverflowError` (past `T`'s range)
/// becomes an `InputError` "`name` must be `range`, got ...", a `TypeError` a `TypeError`
/// "`name` must be `what`, got ... (type)".
fn named_extract<'py, T: FromPyObjectOwned<'py>>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    range: &str,
    what: &str,
) -> PyResult<T> {
    let py = obj.py();
    obj.extract::<T>().map_err(|e| {
        let e: PyErr = e.into();
        if e.is_instance_of::<PyOverflowError>(py) {
            input_error(py, format!("{name} must be {range}, got {}", shown(obj)))
        } else if e.is_instance_of::<PyTypeError>(py) {
            PyTypeError::new_err(format!(
                "{name} must be {what}, got {} ({})",
                shown(obj),
                type_name(obj)
            ))
        } else {
            e
        }
    })
}

/// An integer argument (`name` names it): an int past i64 is an `InputError` naming it (pyo3's
/// own `OverflowError` names nothing), a value of another type a `TypeError` naming it.
pub fn int_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<i64> {
    named_extract(obj, name, "an integer in [-2^63, 2^63)", "an integer")
}

/// A float argument (`name` names it): an int past the float range (1e308) is an `InputError`
/// naming it, a value of another type a `TypeError` naming it. Finiteness is [`finite`]'s.
pub fn float_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    named_extract(obj, name, "a finite number", "a number")
}

/// The items of a sequence argument (a `str` is refused), each converted by `item` with the
/// name `name[i]`.
fn items_arg<T>(
    obj: &Bound<'_, PyAny>,
    name: &str,
    what: &str,
    item: fn(&Bound<'_, PyAny>, &str) -> PyResult<T>,
) -> PyResult<Vec<T>> {
    let refused = || {
        PyTypeError::new_err(format!(
            "{name} must be a sequence of {what}, got {} ({})",
            shown(obj),
            type_name(obj)
        ))
    };
    if obj.is_instance_of::<PyString>() {
        return Err(refused());
    }
    let seq = obj
        .extract::<Vec<Bound<'_, PyAny>>>()
        .map_err(|_| refused())?;
    seq.iter()
        .enumerate()
        .map(|(i, v)| item(v, &format!("{name}[{i}]")))
        .collect()
}

/// A sequence of integers, see [`int_arg`] (an item is named `name[i]`).
pub fn ints_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<i64>> {
    items_arg(obj, name, "integers", int_arg)
}

/// A sequence of numbers, see [`float_arg`] (an item is named `name[i]`).
pub fn floats_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    items_arg(obj, name, "numbers", float_arg)
}

/// A sequence of integer pairs `(i, j)`, see [`int_arg`] (an entry is named `name[k][0]`).
pub fn pairs_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<(i64, i64)>> {
    fn pair(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(i64, i64)> {
        let v = ints_arg(obj, name)?;
        match v[..] {
            [i, j] => Ok((i, j)),
            _ => Err(PyTypeError::new_err(format!(
                "{name} must be a pair of integers, got {}",
                shown(obj)
            ))),
        }
    }
    items_arg(obj, name, "integer pairs", pair)
}

/// Per-argument extractors for `#[pyo3(from_py_with = args::int::node)]`: each names its
/// argument in its errors, which pyo3 cannot do for an `OverflowError` (it names only the
/// arguments of a `TypeError`). `opt_*`: an optional argument (`None` passes).
pub mod args {
    use pyo3::prelude::*;

    macro_rules! extractors {
        ($module:ident, $ty:ty, $convert:path, [$($name:ident),* $(,)?]) => {
            #[allow(non_snake_case, dead_code)]
            pub mod $module {
                use pyo3::prelude::*;
                $(
                    #[doc = concat!("The argument `", stringify!($name), "`.")]
                    pub fn $name(obj: &Bound<'_, PyAny>) -> PyResult<$ty> {
                        $convert(obj, stringify!($name))
                    }
                )*
            }
        };
    }

    fn opt<T>(
        obj: &Bound<'_, PyAny>,
        name: &str,
        convert: fn(&Bound<'_, PyAny>, &str) -> PyResult<T>,
    ) -> PyResult<Option<T>> {
        if obj.is_none() {
            Ok(None)
        } else {
            convert(obj, name).map(Some)
        }
    }

    pub(crate) fn opt_int(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<i64>> {
        opt(obj, name, super::int_arg)
    }

    pub(crate) fn opt_float(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<f64>> {
        opt(obj, name, super::float_arg)
    }

    pub(crate) fn opt_ints(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<Vec<i64>>> {
        opt(obj, name, super::ints_arg)
    }

    pub(crate) fn opt_floats(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<Vec<f64>>> {
        opt(obj, name, super::floats_arg)
    }

    extractors!(
        int,
        i64,
        crate::convert::int_arg,
        [
            axis,
            derivative,
            element,
            element_a,
            element_b,
            n,
            node,
            subdivisions,
            tets_per_cell,
        ]
    );
    extractors!(
        opt_int,
        Option<i64>,
        super::opt_int,
        [
            load_steps,
            max_iterations,
            node,
            output_every,
            quadrature,
            states_every,
        ]
    );
    extractors!(
        float,
        f64,
        crate::convert::float_arg,
        [
            amplitude,
            bulk_modulus,
            bulk_viscosity,
            damping,
            density,
            dt,
            hourglass_modulus,
            offset,
            omega,
            phase,
            poisson_ratio,
            t,
            t_end,
            value,
            viscosity,
            young_modulus,
        ]
    );
    extractors!(
        opt_float,
        Option<f64>,
        super::opt_float,
        [
            dt,
            height,
            hourglass_amplitude,
            hourglass_modulus,
            pressure_stabilization,
            rho_inf,
            t_end,
            tolerance,
        ]
    );
    extractors!(
        ints,
        Vec<i64>,
        crate::convert::ints_arg,
        [clamped_nodes, dofs, nodes]
    );
    extractors!(
        opt_ints,
        Option<Vec<i64>>,
        super::opt_ints,
        [axes, fixed_dofs, gradients]
    );
    extractors!(
        floats,
        Vec<f64>,
        crate::convert::floats_arg,
        [coefficients, t, v]
    );
    extractors!(opt_floats, Option<Vec<f64>>, super::opt_floats, [values]);
    extractors!(
        pairs,
        Vec<(i64, i64)>,
        crate::convert::pairs_arg,
        [components]
    );
}

/// A list of indices, see [`index`].
pub fn indices(py: Python<'_>, values: &[i64], what: &str) -> PyResult<Vec<usize>> {
    values.iter().map(|&v| index(py, v, what)).collect()
}

/// A (3, 3) matrix (row-major from numpy).
pub fn matrix3(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Matrix3<f64>> {
    let (v, shape) = f64_array(py, obj, name)?;
    if shape != [3, 3] {
        return Err(input_error(
            py,
            format!("{name} must have shape (3, 3), got {shape:?}"),
        ));
    }
    Ok(Matrix3::from_row_slice(&v))
}

/// A (3, 3) matrix as a numpy array.
pub fn from_matrix3<'py>(py: Python<'py>, m: &Matrix3<f64>) -> Bound<'py, PyArray2<f64>> {
    let v = (0..3)
        .flat_map(|i| (0..3).map(move |j| m[(i, j)]))
        .collect();
    to_array2(py, v, 3, 3)
}

/// Any array-like as a contiguous f64 array: (values, shape).
pub fn f64_array(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<(Vec<f64>, Vec<usize>)> {
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("ascontiguousarray", (obj, "float64"))
        .map_err(|e| input_error(py, format!("{name} must be an array of numbers ({e})")))?;
    let arr = arr
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| input_error(py, format!("{name} must be a float array")))?;
    let ro = arr.readonly();
    let shape = ro.shape().to_vec();
    let v = ro
        .as_slice()
        .map_err(|e| input_error(py, format!("{name}: {e}")))?
        .to_vec();
    all_finite(py, &v, &shape, name)?;
    Ok((v, shape))
}

/// A vector of exactly `n` values (any 1D array-like).
pub fn vector(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    let (v, shape) = f64_array(py, obj, name)?;
    if shape.len() != 1 || shape[0] != n {
        return Err(input_error(
            py,
            format!("{name} must have shape ({n},), got {shape:?}"),
        ));
    }
    Ok(v)
}

/// A 3-vector.
pub fn vec3(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 3]> {
    let v = vector(py, obj, name, 3)?;
    Ok([v[0], v[1], v[2]])
}

/// An (n, 3) array of points.
pub fn points(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[f64; 3]>> {
    let (v, shape) = f64_array(py, obj, name)?;
    if shape.len() != 2 || shape[1] != 3 {
        return Err(input_error(
            py,
            format!("{name} must have shape (n, 3), got {shape:?}"),
        ));
    }
    Ok(v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// An (n, k) array of non-negative integers.
pub fn index_rows(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Vec<usize>>> {
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (obj,)).map_err(|e| {
        input_error(
            py,
            format!("{name} must be a 2D integer array (rows of equal length): {e}"),
        )
    })?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    if shape.len() != 2 {
        return Err(input_error(
            py,
            format!("{name} must be a 2D integer array, got shape {shape:?}"),
        ));
    }
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    if kind != "i" && kind != "u" {
        return Err(input_error(
            py,
            format!("{name} must hold integers, got dtype kind '{kind}'"),
        ));
    }
    let rows: Vec<Vec<i64>> = arr.call_method0("tolist")?.extract().map_err(|_| {
        input_error(
            py,
            format!("{name} must hold integers in [-2^63, 2^63) (dtype {kind})"),
        )
    })?;
    rows.into_iter()
        .enumerate()
        .map(|(e, r)| {
            r.into_iter()
                .map(|v| {
                    usize::try_from(v).map_err(|_| {
                        input_error(py, format!("{name}: row {e} has a negative index {v}"))
                    })
                })
                .collect()
        })
        .collect()
}

pub fn to_array1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// `v` (row-major) as a (rows, cols) array of floats or indices.
pub fn to_array2<'py, T: numpy::Element>(
    py: Python<'py>,
    v: Vec<T>,
    rows: usize,
    cols: usize,
) -> Bound<'py, PyArray2<T>> {
    Array2::from_shape_vec((rows, cols), v)
        .expect("shape matches")
        .into_pyarray(py)
}

pub fn to_array3<'py>(
    py: Python<'py>,
    v: Vec<f64>,
    shape: (usize, usize, usize),
) -> Bound<'py, PyArray3<f64>> {
    Array3::from_shape_vec(shape, v)
        .expect("shape matches")
        .into_pyarray(py)
}
