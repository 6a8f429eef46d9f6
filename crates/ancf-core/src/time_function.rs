//! Scalar functions of time and rigid motions: right-hand sides `d(t)` of rheonomic constraints,
//! drives `phi(t)`, load scales, container motions; the rotation of prescribed joint points and
//! the rigid velocity field of a mesh (consistent initial velocities).

use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use nalgebra::Vector3;

/// A scalar function of time for right-hand sides `d(t)`.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeFunction {
    /// A constant value.
    Constant(f64),
    /// `offset + amplitude sin(omega t + phase)`
    Harmonic {
        /// Mean value.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Angular frequency (rad/s).
        omega: f64,
        /// Phase (rad).
        phase: f64,
    },
    /// `sum_k c_k t^k`
    Polynomial(Vec<f64>),
    /// Piecewise linear through (t_k, v_k), constant outside.
    Table {
        /// Times, strictly increasing.
        t: Vec<f64>,
        /// Values at those times.
        v: Vec<f64>,
    },
}

impl TimeFunction {
    /// Value and first and second time derivatives at t.
    pub fn eval(&self, t: f64) -> [f64; 3] {
        match self {
            TimeFunction::Constant(c) => [*c, 0.0, 0.0],
            TimeFunction::Harmonic {
                offset,
                amplitude,
                omega,
                phase,
            } => {
                let a = omega * t + phase;
                [
                    offset + amplitude * a.sin(),
                    amplitude * omega * a.cos(),
                    -amplitude * omega * omega * a.sin(),
                ]
            }
            TimeFunction::Polynomial(c) => {
                let mut out = [0.0; 3];
                for (k, ck) in c.iter().enumerate() {
                    let k = k as i32;
                    out[0] += ck * t.powi(k);
                    if k >= 1 {
                        out[1] += ck * k as f64 * t.powi(k - 1);
                    }
                    if k >= 2 {
                        out[2] += ck * (k * (k - 1)) as f64 * t.powi(k - 2);
                    }
                }
                out
            }
            TimeFunction::Table { t: ts, v } => {
                if t <= ts[0] {
                    return [v[0], 0.0, 0.0];
                }
                for w in 0..ts.len() - 1 {
                    if t <= ts[w + 1] {
                        let s = (v[w + 1] - v[w]) / (ts[w + 1] - ts[w]);
                        return [v[w] + s * (t - ts[w]), s, 0.0];
                    }
                }
                [*v.last().expect("non-empty"), 0.0, 0.0]
            }
        }
    }

    /// Check the parameters (a table needs increasing times and equal lengths).
    pub fn validate(&self) -> Result<()> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let ok = match self {
            TimeFunction::Constant(c) => c.is_finite(),
            TimeFunction::Harmonic {
                offset,
                amplitude,
                omega,
                phase,
            } => finite(&[*offset, *amplitude, *omega, *phase]),
            TimeFunction::Polynomial(c) => finite(c),
            TimeFunction::Table { t, v } => {
                !t.is_empty()
                    && t.len() == v.len()
                    && finite(t)
                    && finite(v)
                    && t.windows(2).all(|w| w[1] > w[0])
            }
        };
        if ok {
            return Ok(());
        }
        Err(AncfError::input(match self {
            TimeFunction::Table { t, v } if t.len() != v.len() || t.is_empty() => format!(
                "time function table: t and v need the same non-zero length, got {} and {}",
                t.len(),
                v.len()
            ),
            TimeFunction::Table { t, v } if finite(t) && finite(v) => {
                format!("time function table: the times must increase strictly, got t = {t:?}")
            }
            _ => "time function: every parameter must be finite".to_string(),
        }))
    }
}

/// A rotation about the axis through `point` along `axis` at the constant `rate` (rad/s),
/// starting from the reference configuration at t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    /// Direction of the axis (normalized by [`Rotation::unit_axis`]; must not be zero).
    pub axis: [f64; 3],
    /// A point on the axis (reference coordinates, m).
    pub point: [f64; 3],
    /// Angular rate (rad/s), positive counter-clockwise about `axis`.
    pub rate: f64,
}

impl Rotation {
    /// The unit axis; an error for a zero axis or a non-finite rate.
    pub fn unit_axis(&self) -> Result<Vector3<f64>> {
        let a = Vector3::from(self.axis);
        if !(a.norm() > 0.0) || !self.rate.is_finite() {
            return Err(AncfError::input(format!(
                "rotation axis {:?} must be non-zero and the rate finite",
                self.axis
            )));
        }
        Ok(a.normalize())
    }

    /// The velocity of the rigid rotation of the mesh's reference state: `w x (r - c)` for the
    /// positions, `w x r_X` for the gradients (a consistent initial velocity for bodies driven by
    /// it).
    pub fn rigid_velocity(&self, mesh: &Mesh) -> Result<Vec<f64>> {
        let w = self.unit_axis()? * self.rate;
        Ok(rigid_motion_velocity(mesh, [0.0; 3], self.point, w.into()))
    }
}

/// The velocity field of a rigid motion of the mesh's reference state, with velocity `v_c` of
/// the point `c` and angular velocity `omega`: `v_c + omega x (r - c)` for the positions,
/// `omega x r_X` for the gradients.
pub fn rigid_motion_velocity(mesh: &Mesh, v_c: [f64; 3], c: [f64; 3], omega: [f64; 3]) -> Vec<f64> {
    let (w, c, vc) = (Vector3::from(omega), Vector3::from(c), Vector3::from(v_c));
    let eo = mesh.reference_state();
    let dpn = mesh.dofs_per_node();
    let mut v = vec![0.0; mesh.n_dofs()];
    for n in 0..mesh.n_nodes() {
        let b = n * dpn;
        for s in 0..dpn / 3 {
            let x = Vector3::new(eo[b + 3 * s], eo[b + 3 * s + 1], eo[b + 3 * s + 2]);
            let vel = if s == 0 {
                vc + w.cross(&(x - c))
            } else {
                w.cross(&x)
            };
            v[b + 3 * s..b + 3 * s + 3].copy_from_slice(vel.as_slice());
        }
    }
    v
}
