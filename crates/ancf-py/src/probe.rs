//! `Model.probe`: a scene probe of any kind (`[[probe]]`'s `kind`) located in one part of a
//! model and read on states, the core's `Probe::locate_in_part` / `evaluate_in_model` (what a
//! scene of several parts records), so a Python model of parts reads the same values as the
//! scene run.

use ancf_core::material::MaterialKind;
use ancf_core::probe::Probe;
use ancf_core::scene::spec::{ProbeKind, ProbeSpec};
use ancf_core::{AncfError, Model};
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::convert::{f64_array, to_array2, vec3};
use crate::error::{input_error, IntoPy};
use crate::part::part_index;

/// The arguments of a probe besides the states.
pub(crate) struct ProbeArgs<'a, 'py> {
    pub kind: &'a str,
    pub point: Option<&'a Bound<'py, PyAny>>,
    pub part: Option<&'a Bound<'py, PyAny>>,
    pub elements: Option<(i64, i64)>,
    pub direction: Option<&'a Bound<'py, PyAny>>,
}

/// The probe's values at every state: `(k, n_values)` for `k` states (rows of `e`, laid out as
/// the model's coordinates); `velocity` the same shape (read by the velocity and mass-centre
/// kinds; without it the mass centre's velocity is NaN).
pub(crate) fn probe<'py>(
    py: Python<'py>,
    model: &Model,
    e: &Bound<'py, PyAny>,
    velocity: Option<&Bound<'py, PyAny>>,
    a: ProbeArgs<'_, 'py>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let kind: ProbeKind =
        serde_json::from_value(serde_json::Value::from(a.kind)).map_err(|_| {
            input_error(
                py,
                format!(
                "kind must be one of \"position\", \"velocity\", \"strain\", \"gradient_jump\", \
                 \"mass_centre\", \"pressure\", got {:?}",
                a.kind
            ),
            )
        })?;
    if kind == ProbeKind::Body {
        return Err(input_error(
            py,
            "kind: a \"body\" probe reads a rigid body, which a Model has not (run an \
             ancf.Scene with [[body]] for it)"
                .into(),
        ));
    }
    let point = a.point.map(|p| vec3(py, p, "point")).transpose()?;
    let direction = a.direction.map(|d| vec3(py, d, "direction")).transpose()?;
    let elements = match a.elements {
        None => None,
        Some((x, y)) => match (usize::try_from(x), usize::try_from(y)) {
            (Ok(x), Ok(y)) => Some([x, y]),
            _ => {
                return Err(input_error(
                    py,
                    format!("elements must be two element indices >= 0, got ({x}, {y})"),
                ))
            }
        },
    };
    let part = match (a.part, point) {
        (Some(p), _) => part_index(py, model, p, "part")?,
        (None, Some(x)) if model.n_parts() > 1 => (0..model.n_parts())
            .find(|&q| model.part(q).mesh().locate(x).is_ok())
            .ok_or_else(|| input_error(py, format!("point: {x:?} lies in no part")))?,
        _ => 0,
    };
    let spec = ProbeSpec {
        name: "Model.probe".into(),
        kind,
        point,
        elements,
        direction,
        body: None,
        part: None,
    };
    let law = model.part(part).material();
    let bulk = (law.kind() == MaterialKind::NewtonianFluid)
        .then(|| law.bulk_modulus())
        .flatten();
    // the core names the scene's probe (`probe[0] (name).point: ...`): here the arguments
    let located = Probe::locate_in_part(0, &spec, model, part, &[], bulk)
        .map_err(|e| match e {
            AncfError::Scene(m) => {
                let m = m.replacen("probe[0] (Model.probe).", "", 1);
                AncfError::Input(m.replacen("probe[0] (Model.probe): ", "", 1))
            }
            other => other,
        })
        .py(py)?;
    let n = model.n_dofs();
    let rows = |obj: &Bound<'py, PyAny>, name: &str| -> PyResult<(Vec<f64>, usize, bool)> {
        let (v, shape) = f64_array(py, obj, name)?;
        match shape[..] {
            [m] if m == n => Ok((v, 1, false)),
            [k, m] if m == n => Ok((v, k, true)),
            _ => Err(input_error(
                py,
                format!("{name} must have shape ({n},) or (k, {n}), got {shape:?}"),
            )),
        }
    };
    let (ev, k, _) = rows(e, "e")?;
    let vv = match velocity {
        Some(v) => {
            let (vv, kv, _) = rows(v, "velocity")?;
            if kv != k {
                return Err(input_error(
                    py,
                    format!("velocity must have as many rows as e ({k}), got {kv}"),
                ));
            }
            Some(vv)
        }
        None if kind == ProbeKind::Velocity => {
            return Err(input_error(
                py,
                "velocity: required for a \"velocity\" probe".into(),
            ))
        }
        None => None,
    };
    let width = located.n_values();
    let mut out = Vec::with_capacity(k * width);
    let nan = vec![f64::NAN; n];
    for r in 0..k {
        let er = &ev[r * n..(r + 1) * n];
        let vr = vv.as_ref().map_or(&nan[..], |v| &v[r * n..(r + 1) * n]);
        located
            .evaluate_in_model(model, part, er, vr, &mut out)
            .py(py)?;
    }
    Ok(to_array2(py, out, k, width))
}
