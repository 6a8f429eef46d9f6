//! Static equilibrium `Q_int(e) = lambda Q_ext` by Newton's method with load stepping.
//!
//! Supports are linear constraints like any other: fixed coordinates become rows holding the
//! values of the initial state (the reference state unless given), eliminated once
//! (`e = B q + e_p`, [`crate::reduce`]), and Newton solves for the reduced coordinates `q`. The
//! reduced tangent `B^T K B` keeps its pattern, so the symbolic LU is computed once and only the
//! numeric factorization is redone per iteration.
//! Newton itself (load stepping, the convergence test) is [`crate::integrator::statics`].

use crate::constraint::Constraints;
use crate::error::{AncfError, Result};
use crate::integrator::statics::{newton_load_steps, norm};
pub use crate::integrator::statics::{CancelToken, StaticOptions, StaticSolution};
use crate::model::Model;
use crate::reduce::Reduction;
use crate::sparse::SparseLu;
use std::time::Instant;

/// Loads and supports of a static problem.
#[derive(Debug, Clone, Default)]
pub struct StaticProblem {
    /// Coordinates held at their initial values.
    pub fixed_dofs: Vec<usize>,
    /// Forces on nodal positions, `(node, [fx, fy, fz])`.
    pub nodal_forces: Vec<(usize, [f64; 3])>,
    /// Any further generalized force vector (`n_dofs`), e.g. consistent tractions.
    pub forces: Option<Vec<f64>>,
    /// Gravitational acceleration.
    pub gravity: Option<[f64; 3]>,
}

impl Model {
    /// The total external force vector of a problem.
    pub fn external_forces(&self, p: &StaticProblem) -> Result<Vec<f64>> {
        let n = self.n_dofs();
        let mut f = vec![0.0; n];
        for &(node, v) in &p.nodal_forces {
            if node >= self.n_nodes() {
                return Err(AncfError::input(format!(
                    "nodal force on node {node}, but the mesh has {} nodes",
                    self.n_nodes()
                )));
            }
            let d = self.node_coordinates(node)?.start;
            if v.iter().any(|x| !x.is_finite()) {
                return Err(AncfError::input(format!(
                    "nodal force on node {node} is not finite"
                )));
            }
            for i in 0..3 {
                f[d + i] += v[i];
            }
        }
        if let Some(q) = &p.forces {
            self.check_state("forces", q)?;
            for (a, b) in f.iter_mut().zip(q) {
                *a += b;
            }
        }
        if let Some(g) = p.gravity {
            if g.iter().any(|x| !x.is_finite()) {
                return Err(AncfError::input("gravity is not finite"));
            }
            for (a, b) in f.iter_mut().zip(self.gravity_forces(g)) {
                *a += b;
            }
        }
        Ok(f)
    }

    /// The state Newton starts from: `o.initial` (checked) or the reference state.
    fn static_start(&self, o: &StaticOptions) -> Result<Vec<f64>> {
        match &o.initial {
            Some(e0) => {
                self.check_state("initial", e0)?;
                Ok(e0.clone())
            }
            None => Ok(self.reference_state().to_vec()),
        }
    }

    /// Solve the static problem: the `fixed_dofs` become constraint rows holding the values of
    /// the initial state, eliminated like any other linear condition, and the reduced Newton of
    /// [`Model::solve_static_reduced`] solves for the rest (one path for every support).
    pub fn solve_static(&self, p: &StaticProblem, o: &StaticOptions) -> Result<StaticSolution> {
        let t0 = Instant::now();
        let n = self.n_dofs();
        if o.load_steps == 0 {
            return Err(AncfError::input("load_steps must be at least 1"));
        }
        let mut fixed = p.fixed_dofs.clone();
        fixed.sort_unstable();
        fixed.dedup();
        if let Some(&d) = fixed.last().filter(|&&d| d >= n) {
            return Err(AncfError::input(format!(
                "fixed DOF {d} does not exist (the model has {n} DOF)"
            )));
        }
        if fixed.len() == n {
            return Err(AncfError::input(
                "every coordinate is fixed: nothing to solve",
            ));
        }
        let e0 = self.static_start(o)?;
        let mut supports = Constraints::for_model(self, 0);
        supports.fix_dofs(&fixed, &fixed.iter().map(|&d| e0[d]).collect::<Vec<_>>())?;
        let red = supports.reduce()?;
        let free = StaticProblem {
            fixed_dofs: Vec::new(),
            ..p.clone()
        };
        let mut sol = self.solve_static_reduced(&free, &red, o)?;
        sol.wall_time = t0.elapsed().as_secs_f64();
        Ok(sol)
    }

    /// Solve a static problem in the reduced coordinates of linear constraints:
    /// `B^T (Q_int(B q + e_p) - lambda Q_ext) = 0`, with the tangent `B^T K B` (pattern fixed, so
    /// the symbolic LU is done once). Supports are expressed as constraints (the problem's
    /// `fixed_dofs` must be empty).
    pub fn solve_static_reduced(
        &self,
        p: &StaticProblem,
        red: &Reduction,
        o: &StaticOptions,
    ) -> Result<StaticSolution> {
        let t0 = Instant::now();
        if !p.fixed_dofs.is_empty() {
            return Err(AncfError::input(
                "solve_static_reduced: give supports as constraints, not fixed_dofs",
            ));
        }
        if red.n_full != self.n_dofs() {
            return Err(AncfError::input(format!(
                "the reduction is for {} coordinates, the model has {}",
                red.n_full,
                self.n_dofs()
            )));
        }
        if o.load_steps == 0 {
            return Err(AncfError::input("load_steps must be at least 1"));
        }
        if red.n_reduced == 0 {
            return Err(AncfError::input("the constraints leave no free coordinate"));
        }
        let f_ext = self.external_forces(p)?;
        let fq_ext = red.reduce_vector(&f_ext);
        let e0 = self.static_start(o)?;
        let mut q = red.project(&e0);
        let mut e = red.expand(&q, 0.0)?;
        let mut k = self.pattern();
        let mut lu: Option<SparseLu> = None;
        let mut kq = red.reduce_matrix(&k);
        let outcome = newton_load_steps(
            o,
            norm(&fq_ext),
            &mut e,
            &mut |e, lam| {
                let fint = self.internal_forces(e)?;
                let fq = red.reduce_vector(&fint);
                let r = fq.iter().zip(&fq_ext).map(|(a, b)| a - lam * b).collect();
                Ok((r, norm(&fint)))
            },
            &mut |e, r| {
                k.values.fill(0.0);
                self.add_tangent(e, None, 1.0, &mut k)?;
                red.reduce_matrix_into(&k, &mut kq);
                if lu.is_none() {
                    // Cholesky only where the material promises a symmetric tangent (the
                    // general kernel's matrices are not mirrored, so the upper triangle alone
                    // would not be the matrix)
                    lu = Some(if self.has_symmetric_tangent_at_rest() {
                        SparseLu::new_symmetric(&kq)?
                    } else {
                        SparseLu::new(&kq)?
                    });
                }
                let solver = lu.as_mut().expect("set above");
                solver.factorize(&kq)?;
                let mut dq: Vec<f64> = r.iter().map(|x| -x).collect();
                solver.solve_in_place(&mut dq)?;
                for (a, b) in q.iter_mut().zip(&dq) {
                    *a += b;
                }
                *e = red.expand(&q, 0.0)?;
                Ok(norm(&dq))
            },
        )?;
        let sol = StaticSolution {
            e,
            iterations: outcome.iterations,
            iterations_per_step: outcome.per_step,
            residual: outcome.last.0,
            residual_scale: outcome.last.1,
            wall_time: t0.elapsed().as_secs_f64(),
            n_free: red.n_reduced,
        };
        match (outcome.cancelled, &o.cancel) {
            (Some(why), Some(token)) => {
                token.set_partial(sol);
                Err(AncfError::Interrupted(why))
            }
            _ => Ok(sol),
        }
    }
}
