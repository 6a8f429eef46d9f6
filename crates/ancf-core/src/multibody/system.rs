//! Rigid bodies, the flexible model and their joints as one [`SecondOrderSystem`]: the
//! augmented equations of motion (Eq. 17), integrated by [`crate::integrator`].
//!
//! Unknowns q (the reduced coordinates of the mesh and the bodies after the linear joints were
//! eliminated, `e = B q + e_p(t)`) and the multipliers lambda of the nonlinear constraints
//! (rigidity of each free body, axis conditions of revolute joints between bodies, drivers):
//! ```text
//! M_q q'' + B^T (Q_int + M e_p'' - Q_ext + Phi_e^T lambda) = 0,     Phi(e, t) = 0
//! ```
//! Iteration matrix `[[M_q + c_K (K_q + B^T H_lambda B), G^T], [G, 0]]`, `G = Phi_e B`,
//! `H_lambda` the Hessian of `lambda . Phi` (the bilinear rows' constant pairs). The velocity
//! terms of `Phi''` are `2 sum c_p x'_i . x'_j` for the bilinear rows and
//! `2 (Phi_e)_t e' + Phi_tt` for the drivers.
//!
//! The flexible half (reduction, `M e_p''`, loads, energetics, tangent, the symmetric part of a
//! fluid's iteration matrix) is the [`FlexibleSystem`] on the full coordinates, the bodies
//! appended to the mesh (their mass and gravity); this system adds only the joint rows.

use super::{append_blocks, MultibodySystem};
use crate::dynamics::{
    run_system, Appended, DynamicOptions, DynamicSummary, FlexibleSystem, Observer, RunStart,
    RunnableSystem, Scheme,
};
use crate::error::{AncfError, Result};
use crate::integrator::{
    self, IterationCoefficients, MatrixStructure, SecondOrderSystem, StateReport,
};
use crate::reduce::Reduction;
use crate::sparse::CscMatrix;

/// A run of a [`MultibodySystem`]: the flexible system on its full coordinates and the joint
/// rows.
pub struct AugmentedSystem<'s, 'm> {
    sys: &'s MultibodySystem<'m>,
    flex: FlexibleSystem<'s>,
    red: &'s Reduction,
    /// B by rows: for each full coordinate, its (reduced coordinate, value) entries.
    b_rows: Vec<Vec<(usize, f64)>>,
    /// The bilinear constraints (constant: built once).
    bilinear: Vec<super::Bilinear>,
    n_constraints: usize,
    /// The full initial state (the multipliers' groups are taken there).
    e0: Vec<f64>,
    matrix: CscMatrix,
    /// The LU of `[[M_q, G^T], [G, 0]]` for [`AugmentedSystem::multipliers`] (pattern analysed
    /// once).
    lu: Option<crate::sparse::SparseLu>,
}

impl<'s, 'm> AugmentedSystem<'s, 'm> {
    /// The system of `sys` reduced by `red` (on `sys.n_full()` coordinates), with the loads of
    /// `o`; `e0` is the full initial state.
    pub fn new(
        sys: &'s MultibodySystem<'m>,
        red: &'s Reduction,
        e0: &[f64],
        o: &'s DynamicOptions,
    ) -> Result<Self> {
        let n = sys.n_full();
        if red.n_full != n || e0.len() != n {
            return Err(AncfError::input(format!(
                "the reduction and the states must have the system's {n} coordinates"
            )));
        }
        let mut g_body = vec![0.0; n];
        if let Some(g) = o.gravity {
            for (b, body) in sys.bodies.iter().enumerate() {
                let off = sys.body_offset(b);
                for i in 0..3 {
                    g_body[off + i] = body.mass * g[i];
                    for k in 0..3 {
                        g_body[off + 3 + 3 * k + i] = body.mass * body.com[k] * g[i];
                    }
                }
            }
        }
        let appended = Appended {
            // the mass on the stiffness's pattern (the mesh-body coupling entries as zeros):
            // the iteration matrix adds the two reduced matrices value by value
            mass: sys.mass()?.with_entries(&sys.coupling_entries()),
            stiffness: append_blocks(&sys.model.pattern(), &sys.body_blocks())
                .with_entries(&sys.coupling_entries()),
            forces: g_body,
        };
        let flex = FlexibleSystem::with_appended(sys.model, red, e0, o, Some(appended))?;
        let bilinear = sys.bilinear();
        let mut b_rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        for k in 0..red.n_reduced {
            for p in red.b.col_ptr[k]..red.b.col_ptr[k + 1] {
                b_rows[red.b.row_idx[p]].push((k, red.b.values[p]));
            }
        }
        Ok(Self {
            sys,
            flex,
            red,
            b_rows,
            n_constraints: bilinear.len() + sys.drivers.len(),
            bilinear,
            e0: e0.to_vec(),
            matrix: CscMatrix {
                nrows: 0,
                ncols: 0,
                col_ptr: vec![0],
                row_idx: Vec::new(),
                values: Vec::new(),
            },
            lu: None,
        })
    }

    /// The multipliers the equations of motion give at the full state `(e, e')` at time t (the
    /// consistent accelerations' solve `[[M_q, G^T], [G, 0]] [q''; lambda] = [-B^T (Q_int -
    /// Q_ext + M e_p''); -gamma]`), in the order of the system's nonlinear rows: the
    /// generalized-alpha state's accelerations satisfy these equations at every accepted step,
    /// so they are its multipliers up to the Newton tolerance. The carried walls' forces are
    /// read from them ([`MultibodySystem::carried_wall_forces`]).
    pub fn multipliers(&mut self, e: &[f64], ev: &[f64], t: f64) -> Result<Vec<f64>> {
        let (q, v) = (self.red.project(e), self.red.project(ev));
        let (n, m) = (self.n(), self.n_constraints());
        let r = self.residual(&q, &v, &vec![0.0; n], &vec![0.0; m], t)?;
        let mut rhs: Vec<f64> = r[..n].iter().map(|x| -x).collect();
        let gamma = self.constraint_acceleration_terms(&q, &v, t)?;
        rhs.extend(gamma.iter().map(|g| -g));
        let a = self.constrained_mass(&q, t)?.clone();
        if self.lu.is_none() {
            self.lu = Some(crate::sparse::SparseLu::new(&a)?);
        }
        let lu = self.lu.as_mut().expect("set above");
        lu.factorize(&a)?;
        lu.solve_in_place(&mut rhs)?;
        Ok(rhs.split_off(n))
    }

    /// The multibody system this runs.
    pub fn system(&self) -> &MultibodySystem<'m> {
        self.sys
    }

    /// G = Phi_e B as sparse rows over the reduced coordinates (sorted, every structural entry
    /// kept, so the pattern does not depend on the values).
    fn g_of(&self, rows: &[Vec<(usize, f64)>]) -> Vec<Vec<(usize, f64)>> {
        rows.iter()
            .map(|r| {
                let mut acc = std::collections::BTreeMap::new();
                for &(c, v) in r {
                    for &(k, bv) in &self.b_rows[c] {
                        *acc.entry(k).or_insert(0.0) += v * bv;
                    }
                }
                acc.into_iter().collect()
            })
            .collect()
    }
}

/// `k += H_lambda`, the lambda-Hessian of the bilinear rows on the body coordinates of the
/// full stiffness `k` (its body blocks, see `MultibodySystem::body_blocks`).
fn add_constraint_hessian(k: &mut CscMatrix, bilinear: &[super::Bilinear], lambda: &[f64]) {
    for (row, l) in bilinear.iter().zip(lambda) {
        for &(i, j, c) in &row.pairs {
            for d in 0..3 {
                // d2(c x_i . x_j)/dx_i dx_j: entry (i, j) and its transpose (j, i)
                for (r, col) in [(i + d, j + d), (j + d, i + d)] {
                    let p = k.position(r, col).expect("joined bodies have a block");
                    k.values[p] += l * c;
                }
            }
        }
    }
}

/// `[[S, G^T], [G, 0]]` in CSC directly: S's rows are < nq, the G^T rows nq + i come after them
/// in increasing i, and the columns nq + i hold G's row i (sorted) and the diagonal (kept in
/// the pattern), so no sort is needed.
fn augmented(s: &CscMatrix, g: &[Vec<(usize, f64)>]) -> CscMatrix {
    let (nq, nc) = (s.nrows, g.len());
    let mut gt: Vec<Vec<(usize, f64)>> = vec![Vec::new(); nq];
    for (i, r) in g.iter().enumerate() {
        for &(k, v) in r {
            gt[k].push((nq + i, v));
        }
    }
    let nnz = s.nnz() + 2 * g.iter().map(|r| r.len()).sum::<usize>() + nc;
    let mut out = CscMatrix {
        nrows: nq + nc,
        ncols: nq + nc,
        col_ptr: Vec::with_capacity(nq + nc + 1),
        row_idx: Vec::with_capacity(nnz),
        values: Vec::with_capacity(nnz),
    };
    out.col_ptr.push(0);
    for c in 0..nq {
        out.row_idx
            .extend_from_slice(&s.row_idx[s.col_ptr[c]..s.col_ptr[c + 1]]);
        out.values
            .extend_from_slice(&s.values[s.col_ptr[c]..s.col_ptr[c + 1]]);
        for &(r, v) in &gt[c] {
            out.row_idx.push(r);
            out.values.push(v);
        }
        out.col_ptr.push(out.row_idx.len());
    }
    for (i, r) in g.iter().enumerate() {
        for &(k, v) in r {
            out.row_idx.push(k);
            out.values.push(v);
        }
        out.row_idx.push(nq + i);
        out.values.push(0.0);
        out.col_ptr.push(out.row_idx.len());
    }
    out
}

impl SecondOrderSystem for AugmentedSystem<'_, '_> {
    fn n(&self) -> usize {
        self.flex.n()
    }
    fn n_constraints(&self) -> usize {
        self.n_constraints
    }
    fn save_state(&self) -> crate::checkpoint::SystemState {
        self.flex.save_state()
    }
    fn restore_state(&mut self, state: &crate::checkpoint::SystemState) {
        self.flex.restore_state(state)
    }
    fn structure(&self) -> MatrixStructure {
        // (with constraints the driver factorizes the saddle-point matrix by LU anyway; this
        // matters for a system whose bodies are all welded: no multipliers)
        self.flex.structure()
    }
    fn mass(&self) -> &CscMatrix {
        self.flex.mass()
    }
    fn unknown_groups(&self) -> Option<Vec<u32>> {
        // the flexible groups (mesh nodes, then bodies); each multiplier joins the group of the
        // reduced coordinate its row of G (at the initial state) weighs most, so the block of a
        // body holds its rigidity rows ([[M_b, G_b^T], [G_b, 0]], invertible) and the Krylov
        // solver's block Jacobi preconditioner serves the saddle-point matrix
        let mut groups = self.flex.unknown_groups()?;
        let nl = self.sys.nonlinear(&self.bilinear, &self.e0, 0.0);
        for row in self.g_of(&nl.rows) {
            let k = row
                .iter()
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .map(|&(k, _)| k);
            groups.push(k.map_or(u32::MAX, |k| groups[k]));
        }
        Some(groups)
    }
    fn residual(
        &self,
        q: &[f64],
        v: &[f64],
        acc: &[f64],
        lambda: &[f64],
        t: f64,
    ) -> Result<Vec<f64>> {
        let e = self.red.expand(q, t)?;
        let nl = self.sys.nonlinear(&self.bilinear, &e, t);
        let mut f = self.flex.full_forces(&e, v, t)?;
        for (row, l) in nl.rows.iter().zip(lambda) {
            for &(c, v) in row {
                f[c] += v * l;
            }
        }
        let mut r = self.flex.reduce_with_inertia(&f, acc);
        r.extend_from_slice(&nl.phi);
        Ok(r)
    }
    fn iteration_matrix(
        &mut self,
        q: &[f64],
        v: &[f64],
        lambda: &[f64],
        t: f64,
        c: IterationCoefficients,
    ) -> Result<&CscMatrix> {
        let e = self.red.expand(q, t)?;
        let k = self.flex.stiffness(&e, v, t, c)?;
        add_constraint_hessian(k, &self.bilinear, lambda);
        let g = self.g_of(&self.sys.nonlinear(&self.bilinear, &e, t).rows);
        let s = self.flex.combine(c)?;
        self.matrix = augmented(s, &g);
        Ok(&self.matrix)
    }
    fn constrained_mass(&mut self, q: &[f64], t: f64) -> Result<&CscMatrix> {
        let e = self.red.expand(q, t)?;
        let g = self.g_of(&self.sys.nonlinear(&self.bilinear, &e, t).rows);
        self.matrix = augmented(self.flex.mass(), &g);
        Ok(&self.matrix)
    }
    fn constraint_velocity(&self, q: &[f64], v: &[f64], t: f64) -> Result<Vec<f64>> {
        // Phi' = Phi_e (B v + e_p') + Phi_t
        let e = self.red.expand(q, t)?;
        let nl = self.sys.nonlinear(&self.bilinear, &e, t);
        let evp = self.red.e_p(t, 1);
        let g = self.g_of(&nl.rows);
        Ok(nl
            .rows
            .iter()
            .zip(&g)
            .zip(&nl.phi_t)
            .map(|((row, grow), pt)| {
                row.iter().map(|&(c, gv)| gv * evp[c]).sum::<f64>()
                    + pt
                    + grow.iter().map(|&(k, gv)| gv * v[k]).sum::<f64>()
            })
            .collect())
    }
    fn constraint_acceleration_terms(&self, q: &[f64], v: &[f64], t: f64) -> Result<Vec<f64>> {
        // Phi'' = G q'' + Phi_e e_p'' + (Phi_e)' e' + (Phi_e)_t e' + Phi_tt
        let e = self.red.expand(q, t)?;
        let ev = self.red.expand_velocity(v, t);
        let nl = self.sys.nonlinear(&self.bilinear, &e, t);
        let bil = &self.bilinear;
        let app = self.red.e_p(t, 2);
        Ok(nl
            .rows
            .iter()
            .enumerate()
            .map(|(k, row)| {
                let mut gmm: f64 = row.iter().map(|&(c, gv)| gv * app[c]).sum();
                if k < bil.len() {
                    gmm += bil[k].velocity_term(&ev);
                } else {
                    gmm += 2.0 * nl.rows_t[k].iter().map(|&(c, gv)| gv * ev[c]).sum::<f64>()
                        + nl.phi_tt[k];
                }
                gmm
            })
            .collect())
    }
    fn report(&self, q: &[f64], v: &[f64], t: f64, h: f64) -> Result<StateReport> {
        let mut r = self.flex.report(q, v, t, h)?;
        r.info.constraint_violation = self
            .sys
            .nonlinear(&self.bilinear, &r.e, t)
            .phi
            .iter()
            .fold(r.info.constraint_violation, |m, x| m.max(x.abs()));
        Ok(r)
    }
}

impl RunnableSystem for AugmentedSystem<'_, '_> {
    fn critical_step(&mut self, e: &[f64]) -> Result<f64> {
        self.flex.critical_step(e)
    }
}

impl<'m> MultibodySystem<'m> {
    /// Integrate the augmented system (generalized-alpha, index 3, velocity projection). `red`
    /// eliminates the linear constraints on the full coordinates (`n_full`); `e0`, `v0` full
    /// state and velocity.
    pub fn simulate(
        &self,
        red: &Reduction,
        e0: &[f64],
        v0: &[f64],
        o: &DynamicOptions,
        observe: &mut Observer<'_>,
    ) -> Result<DynamicSummary> {
        let start = RunStart::new(red, e0, v0, o);
        self.simulate_from(Scheme::GeneralizedAlpha, start, observe, None)
            .map_err(|u| u.error)
    }

    /// A run of `scheme` from `start` (its `resume`: a checkpoint's state), handing the state
    /// to `hook` for checkpoints ([`integrator::generalized_alpha::integrate_from`]), with the
    /// counters of a run that ended early ([`integrator::Unfinished`]). Explicit central
    /// differences serve bodies without nonlinear constraints (all welded: linear rows only); a
    /// system with multipliers (free bodies' rigidity, joints between bodies, drivers: an
    /// index-3 DAE) is refused with an error naming the reason, as is a step above the
    /// critical step.
    pub fn simulate_from(
        &self,
        scheme: Scheme,
        start: RunStart<'_>,
        observe: &mut Observer<'_>,
        hook: Option<&mut integrator::CheckpointHook<'_>>,
    ) -> integrator::RunResult {
        run_system(self.system(start), start, scheme, observe, hook)
    }

    /// The checked velocity, then the augmented system the integrators run on.
    fn system<'s>(&'s self, s: RunStart<'s>) -> Result<AugmentedSystem<'s, 'm>> {
        if s.v0.len() != self.n_full() {
            return Err(AncfError::input(format!(
                "the reduction and the states must have the system's {} coordinates",
                self.n_full()
            )));
        }
        AugmentedSystem::new(self, s.red, s.e0, s.options)
    }
}
