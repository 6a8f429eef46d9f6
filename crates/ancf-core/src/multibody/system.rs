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

use super::{append_blocks, BodyBlocks, MultibodySystem};
use crate::dynamics::{DynamicOptions, DynamicSummary, Energetics, Observer, StepInfo};
use crate::error::{AncfError, Result};
use crate::integrator::{
    self, dot, IterationCoefficients, MatrixStructure, SecondOrderSystem, StateReport,
};
use crate::reduce::Reduction;
use crate::sparse::CscMatrix;

/// A run of a [`MultibodySystem`]: its reduction, loads and the cached matrices.
pub struct AugmentedSystem<'s, 'm> {
    sys: &'s MultibodySystem<'m>,
    red: &'s Reduction,
    e0: Vec<f64>,
    energetics: Energetics<'s>,
    /// Gravity on the bodies (constant: its work is exact).
    g_body: Vec<f64>,
    m_full: CscMatrix,
    mq: CscMatrix,
    /// B by rows: for each full coordinate, its (reduced coordinate, value) entries.
    b_rows: Vec<Vec<(usize, f64)>>,
    rate: bool,
    /// The bilinear constraints (constant: built once).
    bilinear: Vec<super::Bilinear>,
    n_constraints: usize,
    k_full: CscMatrix,
    matrix: CscMatrix,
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
        let m_full = sys.mass()?;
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
        let bilinear = sys.bilinear();
        let mut b_rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        for k in 0..red.n_reduced {
            for p in red.b.col_ptr[k]..red.b.col_ptr[k + 1] {
                b_rows[red.b.row_idx[p]].push((k, red.b.values[p]));
            }
        }
        Ok(Self {
            sys,
            red,
            e0: e0.to_vec(),
            energetics: Energetics::new(sys.model, o)?,
            g_body,
            mq: red.reduce_matrix(&m_full),
            m_full,
            b_rows,
            rate: sys.model.is_rate_dependent(),
            n_constraints: bilinear.len() + sys.drivers.len(),
            bilinear,
            k_full: sys.model.pattern(),
            matrix: CscMatrix {
                nrows: 0,
                ncols: 0,
                col_ptr: vec![0],
                row_idx: Vec::new(),
                values: Vec::new(),
            },
        })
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

    /// The forces of the full system without the multipliers: `Q_int - Q_ext + M e_p''`.
    fn forces(&self, e: &[f64], ev: &[f64], t: f64) -> Result<Vec<f64>> {
        let nm = self.sys.n_mesh();
        let mut f = vec![0.0; e.len()];
        let fint = if self.rate {
            self.sys
                .model
                .internal_forces_with_velocity(&e[..nm], Some(&ev[..nm]))?
        } else {
            self.sys.model.internal_forces(&e[..nm])?
        };
        let f_mesh = self.energetics.forces_at(t);
        for i in 0..nm {
            f[i] = fint[i] - f_mesh[i];
        }
        let mapp = self.m_full.mul_vec_symmetric(&self.red.e_p(t, 2));
        for (i, x) in f.iter_mut().enumerate() {
            *x += mapp[i] - self.g_body[i];
        }
        Ok(f)
    }

    /// The velocity e' (expanded only for rate-dependent materials, the others never read it).
    fn velocity_if_needed(&self, v: &[f64], t: f64) -> Vec<f64> {
        if self.rate {
            self.red.expand_velocity(v, t)
        } else {
            Vec::new()
        }
    }

    /// The lambda-Hessian of the bilinear rows on the body coordinates, in the body blocks'
    /// pattern (see `MultibodySystem::body_blocks`).
    fn constraint_hessian(&self, lambda: &[f64]) -> BodyBlocks {
        let nm = self.sys.n_mesh();
        let mut hess = self.sys.body_blocks();
        for (row, l) in self.bilinear.iter().zip(lambda) {
            for &(i, j, c) in &row.pairs {
                let (bi, bj) = ((i - nm) / 12, (j - nm) / 12);
                let (oi, oj) = (i - nm - 12 * bi, j - nm - 12 * bj);
                for k in 0..3 {
                    // d2(c x_i . x_j)/dx_i dx_j: block (row bi, column bj) and its transpose
                    hess.get_mut(&(bj, bi)).expect("joined bodies have a block")[oi + k][oj + k] +=
                        l * c;
                    hess.get_mut(&(bi, bj)).expect("joined bodies have a block")[oj + k][oi + k] +=
                        l * c;
                }
            }
        }
        hess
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
        self.red.n_reduced
    }
    fn n_constraints(&self) -> usize {
        self.n_constraints
    }
    fn save_state(&self) -> crate::checkpoint::SystemState {
        self.energetics.save()
    }
    fn restore_state(&mut self, state: &crate::checkpoint::SystemState) {
        self.energetics.restore(state)
    }
    fn structure(&self) -> MatrixStructure {
        // (with constraints the driver factorizes the saddle-point matrix by LU anyway; this
        // matters for a system whose bodies are all welded: no multipliers)
        if self.sys.model.has_symmetric_tangent() {
            MatrixStructure::SymmetricPositiveDefinite
        } else {
            MatrixStructure::General
        }
    }
    fn mass(&self) -> &CscMatrix {
        &self.mq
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
        let ev = self.velocity_if_needed(v, t);
        let nl = self.sys.nonlinear(&self.bilinear, &e, t);
        let mut f = self.forces(&e, &ev, t)?;
        for (row, l) in nl.rows.iter().zip(lambda) {
            for &(c, v) in row {
                f[c] += v * l;
            }
        }
        let mut r = self.red.reduce_vector(&f);
        for (x, y) in r.iter_mut().zip(self.mq.mul_vec_symmetric(acc)) {
            *x += y;
        }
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
        let nm = self.sys.n_mesh();
        let e = self.red.expand(q, t)?;
        let ev = self.velocity_if_needed(v, t);
        self.k_full.values.fill(0.0);
        let model = self.sys.model;
        if self.rate {
            model.add_tangent(&e[..nm], Some(&ev[..nm]), 1.0, &mut self.k_full)?;
            model.add_damping(&e[..nm], &ev[..nm], c.c_c / c.c_k, &mut self.k_full)?;
        } else {
            model.add_tangent(&e[..nm], None, 1.0, &mut self.k_full)?;
        }
        let k_sys = append_blocks(&self.k_full, &self.constraint_hessian(lambda));
        let mut s = self.red.reduce_matrix(&k_sys);
        for (x, m) in s.values.iter_mut().zip(&self.mq.values) {
            *x = m + c.c_k * *x;
        }
        let g = self.g_of(&self.sys.nonlinear(&self.bilinear, &e, t).rows);
        self.matrix = augmented(&s, &g);
        Ok(&self.matrix)
    }
    fn constrained_mass(&mut self, q: &[f64], t: f64) -> Result<&CscMatrix> {
        let e = self.red.expand(q, t)?;
        let g = self.g_of(&self.sys.nonlinear(&self.bilinear, &e, t).rows);
        self.matrix = augmented(&self.mq, &g);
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
        let nm = self.sys.n_mesh();
        let e = self.red.expand(q, t)?;
        let ev = self.red.expand_velocity(v, t);
        let (mesh_work, dissipated) =
            self.energetics
                .record(self.sys.model, t, h, &e[..nm], &ev[..nm], &self.e0[..nm])?;
        let body_work: f64 = self
            .g_body
            .iter()
            .zip(&e)
            .zip(&self.e0)
            .map(|((f, x), x0)| f * (x - x0))
            .sum();
        let violation = self
            .sys
            .nonlinear(&self.bilinear, &e, t)
            .phi
            .iter()
            .fold(self.red.violation(&e, t), |m, x| m.max(x.abs()));
        let info = StepInfo {
            t,
            kinetic: 0.5 * dot(&ev, &self.m_full.mul_vec_symmetric(&ev)),
            strain: self.sys.model.strain_energy(&e[..nm])?,
            external_work: mesh_work + body_work,
            dissipated,
            newton_iterations: 0,
            linear_iterations: 0,
            constraint_violation: violation,
        };
        Ok(StateReport { info, e, ev })
    }
}

impl MultibodySystem<'_> {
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
        self.simulate_counted(red, e0, v0, o, observe)
            .map_err(|u| u.error)
    }

    /// [`MultibodySystem::simulate`] that also hands back the counters of a run that ended
    /// early ([`integrator::Unfinished`]).
    pub fn simulate_counted(
        &self,
        red: &Reduction,
        e0: &[f64],
        v0: &[f64],
        o: &DynamicOptions,
        observe: &mut Observer<'_>,
    ) -> integrator::RunResult {
        self.simulate_resumable(red, e0, v0, None, o, observe, None)
    }

    /// [`MultibodySystem::simulate_counted`] from a checkpoint's state `resume` when given,
    /// handing the state to `hook` for checkpoints
    /// ([`integrator::generalized_alpha::integrate_from`]).
    #[allow(clippy::too_many_arguments)]
    pub fn simulate_resumable(
        &self,
        red: &Reduction,
        e0: &[f64],
        v0: &[f64],
        resume: Option<&crate::checkpoint::SchemeState>,
        o: &DynamicOptions,
        observe: &mut Observer<'_>,
        hook: Option<&mut integrator::CheckpointHook<'_>>,
    ) -> integrator::RunResult {
        let early = |error| Box::new(integrator::Unfinished::before_start(error, red.n_reduced));
        if v0.len() != self.n_full() {
            return Err(early(AncfError::input(format!(
                "the reduction and the states must have the system's {} coordinates",
                self.n_full()
            ))));
        }
        let mut aug = AugmentedSystem::new(self, red, e0, o).map_err(early)?;
        let (q0, qv0) = (red.project(e0), red.project(v0));
        let start = integrator::Start::new(resume, &q0, &qv0);
        integrator::generalized_alpha::integrate_from(&mut aug, start, o, observe, hook)
    }
}
