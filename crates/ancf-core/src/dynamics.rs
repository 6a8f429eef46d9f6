//! The flexible model with its reduction as a [`SecondOrderSystem`], and the run entry points
//! [`Model::simulate`] (implicit generalized-alpha) and [`Model::simulate_explicit`] (central
//! differences).
//!
//! Linear constraints are eliminated: `e = B q + e_p(t)`, so with the constant mass matrix M
//! ```text
//! M_q q'' + B^T ( Q_int(e, e') + M e_p''(t) - Q_ext ) = 0,    M_q = B^T M B
//! ```
//! with the iteration matrix `M_q + c_C C_q + c_K K_q` (reduced, symmetric positive definite for
//! the solids: Cholesky; not symmetric for a viscous fluid: LU). The schemes themselves are in
//! [`crate::integrator`].

use crate::error::{AncfError, Result};
use crate::integrator::{
    self, dot, IterationCoefficients, MatrixStructure, SecondOrderSystem, StateReport,
};
use crate::model::Model;
use crate::reduce::Reduction;
use crate::sparse::{CscMatrix, SparseLu, SymmetricProduct};

mod reactions;
#[cfg(test)]
mod tests;
pub(crate) use reactions::Reactions;

pub use crate::integrator::{
    Coeffs, DynamicOptions, DynamicSummary, LinearSolverKind, Observer, RunResult, StepInfo,
    Timings, Unfinished,
};

/// The loads of a run, as the system holds them: the external forces `Q_ext(t)` assembled once
/// from the run's definition of them (`DynamicOptions::gravity`, constant; `forces`, scaled by
/// `force_scale(t)`), read by the residual and by the [`Reactions`], and the running energy
/// bookkeeping: the work of the scaled loads and the dissipated energy are
/// integrated by the trapezoidal rule, gravity's work is exact (`Q_g . (e - e0)`).
pub(crate) struct Loads<'a> {
    grav: Vec<f64>,
    load: Vec<f64>,
    scale: Option<&'a crate::time_function::TimeFunction>,
    // (Cells: `report` takes &self; the integrals advance once per accepted state.)
    load_work: std::cell::Cell<f64>,
    dissipated: std::cell::Cell<f64>,
    /// (load power, viscous power) at the last recorded state
    last: std::cell::Cell<(f64, f64)>,
}

impl<'a> Loads<'a> {
    pub(crate) fn new(model: &Model, o: &'a DynamicOptions) -> Result<Self> {
        let n = model.n_dofs();
        let load = match &o.forces {
            Some(f) => {
                model.check_state("forces", f)?;
                f.clone()
            }
            None => vec![0.0; n],
        };
        if let Some(f) = &o.force_scale {
            f.validate()?;
        }
        Ok(Self {
            grav: match o.gravity {
                Some(g) => model.gravity_forces(g),
                None => vec![0.0; n],
            },
            load,
            scale: o.force_scale.as_ref(),
            load_work: Default::default(),
            dissipated: Default::default(),
            last: Default::default(),
        })
    }
    /// The running integrals (a checkpoint's [`crate::checkpoint::SystemState`]).
    pub(crate) fn save(&self) -> crate::checkpoint::SystemState {
        crate::checkpoint::SystemState {
            load_work: self.load_work.get(),
            dissipated: self.dissipated.get(),
            last_power: self.last.get(),
        }
    }
    /// Continue from saved integrals.
    pub(crate) fn restore(&self, s: &crate::checkpoint::SystemState) {
        self.load_work.set(s.load_work);
        self.dissipated.set(s.dissipated);
        self.last.set(s.last_power);
    }
    fn scale_at(&self, t: f64) -> f64 {
        self.scale.map_or(1.0, |f| f.eval(t)[0])
    }
    /// The external forces at t.
    pub(crate) fn forces_at(&self, t: f64) -> Vec<f64> {
        let s = self.scale_at(t);
        self.grav
            .iter()
            .zip(&self.load)
            .map(|(g, l)| g + s * l)
            .collect()
    }
    /// Record the state (e, e') at t: the first call sets the start, later ones advance the
    /// integrals over the step h. Returns (external work, dissipated energy) since t = 0.
    pub(crate) fn record(
        &self,
        model: &Model,
        t: f64,
        h: f64,
        e: &[f64],
        ev: &[f64],
        e0: &[f64],
    ) -> Result<(f64, f64)> {
        let power = (
            self.scale_at(t) * dot(&self.load, ev),
            model.viscous_power(e, ev)?,
        );
        if h > 0.0 {
            let last = self.last.get();
            self.load_work
                .set(self.load_work.get() + 0.5 * h * (power.0 + last.0));
            self.dissipated
                .set(self.dissipated.get() + 0.5 * h * (power.1 + last.1));
        }
        self.last.set(power);
        let grav_work: f64 = self
            .grav
            .iter()
            .zip(e)
            .zip(e0)
            .map(|((g, a), b)| g * (a - b))
            .sum();
        Ok((self.load_work.get() + grav_work, self.dissipated.get()))
    }
}

/// `Q_int(e, e') - Q_ext(t)` on the mesh's coordinates at the full state `e` (and the full
/// velocities `ev`, read only for a rate-dependent material): the flexible system's forces, with
/// the loads of `loads`, for its residual and for the reactions.
fn net_forces(
    model: &Model,
    loads: &Loads<'_>,
    rate: bool,
    e: &[f64],
    ev: &[f64],
    t: f64,
) -> Result<Vec<f64>> {
    let nm = model.n_dofs();
    let fint = if rate {
        model.internal_forces_with_velocity(&e[..nm], Some(&ev[..nm]))?
    } else {
        model.internal_forces(&e[..nm])?
    };
    let f_ext = loads.forces_at(t);
    Ok(fint.iter().zip(&f_ext).map(|(a, c)| a - c).collect())
}

/// The largest bound of the damping matrix's share of the iteration matrix at `F = I` for which
/// it is left out: 1e-4, so that a deformation by which the damping tangent grows away from
/// `F = I` up to 100x (`J |F^-1|^2` for the fluid, `|F|^2` for Kelvin-Voigt) keeps the omitted
/// share below 1 %. Not checked during the run: beyond that only Newton's contraction suffers
/// (the residual is exact), a step that does not converge is halved, which halves c_C.
pub const DAMPING_SHARE_MIN: f64 = 1e-4;

/// Coordinates a [`FlexibleSystem`] carries after the mesh's (the rigid bodies of
/// [`crate::multibody::AugmentedSystem`]): a constant mass and constant external forces, no
/// internal forces of their own.
pub(crate) struct Appended {
    /// The mass matrix on all coordinates (the mesh's, then the appended ones).
    pub(crate) mass: CscMatrix,
    /// The pattern of the stiffness on all coordinates, all zero: the mesh's pattern first (its
    /// values are the first ones of every column, in the same positions), then the appended
    /// blocks (the mass's pattern).
    pub(crate) stiffness: CscMatrix,
    /// Constant external forces on all coordinates (zero on the mesh's: gravity on the bodies;
    /// their work is exact).
    pub(crate) forces: Vec<f64>,
}

/// The reduced flexible model: `M_q q'' + B^T (Q_int(e, e') + M e_p'' - Q_ext(t)) = 0`, on the
/// mesh's coordinates and, for a run with rigid bodies, the appended ones (`Appended`: the
/// multibody system adds its joint rows around this one).
pub struct FlexibleSystem<'a> {
    model: &'a Model,
    red: &'a Reduction,
    e0: Vec<f64>,
    loads: Loads<'a>,
    /// The mesh's coordinates (the first ones of the full vector).
    n_mesh: usize,
    /// The external forces on the appended coordinates (None: the mesh alone).
    appended_forces: Option<Vec<f64>>,
    /// M without its stored zeros (the off-diagonal spatial blocks), for products.
    m_full: SymmetricProduct,
    /// M_q in the tangent's pattern (the iteration matrix adds them value by value) and a copy
    /// without stored zeros for products.
    mq: CscMatrix,
    /// Products with M_q (None: through the full mass, `B^T M B q''`, see
    /// [`FlexibleSystem::reduce_with_inertia`]).
    mq_mul: Option<SymmetricProduct>,
    rheonomic: bool,
    /// `M e_p''(t)` of the last `t` (its bits) a residual asked for: a step's Newton iterations
    /// share it (a moving container's full-mass product: 13 % of a 6^3 slosh before).
    prescribed_inertia: std::cell::RefCell<Option<(u64, Vec<f64>)>>,
    rate: bool,
    /// [`Model::damping_share`] (None: no bound, the damping matrix is always assembled).
    damping_share: Option<f64>,
    /// The mesh's tangent (the model's pattern) and, with appended coordinates, the tangent on
    /// all of them (the mesh's values copied in, then what the caller adds).
    k_full: CscMatrix,
    k_appended: Option<CscMatrix>,
    /// Where each entry of the mesh's pattern sits in `k_appended`, when the mesh's values do
    /// not lead its columns (walls carried by a body couple mesh rows to body columns); None:
    /// they lead, a plain copy.
    k_map: Option<Vec<usize>>,
    h: CscMatrix,
    /// Symmetrize a non-symmetric iteration matrix (`DynamicOptions::symmetric_iteration_matrix`
    /// with a non-symmetric tangent); `mirror[p]` is the position of the transposed entry of
    /// entry p in the iteration matrix's (structurally symmetric) pattern.
    symmetrize: bool,
    mirror: Vec<usize>,
}

impl<'a> FlexibleSystem<'a> {
    /// The system of `model` reduced by `red`, with the loads of `o`; `e0` is the full initial
    /// state (the origin of gravity's work).
    pub fn new(
        model: &'a Model,
        red: &'a Reduction,
        e0: &[f64],
        o: &'a DynamicOptions,
    ) -> Result<Self> {
        if red.n_full != model.n_dofs() {
            return Err(AncfError::input(format!(
                "the reduction is for {} coordinates, the model has {}",
                red.n_full,
                model.n_dofs()
            )));
        }
        model.check_state("initial state", e0)?;
        Self::with_appended(model, red, e0, o, None)
    }

    /// [`FlexibleSystem::new`] with the coordinates `appended` after the mesh's (`red` and `e0`
    /// on all of them, checked by the caller).
    pub(crate) fn with_appended(
        model: &'a Model,
        red: &'a Reduction,
        e0: &[f64],
        o: &'a DynamicOptions,
        appended: Option<Appended>,
    ) -> Result<Self> {
        let (mass, k_appended, appended_forces) = match appended {
            Some(a) => (Some(a.mass), Some(a.stiffness), Some(a.forces)),
            None => (None, None, None),
        };
        let mass = mass.as_ref().unwrap_or(model.mass_matrix());
        let mq = red.reduce_matrix(mass);
        let k_map = k_appended
            .as_ref()
            .and_then(|k| leading_map(&model.pattern(), k));
        let symmetrize = o.symmetric_iteration_matrix && !model.has_symmetric_tangent();
        let m_full = SymmetricProduct::new(mass.compact());
        let mq_mul = SymmetricProduct::new(mq.compact());
        // a reduction that mixes the components of a node (a slip wall's normal) loses the
        // structure S (x) I_3 that M has: its product then reads every value of M_q (245k on
        // the 6^3 tank, against 104k of S and 3.4k of B)
        let expanded = m_full.is_scalar_times_identity() && !mq_mul.is_scalar_times_identity();
        Ok(Self {
            model,
            red,
            e0: e0.to_vec(),
            loads: Loads::new(model, o)?,
            n_mesh: model.n_dofs(),
            appended_forces,
            m_full,
            mq_mul: (!expanded).then_some(mq_mul),
            mq,
            rheonomic: red.is_rheonomic(),
            prescribed_inertia: std::cell::RefCell::new(None),
            rate: model.is_rate_dependent(),
            damping_share: model.damping_share(),
            k_full: model.pattern(),
            k_appended,
            k_map,
            h: CscMatrix {
                nrows: 0,
                ncols: 0,
                col_ptr: vec![0],
                row_idx: Vec::new(),
                values: Vec::new(),
            },
            symmetrize,
            mirror: Vec::new(),
        })
    }

    /// `Q_int(e, e') - Q_ext(t) + M e_p''(t)` on the full coordinates at the full state `e` and
    /// the reduced velocities `v` (expanded only for a rate-dependent material).
    pub(crate) fn full_forces(&self, e: &[f64], v: &[f64], t: f64) -> Result<Vec<f64>> {
        // (the velocities only matter for rate-dependent materials: the others never expand them)
        let ev = if self.rate {
            self.red.expand_velocity(v, t)
        } else {
            Vec::new()
        };
        let mut full = net_forces(self.model, &self.loads, self.rate, e, &ev, t)?;
        full.resize(e.len(), 0.0);
        if self.rheonomic {
            let mut cache = self.prescribed_inertia.borrow_mut();
            if cache.as_ref().is_none_or(|(bits, _)| *bits != t.to_bits()) {
                *cache = Some((t.to_bits(), self.m_full.mul(&self.red.e_p(t, 2))));
            }
            let (_, mapp) = cache.as_ref().expect("filled above");
            for (x, y) in full.iter_mut().zip(mapp) {
                *x += y;
            }
        }
        if let Some(g) = &self.appended_forces {
            for (x, y) in full.iter_mut().zip(g) {
                *x -= y;
            }
        }
        Ok(full)
    }

    /// `B^T f + M_q q''`: with M_q's product, or as `B^T (f + M B q'')` when M has the
    /// structure `S (x) I_3` and M_q does not (the products of S and B read fewer values than
    /// M_q's; the same sum in another order, round-off apart).
    pub(crate) fn reduce_with_inertia(&self, f: &[f64], acc: &[f64]) -> Vec<f64> {
        let Some(mq) = &self.mq_mul else {
            let ma = self.m_full.mul(&self.red.b.mul_vec(acc));
            let g: Vec<f64> = f.iter().zip(&ma).map(|(x, y)| x + y).collect();
            return self.red.reduce_vector(&g);
        };
        let mut r = self.red.reduce_vector(f);
        let ma = mq.mul(acc);
        for (x, y) in r.iter_mut().zip(ma) {
            *x += y;
        }
        r
    }

    /// Whether the viscous part of the stiffness at fixed `F'` can be left out of the iteration
    /// matrix: its bound `c_K 3 |L| share M` ([`Model::max_rate`], [`Model::damping_share`])
    /// below [`DAMPING_SHARE_MIN`]. The tangent is then the one at rest, which for the fluid is
    /// symmetric and structured (half the blocks, the SIMD planes), the matrix the symmetrized
    /// run factorizes anyway but for a term of that size. Only for a symmetrized iteration
    /// matrix (a run asking for the exact one keeps it whole).
    fn viscous_stiffness_negligible(
        &self,
        e: &[f64],
        ev: &[f64],
        c: IterationCoefficients,
    ) -> Result<bool> {
        let Some(share) = self.damping_share else {
            return Ok(false);
        };
        Ok(c.c_k * 3.0 * self.model.max_rate(e, ev)? * share <= DAMPING_SHARE_MIN)
    }

    /// Whether the damping matrix enters the iteration matrix `M + c_C C + c_K K`: not when its
    /// bound `c_C C <= c_C share M` ([`Model::damping_share`], at `F = I`) is below
    /// [`DAMPING_SHARE_MIN`]. Water's viscosity on the 6^3 sloshing mesh at dt = 5e-3 gives
    /// 4e-5: its damping matrix, as much assembly work as the tangent, changed nothing but the
    /// time (Newton converges on the exact residual; a matrix off by a share s contracts the
    /// corrections by about s more per iteration). The 20 Pa s core of the water-filled link,
    /// or a damped solid, keep it.
    fn damping_matters(&self, c: IterationCoefficients) -> bool {
        self.damping_share
            .is_none_or(|share| c.c_c * share > DAMPING_SHARE_MIN)
    }

    /// The stiffness `K + (c_C / c_K) C` at the full state `e` and the reduced velocities `v`
    /// on the full coordinates (the appended ones zero), for the caller to add to before
    /// [`FlexibleSystem::combine`].
    pub(crate) fn stiffness(
        &mut self,
        e: &[f64],
        v: &[f64],
        t: f64,
        c: IterationCoefficients,
    ) -> Result<&mut CscMatrix> {
        let nm = self.n_mesh;
        self.k_full.values.fill(0.0);
        if self.rate {
            // c_K K + c_C C = c_K (K + (c_C / c_K) C)
            let ev = self.red.expand_velocity(v, t);
            // the tangent at rest (F' = 0: no viscous stiffness) where that part is negligible
            let rest = self.symmetrize
                && !self.damping_matters(c)
                && self.viscous_stiffness_negligible(&e[..nm], &ev[..nm], c)?;
            let vel = (!rest).then_some(&ev[..nm]);
            self.model
                .add_tangent(&e[..nm], vel, 1.0, &mut self.k_full)?;
            if self.damping_matters(c) {
                self.model
                    .add_damping(&e[..nm], &ev[..nm], c.c_c / c.c_k, &mut self.k_full)?;
            }
        } else {
            self.model
                .add_tangent(&e[..nm], None, 1.0, &mut self.k_full)?;
        }
        Ok(match &mut self.k_appended {
            None => &mut self.k_full,
            Some(k) => {
                place(&self.k_full, self.k_map.as_deref(), k);
                k
            }
        })
    }

    /// `M_q + c_K B^T K B` from the stiffness of [`FlexibleSystem::stiffness`] (its symmetric
    /// part when the run asks for it).
    pub(crate) fn combine(&mut self, c: IterationCoefficients) -> Result<&CscMatrix> {
        let k = self.k_appended.as_ref().unwrap_or(&self.k_full);
        self.red.reduce_matrix_into(k, &mut self.h);
        // the sum is taken value by value: the two reduced patterns must be one
        if self.h.col_ptr != self.mq.col_ptr || self.h.row_idx != self.mq.row_idx {
            return Err(AncfError::Linear(format!(
                "the reduced stiffness ({} entries) and mass ({} entries) have different \
                 patterns: the iteration matrix cannot be formed",
                self.h.nnz(),
                self.mq.nnz()
            )));
        }
        for (x, m) in self.h.values.iter_mut().zip(&self.mq.values) {
            *x = m + c.c_k * *x;
        }
        if self.symmetrize {
            if self.mirror.len() != self.h.values.len() {
                self.mirror = mirror_positions(&self.h).ok_or_else(|| {
                    AncfError::Linear("the iteration matrix's pattern is not symmetric".into())
                })?;
            }
            // (A + A^T) / 2, each pair once
            for (p, &q) in self.mirror.iter().enumerate() {
                if p < q {
                    let v = 0.5 * (self.h.values[p] + self.h.values[q]);
                    self.h.values[p] = v;
                    self.h.values[q] = v;
                }
            }
        }
        Ok(&self.h)
    }

    /// The critical step `2 / omega_max` of the explicit central-difference scheme at the full
    /// state e (see [`Model::critical_step`]).
    pub(crate) fn critical_step(&mut self, e: &[f64]) -> Result<f64> {
        let nm = self.n_mesh;
        self.k_full.values.fill(0.0);
        self.model
            .add_tangent(&e[..nm], None, 1.0, &mut self.k_full)?;
        let k = match &mut self.k_appended {
            None => &self.k_full,
            Some(k) => {
                place(&self.k_full, self.k_map.as_deref(), k);
                &*k
            }
        };
        power_critical_step(&self.mq, &self.red.reduce_matrix(k))
    }
}

/// The positions in `big` of the entries of `small` (its leading rows and columns), or None
/// when they are its first values in order (the mesh's values lead every column).
fn leading_map(small: &CscMatrix, big: &CscMatrix) -> Option<Vec<usize>> {
    // the appended pattern is the mesh's with more columns: no entry was added to a mesh column
    if (0..=small.ncols).all(|c| big.col_ptr[c] == small.col_ptr[c]) {
        return None;
    }
    Some(
        (0..small.ncols)
            .flat_map(|c| (small.col_ptr[c]..small.col_ptr[c + 1]).map(move |p| (p, c)))
            .map(|(p, c)| {
                big.position(small.row_idx[p], c)
                    .expect("the appended pattern holds the mesh's")
            })
            .collect(),
    )
}

/// `big`'s values: those of `small` (the mesh's stiffness) at their places, zero elsewhere.
fn place(small: &CscMatrix, map: Option<&[usize]>, big: &mut CscMatrix) {
    match map {
        None => {
            let n = small.values.len();
            big.values[..n].copy_from_slice(&small.values);
            big.values[n..].fill(0.0);
        }
        Some(map) => {
            big.values.fill(0.0);
            for (&p, v) in map.iter().zip(&small.values) {
                big.values[p] = *v;
            }
        }
    }
}

/// For each stored entry (r, c) of `a`, the position of (c, r); None if the pattern is not
/// structurally symmetric.
fn mirror_positions(a: &CscMatrix) -> Option<Vec<usize>> {
    (0..a.ncols)
        .flat_map(|c| (a.col_ptr[c]..a.col_ptr[c + 1]).map(move |p| (p, c)))
        .map(|(p, c)| a.position(c, a.row_idx[p]))
        .collect()
}

impl SecondOrderSystem for FlexibleSystem<'_> {
    fn n(&self) -> usize {
        self.red.n_reduced
    }
    fn unknown_groups(&self) -> Option<Vec<u32>> {
        // the node a reduced coordinate mostly moves: the largest entry of its column of B; an
        // appended coordinate's group is its body (12 coordinates) after the mesh's nodes
        let (b, model) = (&self.red.b, self.model);
        let nm = self.n_mesh;
        let group = |r: usize| {
            if r < nm {
                model.node_of_coordinate(r)
            } else {
                model.n_nodes() + (r - nm) / 12
            }
        };
        Some(
            (0..b.ncols)
                .map(|c| {
                    let (p0, p1) = (b.col_ptr[c], b.col_ptr[c + 1]);
                    let p = (p0..p1)
                        .max_by(|&x, &y| b.values[x].abs().total_cmp(&b.values[y].abs()))
                        .unwrap_or(p0);
                    b.row_idx.get(p).map_or(u32::MAX, |&r| group(r) as u32)
                })
                .collect(),
        )
    }
    fn save_state(&self) -> crate::checkpoint::SystemState {
        self.loads.save()
    }
    fn restore_state(&mut self, state: &crate::checkpoint::SystemState) {
        self.loads.restore(state)
    }
    fn structure(&self) -> MatrixStructure {
        // a fluid's stiffness at fixed F' is not symmetric: LU there (or Cholesky of the
        // symmetric part), Cholesky for the solids
        if self.model.has_symmetric_tangent() || self.symmetrize {
            MatrixStructure::SymmetricPositiveDefinite
        } else {
            MatrixStructure::General
        }
    }
    fn mass(&self) -> &CscMatrix {
        &self.mq
    }
    fn residual(&self, q: &[f64], v: &[f64], acc: &[f64], _: &[f64], t: f64) -> Result<Vec<f64>> {
        let e = self.red.expand(q, t)?;
        let full = self.full_forces(&e, v, t)?;
        Ok(self.reduce_with_inertia(&full, acc))
    }
    fn iteration_matrix(
        &mut self,
        q: &[f64],
        v: &[f64],
        _: &[f64],
        t: f64,
        c: IterationCoefficients,
    ) -> Result<&CscMatrix> {
        let e = self.red.expand(q, t)?;
        self.stiffness(&e, v, t, c)?;
        self.combine(c)
    }
    fn report(&self, q: &[f64], v: &[f64], t: f64, h: f64) -> Result<StateReport> {
        let nm = self.n_mesh;
        let e = self.red.expand(q, t)?;
        let ev = self.red.expand_velocity(v, t);
        let (mut work, dissipated) =
            self.loads
                .record(self.model, t, h, &e[..nm], &ev[..nm], &self.e0[..nm])?;
        if let Some(g) = &self.appended_forces {
            // constant forces: exact work
            work += g
                .iter()
                .zip(&e)
                .zip(&self.e0)
                .map(|((f, x), x0)| f * (x - x0))
                .sum::<f64>();
        }
        let info = StepInfo {
            t,
            kinetic: 0.5 * dot(&ev, &self.m_full.mul(&ev)),
            strain: self.model.strain_energy(&e[..nm])?,
            external_work: work,
            dissipated,
            newton_iterations: 0,
            linear_iterations: 0,
            constraint_violation: self.red.violation(&e, t),
        };
        Ok(StateReport { info, e, ev })
    }
}

/// The scheme a run takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Implicit generalized-alpha ([`integrator::generalized_alpha`]).
    GeneralizedAlpha,
    /// Explicit central differences ([`integrator::explicit`]).
    CentralDifference,
}

/// A system the run helper drives: the explicit scheme also needs its critical step.
pub(crate) trait RunnableSystem: SecondOrderSystem {
    /// The critical step `2 / omega_max` at the full state `e`.
    fn critical_step(&mut self, e: &[f64]) -> Result<f64>;
}

impl RunnableSystem for FlexibleSystem<'_> {
    fn critical_step(&mut self, e: &[f64]) -> Result<f64> {
        FlexibleSystem::critical_step(self, e)
    }
}

/// What a run starts from: the reduction, the full initial state and velocity (both satisfying
/// the constraints at t = 0; the initial state stays the origin of gravity's work when the run
/// continues from a checkpoint's `resume`), and the run's options.
#[derive(Clone, Copy)]
pub struct RunStart<'a> {
    /// The elimination of the linear constraints, `e = B q + e_p(t)`.
    pub red: &'a Reduction,
    /// The full state at t = 0.
    pub e0: &'a [f64],
    /// The full velocity at t = 0.
    pub v0: &'a [f64],
    /// The checkpoint's scheme state to continue from (None: start at t = 0).
    pub resume: Option<&'a crate::checkpoint::SchemeState>,
    /// The run's settings and loads.
    pub options: &'a DynamicOptions,
}

impl<'a> RunStart<'a> {
    /// A run from t = 0.
    pub fn new(
        red: &'a Reduction,
        e0: &'a [f64],
        v0: &'a [f64],
        options: &'a DynamicOptions,
    ) -> Self {
        Self {
            red,
            e0,
            v0,
            resume: None,
            options,
        }
    }
}

/// The one run of every system (the flexible model, the multibody system): `sys` as built
/// (an error there is a run that ended before its start), from the full state `e0` and
/// velocity `v0` (their independent coordinates under `red`), or from the checkpoint's state
/// `resume`, with `scheme`. The explicit scheme refuses a step above the critical step and a
/// system with nonlinear constraints.
pub(crate) fn run_system<S: RunnableSystem>(
    sys: Result<S>,
    start: RunStart<'_>,
    scheme: Scheme,
    observe: &mut Observer<'_>,
    hook: Option<&mut integrator::CheckpointHook<'_>>,
) -> RunResult {
    let RunStart {
        red,
        e0,
        v0,
        resume,
        options: o,
    } = start;
    let early = |error| Box::new(Unfinished::before_start(error, red.n_reduced));
    let mut sys = sys.map_err(early)?;
    let (q0, qv0) = (red.project(e0), red.project(v0));
    let start = integrator::Start::new(resume, &q0, &qv0);
    match scheme {
        Scheme::GeneralizedAlpha => {
            integrator::generalized_alpha::integrate_from(&mut sys, start, o, observe, hook)
        }
        Scheme::CentralDifference => {
            integrator::explicit::refuse_constraints(&sys).map_err(early)?;
            let h_crit = sys.critical_step(e0).map_err(early)?;
            if o.dt > h_crit {
                return Err(early(AncfError::input(format!(
                    "explicit step {:.3e} exceeds the critical step {h_crit:.3e} (2 / omega_max): use the implicit integrator or a smaller dt",
                    o.dt
                ))));
            }
            integrator::explicit::integrate_from(&mut sys, start, o, h_crit, observe, hook)
        }
    }
}

/// `2 / sqrt(lambda_max)` of `M_q^-1 K_q` by a power iteration (30 iterations: an estimate, a
/// little optimistic); infinite for a zero stiffness.
fn power_critical_step(mq: &CscMatrix, k: &CscMatrix) -> Result<f64> {
    let mut lu = SparseLu::new_symmetric(mq)?;
    lu.factorize(mq)?;
    let n = mq.nrows;
    let mut x: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 13.0)
        .collect();
    let mut lam = 0.0;
    for _ in 0..30 {
        let mut y = k.mul_vec(&x);
        lu.solve_in_place(&mut y)?;
        let ny = integrator::norm_inf(&y);
        if !(ny > 0.0) {
            break;
        }
        lam = ny / integrator::norm_inf(&x).max(f64::MIN_POSITIVE);
        x = y.iter().map(|v| v / ny).collect();
    }
    Ok(if lam > 0.0 {
        2.0 / lam.sqrt()
    } else {
        f64::INFINITY
    })
}

impl Model {
    /// Integrate from the full state `e0` with full velocity `v0` (both must satisfy the
    /// constraints at t = 0; their independent coordinates are taken) by generalized-alpha,
    /// calling `observe` after the initial state and after every accepted step with the full
    /// position and velocity.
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

    /// Explicit central differences on the reduced system (see [`integrator::explicit`]) from
    /// `start`. The step must stay below [`Model::critical_step`]: a step above it is an error
    /// naming the critical step.
    pub fn simulate_explicit(
        &self,
        start: RunStart<'_>,
        observe: &mut Observer<'_>,
    ) -> Result<DynamicSummary> {
        self.simulate_from(Scheme::CentralDifference, start, observe, None)
            .map_err(|u| u.error)
    }

    /// A run of `scheme` from `start` (its `resume`: a checkpoint's state, `e0` staying the
    /// run's t = 0 state: the origin of gravity's work), handing the state to `hook` for
    /// checkpoints ([`integrator::generalized_alpha::integrate_from`]), with the counters of a
    /// run that ended early ([`integrator::Unfinished`]).
    pub fn simulate_from(
        &self,
        scheme: Scheme,
        start: RunStart<'_>,
        observe: &mut Observer<'_>,
        hook: Option<&mut integrator::CheckpointHook<'_>>,
    ) -> RunResult {
        run_system(self.flexible_system(start), start, scheme, observe, hook)
    }

    /// The checked settings and initial velocity, then the reduced system both integrators
    /// run on.
    fn flexible_system<'a>(&'a self, s: RunStart<'a>) -> Result<FlexibleSystem<'a>> {
        // the settings first (the rules a scene's [dynamics] is checked by)
        s.options.validate()?;
        self.check_state("initial velocity", s.v0)?;
        FlexibleSystem::new(self, s.red, s.e0, s.options)
    }

    /// The critical step `2 / omega_max` of the explicit central-difference scheme at state e,
    /// from a power iteration on `M_q^-1 K_q` (30 iterations: an estimate, a little optimistic).
    pub fn critical_step(&self, red: &Reduction, e: &[f64]) -> Result<f64> {
        let mq = red.reduce_matrix(self.mass_matrix());
        let k = red.reduce_matrix(&self.tangent_stiffness(e)?);
        power_critical_step(&mq, &k)
    }
}
