//! The reactions of the flexible system's eliminated constraints (the container walls' forces).

use super::{net_forces, Loads};
use crate::dynamics::DynamicOptions;
use crate::error::Result;
use crate::model::Model;
use crate::reduce::Reduction;
use crate::sparse::{SparseLu, SymmetricProduct};
/// The reactions of the flexible system's eliminated constraints at a recorded state: the
/// residual `R = M e'' + Q_int(e, e') - Q_ext(t)` of the unconstrained equations, whose entries
/// at the constrained coordinates are the constraint forces (the container walls' forces,
/// [`crate::scene::walls`]). It holds a [`Loads`] built from the run's definition as the
/// system builds its own (the residual and the reactions subtract `Q_ext(t)` through the one
/// [`net_forces`]) and, for a run of the mesh alone, the factorized `M_q` from which `e''`
/// follows the reduced equations of motion at the state:
/// `M_q q'' = -B^T (Q_int - Q_ext + M e_p'')`, `e'' = B q'' + e_p''`.
pub(crate) struct Reactions<'a> {
    model: &'a Model,
    red: &'a Reduction,
    loads: Loads<'a>,
    rate: bool,
    /// The mesh's mass matrix without its stored zeros.
    mass: SymmetricProduct,
    /// The factorized `M_q` (None: a run with bodies, whose equations hold multipliers the
    /// reactions do not see, or no free coordinate).
    mq: Option<SparseLu>,
}

impl<'a> Reactions<'a> {
    /// The reactions of `model` reduced by `red` (on the mesh's coordinates and, with bodies,
    /// the appended ones) under the loads of `o`; `equations`: `e''` from the reduced equations
    /// of motion (the mesh alone), else the caller supplies `M e''`.
    pub(crate) fn new(
        model: &'a Model,
        red: &'a Reduction,
        o: &'a DynamicOptions,
        equations: bool,
    ) -> Result<Self> {
        let mq = match equations && red.n_reduced > 0 {
            true => {
                // without the stored zeros of the tangent's pattern: the mass couples like
                // components only, so where the reduction keeps components apart (walls,
                // clamps) M_q falls into three blocks, and the ordering sees them: a third of
                // the factor of the coupled pattern (6^3 slosh: 0.7 M instead of 2.1 M values)
                let m = red.reduce_matrix(model.mass_matrix()).compact();
                let mut mq = SparseLu::new_symmetric(&m)?;
                mq.factorize(&m)?;
                Some(mq)
            }
            false => None,
        };
        Ok(Self {
            model,
            red,
            loads: Loads::new(model, o)?,
            rate: model.is_rate_dependent(),
            mass: SymmetricProduct::new(model.mass_matrix().compact()),
            mq,
        })
    }
    /// Whether `M e''` comes from the reduced equations of motion ([`Reactions::inertia`]).
    pub(crate) fn has_equations(&self) -> bool {
        self.mq.is_some()
    }
    /// The mesh's mass matrix (for `M e'` and a difference of it).
    pub(crate) fn mass(&self) -> &SymmetricProduct {
        &self.mass
    }
    /// `Q_int(e, e') - Q_ext(t)` on the mesh's coordinates at the full state (e, e').
    pub(crate) fn net_forces(&self, t: f64, e: &[f64], ev: &[f64]) -> Result<Vec<f64>> {
        net_forces(self.model, &self.loads, self.rate, e, ev, t)
    }
    /// `M e''` on the mesh's coordinates from the reduced equations of motion at t with the
    /// net forces `q_net` of [`Reactions::net_forces`] (None without them: a run with bodies).
    pub(crate) fn inertia(&self, t: f64, q_net: &[f64]) -> Result<Option<Vec<f64>>> {
        let Some(mq) = &self.mq else {
            return Ok(None);
        };
        let n = q_net.len();
        let ep2 = self.red.e_p(t, 2);
        let mut rhs = q_net.to_vec();
        if self.red.is_rheonomic() {
            for (r, m) in rhs.iter_mut().zip(self.mass.mul(&ep2[..n])) {
                *r += m;
            }
        }
        let mut qa: Vec<f64> = self.red.reduce_vector(&rhs).iter().map(|x| -x).collect();
        mq.solve_in_place(&mut qa)?;
        let mut acc = self.red.b.mul_vec(&qa);
        for (a, p) in acc.iter_mut().zip(&ep2) {
            *a += p;
        }
        Ok(Some(self.mass.mul(&acc[..n])))
    }
}
