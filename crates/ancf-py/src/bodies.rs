//! The rigid bodies and joints of `Model.simulate(bodies=..., joints=...)` (issue 20 point 3):
//! the core's `MultibodySystem` with the scene's joints of a body to a part (`spherical_in_part`)
//! or to the ground (`spherical_bodies`, `revolute_ground`, `fix_body`), as a scene's
//! `[[body]]` / `[[joint]]` build them (`scene/build.rs`). `ancf.Body` (python/ancf) checks the
//! shapes; here the indices and kinds, naming `bodies[i]` / `joints[k]`.

use ancf_core::constraint::ConstraintRow;
use ancf_core::multibody::{MultibodySystem, RigidBody};
use ancf_core::Model;
use nalgebra::{Matrix3, Vector3};
use pyo3::prelude::*;

use crate::error::{input_error, named, IntoPy};

/// A body as `ancf.Body` hands it over: mass, inertia about its centre of mass (row-major
/// 3x3, body axes), position of the centre, orientation (row-major 3x3, its columns the body
/// axes in world coordinates).
pub(crate) type BodyArg = (f64, [f64; 9], [f64; 3], [f64; 9]);

/// A joint: kind ("spherical", "revolute" or "fixed"), body index, part index (a spherical
/// joint to that part's material point; None: to the ground), world point, axis (revolute).
pub(crate) type JointArg = (String, i64, Option<i64>, Option<[f64; 3]>, Option<[f64; 3]>);

/// `i` as an index below `n`.
fn below(i: i64, n: usize) -> Option<usize> {
    usize::try_from(i).ok().filter(|&k| k < n)
}

fn m3(v: &[f64; 9]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| v[3 * i + j])
}

/// The system of `model` and `bodies` with the `joints`, and the joints' linear rows (full
/// coordinates: the model's, then 12 per body).
pub(crate) fn system<'m>(
    py: Python<'_>,
    model: &'m Model,
    bodies: &[BodyArg],
    joints: &[JointArg],
) -> PyResult<(MultibodySystem<'m>, Vec<ConstraintRow>)> {
    let rigid: Vec<RigidBody> = bodies
        .iter()
        .map(|(mass, inertia, position, orientation)| RigidBody {
            mass: *mass,
            com: [0.0; 3],
            inertia: m3(inertia),
            position: *position,
            orientation: m3(orientation),
        })
        .collect();
    let mut sys = MultibodySystem::new(model, rigid)
        .map_err(|e| named("bodies", e))
        .py(py)?;
    let mut rows = Vec::new();
    for (k, (kind, body, part, point, axis)) in joints.iter().enumerate() {
        let what = format!("joints[{k}]");
        let b = below(*body, bodies.len()).ok_or_else(|| {
            let n = bodies.len();
            input_error(
                py,
                format!("{what}.body: body {body} does not exist ({n} bodies)"),
            )
        })?;
        let (position, orientation) = (Vector3::from(bodies[b].2), m3(&bodies[b].3));
        let local = |x: [f64; 3]| -> [f64; 3] {
            (orientation.transpose() * (Vector3::from(x) - position)).into()
        };
        let need_point = || {
            point.ok_or_else(|| {
                input_error(py, format!("{what}.point: required for a {kind:?} joint"))
            })
        };
        let ctx = |e| named(&what, e);
        let new = match (kind.as_str(), part) {
            ("spherical", Some(p)) => {
                let p = below(*p, model.n_parts()).ok_or_else(|| {
                    let n = model.n_parts();
                    input_error(
                        py,
                        format!("{what}.part: part {p} does not exist ({n} parts)"),
                    )
                })?;
                let x = need_point()?;
                let (el, _) = model
                    .part(p)
                    .mesh()
                    .locate(x)
                    .map_err(|e| named(&format!("{what}.point"), e))
                    .py(py)?;
                sys.spherical_in_part(b, local(x), p, el, x)
            }
            ("spherical", None) => {
                let x = need_point()?;
                sys.spherical_bodies(b, local(x), None, x)
            }
            ("revolute", None) => {
                let x = need_point()?;
                let ax = axis.ok_or_else(|| {
                    input_error(py, format!("{what}.axis: required for a revolute joint"))
                })?;
                let ab: [f64; 3] = (orientation.transpose() * Vector3::from(ax)).into();
                sys.revolute_ground(b, local(x), ab, x, ax)
            }
            ("fixed", None) => sys.fix_body(b),
            ("revolute" | "fixed", Some(_)) => {
                return Err(input_error(
                    py,
                    format!(
                        "{what}.part: a {kind:?} joint holds a body to the ground; join a body \
                         to a part with a \"spherical\" joint"
                    ),
                ))
            }
            _ => {
                return Err(input_error(
                    py,
                    format!(
                        "{what}.kind must be \"spherical\", \"revolute\" or \"fixed\", got {kind:?}"
                    ),
                ))
            }
        };
        rows.extend(new.map_err(ctx).py(py)?);
    }
    Ok((sys, rows))
}
