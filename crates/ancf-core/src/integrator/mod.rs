//! Time integrators over one abstract second-order system (docs/design.md §5).
//!
//! An integrator sees only [`SecondOrderSystem`]: unknowns `q` (reduced coordinates, after the
//! linear constraints were eliminated, `e = B q + e_p(t)`), a constant mass matrix, the residual of
//! the equations of motion, an iteration matrix `c_M M + c_C C + c_K K` in a cached pattern and,
//! optionally, nonlinear constraints `Phi(q, t) = 0` with Lagrange multipliers (the augmented
//! equations of motion, Eq. 17):
//! ```text
//! M q'' + f(q, q', t) + G^T lambda = 0,     Phi(q, t) = 0,     G = Phi_q
//! ```
//! The flexible model with its reduction ([`crate::dynamics::FlexibleSystem`]) and the rigid
//! bodies with their joints ([`crate::multibody::AugmentedSystem`]) implement it, so Newton,
//! Jacobian reuse, step rejection and the consistent start exist once:
//! - [`generalized_alpha`]: the implicit generalized-alpha scheme (index 3 with velocity
//!   projection when there are constraints);
//! - [`explicit`]: central differences, for comparison.
//!
//! The solver of the iteration matrix is chosen per system ([`MatrixStructure`]): a sparse
//! Cholesky for symmetric positive definite matrices, LU otherwise (the augmented matrix is
//! indefinite; a fluid's tangent is not symmetric), so a new kind of system plugs in without
//! touching the drivers.

pub mod explicit;
pub mod generalized_alpha;
mod newton_policy;
pub mod statics;

use crate::error::{AncfError, Result};
pub use crate::linsolve::{LinearSolverKind, MatrixStructure};
use crate::sparse::CscMatrix;
use crate::time_function::TimeFunction;

/// Settings of a dynamic run (one set of defaults: [`DynamicOptions::default`]).
#[derive(Debug, Clone)]
pub struct DynamicOptions {
    /// Time step (s): the first one, and the largest the rejection returns to.
    pub dt: f64,
    /// End time (s); the run starts at t = 0.
    pub t_end: f64,
    /// Spectral radius at infinite frequency, in [0, 1].
    pub rho_inf: f64,
    /// Newton iterations per step before the step is rejected (3x with the Jacobian reuse).
    pub max_iterations: usize,
    /// Newton converges when the correction of q is below `tolerance * (1 + max|q|)`.
    pub tolerance: f64,
    /// Smallest step the rejection may reach.
    pub min_dt: f64,
    /// Uniform acceleration (m/s^2) applied to the mass, e.g. `[0, 0, -9.81]`.
    pub gravity: Option<[f64; 3]>,
    /// Generalized external forces (n_full), multiplied by `force_scale(t)` if given.
    pub forces: Option<Vec<f64>>,
    /// Time function scaling `forces` (its value; a missing one means a constant factor 1).
    pub force_scale: Option<TimeFunction>,
    /// Keep the factorized iteration matrix across iterations and steps (modified Newton) while
    /// the corrections shrink fast enough; refactorize when they do not, or the step changes.
    pub reuse_jacobian: bool,
    /// The iteration matrix's solver: direct, Krylov, or chosen by size ([`LinearSolverKind`]).
    pub linear_solver: LinearSolverKind,
    /// A non-symmetric iteration matrix (a viscous fluid's) is replaced by its symmetric part,
    /// factorized by Cholesky (about half the factorization and solve time of the LU). Newton
    /// still converges to the same tolerance on the true residual: the matrix only steers the
    /// corrections (modified Newton), and the fluid's asymmetry (the viscous stiffness at fixed
    /// F', O(mu |grad v|)) is tiny next to `M`. Default true.
    pub symmetric_iteration_matrix: bool,
}

impl DynamicOptions {
    /// dt and t_end positive and finite, rho_inf in [0, 1], a tolerance in (0, 1), at least
    /// one Newton iteration. The one set of rules: a scene's `[dynamics]` is checked by it too
    /// ([`DynamicOptions::validate_named`]), so Python's `Model.simulate` and the CLI refuse
    /// the same values.
    pub fn validate(&self) -> Result<()> {
        self.validate_named("")
    }

    /// [`DynamicOptions::validate`] with the fields named `<prefix><field>` (`dynamics.dt must
    /// be positive, got 0`).
    pub fn validate_named(&self, prefix: &str) -> Result<()> {
        let bad = |f: &str, rule: &str, got: String| {
            Err(AncfError::input(format!(
                "{prefix}{f} must be {rule}, got {got}"
            )))
        };
        // NaN fails every comparison: it is refused as not positive
        if !(self.dt > 0.0 && self.dt.is_finite()) {
            return bad("dt", "positive and finite", self.dt.to_string());
        }
        if !(self.t_end > 0.0 && self.t_end.is_finite()) {
            return bad("t_end", "positive and finite", self.t_end.to_string());
        }
        if !(0.0..=1.0).contains(&self.rho_inf) {
            return bad("rho_inf", "in [0, 1]", self.rho_inf.to_string());
        }
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return bad("tolerance", "in (0, 1)", self.tolerance.to_string());
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", "a positive integer", "0".into());
        }
        if !(self.min_dt > 0.0) {
            return bad("min_dt", "positive", self.min_dt.to_string());
        }
        if let Some(g) = self.gravity {
            if let Some(i) = g.iter().position(|x| !x.is_finite()) {
                return bad(
                    &format!("gravity[{i}]"),
                    "a finite number",
                    g[i].to_string(),
                );
            }
        }
        Ok(())
    }
}

impl Default for DynamicOptions {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            t_end: 1.0,
            rho_inf: 0.8,
            max_iterations: 12,
            tolerance: 1e-10,
            min_dt: 1e-9,
            gravity: None,
            forces: None,
            force_scale: None,
            reuse_jacobian: true,
            linear_solver: LinearSolverKind::Auto,
            symmetric_iteration_matrix: true,
        }
    }
}

/// What a step hands to the observer.
#[derive(Debug, Clone, Default)]
pub struct StepInfo {
    /// Time (s) of the accepted state.
    pub t: f64,
    /// Kinetic energy `e'^T M e' / 2` (J).
    pub kinetic: f64,
    /// Stored energy of the material (J; for a fluid, its volumetric part `k (J - 1)^2 / 2`).
    pub strain: f64,
    /// Work of the external forces since t = 0: exact for gravity (`Q_g . (e - e_0)`),
    /// trapezoidal in time for the scaled loads.
    pub external_work: f64,
    /// Energy dissipated by the material's viscous stress since t = 0 (trapezoidal in time;
    /// zero for rate-independent materials): kinetic + strain - external work + dissipated
    /// stays constant up to the scheme's numerical dissipation.
    pub dissipated: f64,
    /// Newton iterations the step took (0 for the initial state and explicit steps).
    pub newton_iterations: usize,
    /// Krylov iterations of the step's linear solves (0 with the direct solver).
    pub linear_iterations: usize,
    /// Largest violation of the constraints at the state: `|C e - d(t)|` over the linear rows and
    /// `|Phi(q, t)|` over the joints (max norm, in the constraints' units).
    pub constraint_violation: f64,
}

/// The names of a step's recorded values, in the order of [`StepInfo::recorded`]: the columns
/// after the probes on every row of a scene's probes.csv, and the series of `Model.simulate`.
pub const TRAILING_COLUMNS: [&str; 6] = [
    "kinetic",
    "strain_energy",
    "external_work",
    "dissipated",
    "violation",
    "newton",
];

impl StepInfo {
    /// The step's recorded values, named by [`TRAILING_COLUMNS`] (in that order).
    pub fn recorded(&self) -> [f64; 6] {
        [
            self.kinetic,
            self.strain,
            self.external_work,
            self.dissipated,
            self.constraint_violation,
            self.newton_iterations as f64,
        ]
    }
}

/// Summary of a run (of a run that ended early: the counters up to there, see [`Unfinished`]).
#[derive(Debug, Clone, Default)]
pub struct DynamicSummary {
    /// Accepted steps.
    pub steps: usize,
    /// Steps rejected (Newton did not converge) and retried with half the step.
    pub rejected_steps: usize,
    /// Newton iterations over all accepted steps.
    pub newton_iterations: usize,
    /// Wall-clock time of the run (s).
    pub wall_time: f64,
    /// The time of the last accepted step (`t_end` exactly for a run that finished).
    pub t_final: f64,
    /// The smallest step size the step rejection reached (`dt` when no step was rejected).
    pub smallest_step: f64,
    /// Number of unknowns the integrator solved for (reduced coordinates).
    pub n_reduced: usize,
    /// Numeric factorizations of the iteration matrix (preconditioner updates for Krylov).
    pub factorizations: usize,
    /// Krylov iterations over the run (0 with the direct solver).
    pub linear_iterations: usize,
    /// The solver the iteration matrix got: "direct" or "iterative".
    pub linear_solver: &'static str,
    /// Where the wall time went.
    pub timings: Timings,
    /// Peak resident memory of the process at the end of the run (bytes; Linux only).
    pub peak_memory: Option<u64>,
}

impl DynamicSummary {
    /// The counters at the start of a run of `n` reduced unknowns with the settings `o` (no
    /// step taken yet, the direct solver until a Krylov solve says otherwise).
    pub(crate) fn starting(o: &DynamicOptions, n: usize) -> Self {
        Self {
            smallest_step: o.dt,
            n_reduced: n,
            linear_solver: "direct",
            ..Self::default()
        }
    }
}

/// A run that ended before `t_end` (a step rejected below `min_dt`, an observer's error or
/// stop request): the error, and the counters up to there.
#[derive(Debug, Clone)]
pub struct Unfinished {
    /// What ended the run.
    pub error: AncfError,
    /// The counters of the run up to there.
    pub summary: DynamicSummary,
}

impl Unfinished {
    /// The end of a counting driver: `sum` as the result, or with the error that ended it.
    pub(crate) fn result(res: Result<()>, summary: DynamicSummary) -> RunResult {
        match res {
            Ok(()) => Ok(summary),
            Err(error) => Err(Box::new(Unfinished { error, summary })),
        }
    }

    /// A run that failed before its first step (zero counters, `n_reduced` unknowns).
    pub fn before_start(error: AncfError, n_reduced: usize) -> Self {
        Unfinished {
            error,
            summary: DynamicSummary {
                n_reduced,
                linear_solver: "direct",
                ..DynamicSummary::default()
            },
        }
    }
}

/// What the counting drivers return: the summary, or the error with the summary so far.
pub type RunResult = std::result::Result<DynamicSummary, Box<Unfinished>>;

/// What a user should know about a run that went through (or got as far as `s`) with the
/// settings `o`: a step larger than the run, more rejected than accepted steps, a step halved
/// below dt / 8. One sentence each, naming the numbers.
pub fn run_warnings(o: &DynamicOptions, s: &DynamicSummary) -> Vec<String> {
    let mut out = Vec::new();
    if o.dt > o.t_end {
        out.push(format!(
            "dt = {} is larger than t_end = {}: the run is a single shortened step (or its halvings)",
            o.dt, o.t_end
        ));
    }
    if s.rejected_steps > s.steps {
        out.push(format!(
            "{} rejected steps outnumber the {} accepted ones: dt = {} is too large for Newton to converge; a smaller dt runs faster",
            s.rejected_steps, s.steps, o.dt
        ));
    }
    if s.smallest_step < o.dt / 8.0 {
        out.push(format!(
            "the step was halved down to {:.3e} (below dt / 8 = {:.3e}) to converge: the solution is hard to follow there; consider a smaller dt",
            s.smallest_step,
            o.dt / 8.0
        ));
    }
    out
}

/// The wall time of a run split by activity (seconds). What is left of `wall_time` is the
/// scheme's own vector work.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    /// Residual evaluations (internal and external forces, the constraint values).
    pub residual: f64,
    /// Assembly of the iteration matrix (tangent, damping, constraint blocks).
    pub assembly: f64,
    /// Numeric factorizations (and their symbolic analysis, once per pattern).
    pub factorization: f64,
    /// Triangular solves.
    pub solve: f64,
    /// Constraint work of the augmented system: consistent start and velocity projection.
    pub constraints: f64,
    /// Reports of the accepted states (energies, violation) and the observer (probes, output).
    pub output: f64,
}

impl Timings {
    /// Run `f`, adding its wall time to the counter `slot`.
    pub(crate) fn time<T>(slot: &mut f64, f: impl FnOnce() -> T) -> T {
        let t0 = std::time::Instant::now();
        let out = f();
        *slot += t0.elapsed().as_secs_f64();
        out
    }
}

/// Peak resident memory of this process (`VmHWM` of /proc/self/status), None where unknown.
pub fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The observer of a run: step information, full position and full velocity.
pub type Observer<'o> = dyn FnMut(&StepInfo, &[f64], &[f64]) -> Result<()> + 'o;

/// Where a run starts: at t = 0 from reduced coordinates and velocities (the consistent start
/// solves the accelerations), or from a checkpoint's state (no report of the start, the
/// counters and running integrals continue).
#[derive(Debug, Clone, Copy)]
pub enum Start<'s> {
    /// t = 0 from (q, q').
    Initial(&'s [f64], &'s [f64]),
    /// The state a [`CheckpointHook`] handed out.
    Resume(&'s crate::checkpoint::SchemeState),
}

impl<'s> Start<'s> {
    /// From the checkpoint's state when there is one, else at t = 0 from (q, q').
    pub fn new(
        resume: Option<&'s crate::checkpoint::SchemeState>,
        q: &'s [f64],
        v: &'s [f64],
    ) -> Self {
        resume.map_or(Start::Initial(q, v), Start::Resume)
    }
}

/// Checkpoints of a run: the integrator hands its state ([`crate::checkpoint::SchemeState`]) to
/// `save` after every `every` accepted steps (counted from t = 0; 0: never), after the observer
/// call of that step, and when the run stops early: the observer stopped it
/// ([`AncfError::Interrupted`]: the state of the step just reported) or a step failed (the
/// last accepted state).
pub struct CheckpointHook<'h> {
    /// Every this many accepted steps (0: only at stops).
    pub every: usize,
    /// Receives the state.
    pub save: &'h mut dyn FnMut(&crate::checkpoint::SchemeState) -> Result<()>,
}

impl CheckpointHook<'_> {
    /// Whether a checkpoint is due after `steps` accepted steps.
    pub(crate) fn due(&self, steps: usize) -> bool {
        self.every > 0 && steps.is_multiple_of(self.every)
    }
}

/// Save at an early end: the error `err` stays the run's (a failed save is added to its text).
pub(crate) fn save_at_stop(
    hook: &mut Option<&mut CheckpointHook<'_>>,
    state: impl FnOnce() -> crate::checkpoint::SchemeState,
    err: AncfError,
) -> AncfError {
    let Some(h) = hook.as_mut() else {
        return err;
    };
    match (h.save)(&state()) {
        Ok(()) => err,
        Err(e) => match err {
            AncfError::Interrupted(m) => {
                AncfError::Interrupted(format!("{m} (no checkpoint: {e})"))
            }
            AncfError::Convergence(m) => {
                AncfError::Convergence(format!("{m} (no checkpoint: {e})"))
            }
            other => other,
        },
    }
}

/// What the system reports of an accepted state: energies and violation (the Newton count is
/// the driver's), and the full position and velocity handed to the observer.
#[derive(Debug, Clone)]
pub struct StateReport {
    /// The energies, work and violation of the state ([`StepInfo::newton_iterations`] is filled in
    /// by the driver).
    pub info: StepInfo,
    /// Full coordinates `e` (length `n_full`, the mesh's global layout).
    pub e: Vec<f64>,
    /// Full velocities `e'` (length `n_full`).
    pub ev: Vec<f64>,
}

/// The weights of the iteration matrix `c_M M + c_C C + c_K K` (`c_M = 1`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationCoefficients {
    /// Weight of the stiffness `K` (for generalized-alpha
    /// `beta h^2 (1 - alpha_f) / (1 - alpha_m)`).
    pub c_k: f64,
    /// Weight of the damping `C` (for generalized-alpha `gamma h (1 - alpha_f) / (1 - alpha_m)`).
    pub c_c: f64,
}

/// The second-order system an integrator sees. `n` unknowns `q`, `m` multipliers `lambda`.
///
/// The matrices it returns keep their pattern from call to call (the drivers analyse each
/// pattern once).
pub trait SecondOrderSystem {
    /// Number of unknowns.
    fn n(&self) -> usize;
    /// Number of nonlinear constraints (Lagrange multipliers); 0 for none.
    fn n_constraints(&self) -> usize {
        0
    }
    /// How to factorize the iteration matrix (for the `n_constraints() == 0` case; the augmented
    /// matrix is always factorized by LU).
    fn structure(&self) -> MatrixStructure;
    /// The constant mass matrix (n x n).
    fn mass(&self) -> &CscMatrix;
    /// `[M q'' + f(q, q', t) + G^T lambda; Phi(q, t)]` (length n + m).
    fn residual(
        &self,
        q: &[f64],
        v: &[f64],
        acc: &[f64],
        lambda: &[f64],
        t: f64,
    ) -> Result<Vec<f64>>;
    /// The iteration matrix `[[M + c_C C + c_K (K + H_lambda), G^T], [G, 0]]` at the state
    /// (without the constraint blocks when there are none), in a fixed pattern.
    fn iteration_matrix(
        &mut self,
        q: &[f64],
        v: &[f64],
        lambda: &[f64],
        t: f64,
        c: IterationCoefficients,
    ) -> Result<&CscMatrix>;
    /// `[[M, G^T], [G, 0]]` at (q, t), for the consistent start and the velocity projection
    /// (only called when there are constraints).
    fn constrained_mass(&mut self, _q: &[f64], _t: f64) -> Result<&CscMatrix> {
        Err(AncfError::input("the system has no nonlinear constraints"))
    }
    /// `Phi'(q, q', t) = G q' + Phi_t` (length m).
    fn constraint_velocity(&self, _q: &[f64], _v: &[f64], _t: f64) -> Result<Vec<f64>> {
        Ok(Vec::new())
    }
    /// The velocity terms `gamma` of `Phi'' = G q'' + gamma` (length m).
    fn constraint_acceleration_terms(&self, _q: &[f64], _v: &[f64], _t: f64) -> Result<Vec<f64>> {
        Ok(Vec::new())
    }
    /// Energies, work and violation at an accepted state reached by a step `h` (0 at the start;
    /// the running integrals of load work and dissipation advance by h).
    fn report(&self, q: &[f64], v: &[f64], t: f64, h: f64) -> Result<StateReport>;
    /// The group (mesh node, rigid body) of each unknown, for the Krylov solver's block
    /// preconditioner (`None`: point Jacobi). A system with multipliers may append one group
    /// per multiplier (length n + m, the saddle point's blocks): only then does it get the
    /// Krylov solver, and only when asked for ([`LinearSolverKind::Iterative`]).
    fn unknown_groups(&self) -> Option<Vec<u32>> {
        None
    }
    /// The running integrals the system keeps between reports (load work, dissipation), for a
    /// checkpoint.
    fn save_state(&self) -> crate::checkpoint::SystemState {
        crate::checkpoint::SystemState::default()
    }
    /// Continue from the integrals of [`SecondOrderSystem::save_state`].
    fn restore_state(&mut self, _state: &crate::checkpoint::SystemState) {}
}

/// Generalized-alpha parameters from the spectral radius (Chung & Hulbert 1993).
#[derive(Debug, Clone, Copy)]
pub struct Coeffs {
    /// `alpha_m = (2 rho - 1) / (rho + 1)`.
    pub am: f64,
    /// `alpha_f = rho / (rho + 1)`.
    pub af: f64,
    /// Newmark `gamma = 1/2 + alpha_f - alpha_m` (second-order accuracy).
    pub gamma: f64,
    /// Newmark `beta = (gamma + 1/2)^2 / 4` (unconditional stability).
    pub beta: f64,
}

impl Coeffs {
    /// The coefficients for spectral radius at infinite frequency `rho` in [0, 1] (1: no numerical
    /// dissipation, trapezoidal rule; 0: asymptotic annihilation).
    pub fn new(rho: f64) -> Self {
        let am = (2.0 * rho - 1.0) / (rho + 1.0);
        let af = rho / (rho + 1.0);
        let gamma = 0.5 + af - am;
        Self {
            am,
            af,
            gamma,
            beta: 0.25 * (gamma + 0.5) * (gamma + 0.5),
        }
    }
}

pub(crate) fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The report of an accepted state must be finite: a run that blows up stops with an error
/// instead of writing NaN.
fn check_finite(r: &StateReport) -> Result<()> {
    if !(r.info.kinetic.is_finite() && r.info.strain.is_finite()) {
        return Err(AncfError::Convergence(format!(
            "non-finite energy at t = {}",
            r.info.t
        )));
    }
    Ok(())
}
