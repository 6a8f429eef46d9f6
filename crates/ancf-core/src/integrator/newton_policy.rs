//! The Newton policy of the implicit integrators (docs/design.md's modified Newton): when to
//! rebuild the iteration matrix and when to stop, from the contraction rate of the corrections
//! and a deterministic cost model. Within a step the matrix is rebuilt when finishing the step
//! on it costs more than a fresh one ([`NewtonPolicy::refresh`]); across steps when its last
//! step cost more than its average step, the assembly included ([`NewtonPolicy::renew`]): a
//! fresh matrix serves the steps after it too, which the one-step comparison does not see (it
//! kept a matrix at 10 iterations a step for the whole pendulum run).

/// What the Newton policy weighs, in one unit (about nanoseconds of one core of the 2.6 GHz
/// Xeon it was calibrated on; only the ratio matters): an iteration (a residual and a
/// solve) and a fresh iteration matrix (assembly and factorization). Estimated from counts,
/// never from measured times: the decisions, and so the iterates, must be the same for any
/// thread count, machine load and on a resumed run (bitwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostModel {
    /// A residual and a solve with the factorized matrix.
    pub iteration: f64,
    /// An assembly of the iteration matrix and its factorization.
    pub refresh: f64,
}

impl CostModel {
    /// Fixed work of a residual (the expansion of the reduced state, the passes over the
    /// elements and the reduction of the forces: measured about 20 us on the two-brick
    /// pendulum, twice its per-entry work).
    const RESIDUAL_FIXED: f64 = 2e4;
    /// Work per stored entry of the iteration matrix for a residual (the element forces scale
    /// with the element blocks the pattern holds).
    const RESIDUAL_PER_ENTRY: f64 = 1.5;
    /// Work per stored entry for an assembly (the element tangents: about 23 residuals).
    const ASSEMBLY_PER_ENTRY: f64 = 35.0;
    /// Work per factor entry for a solve (a multiply-add each way, memory bound).
    const SOLVE_PER_FACTOR_ENTRY: f64 = 1.4;
    /// Work per factor entry of a factorization (the supernodes of these meshes are narrow:
    /// their time follows the factor's size more than its flops).
    const FACTOR_PER_ENTRY: f64 = 18.0;
    /// Work per flop of the factorization (dense kernels: fast; what dominates on the large
    /// meshes, whose supernodes are wide).
    const FACTOR_PER_FLOP: f64 = 0.02;

    /// The model of an `n` x `n` iteration matrix with `nnz` stored entries whose factor has
    /// `factor` entries (None: the sparse LU or Krylov, taken as 8 `nnz`). The factorization's
    /// flops are taken as `factor^2 / n` (exact for columns of equal count, a lower bound
    /// otherwise).
    ///
    /// Calibrated (issue 22) on the time split of runs on an Intel Xeon @ 2.60 GHz (a unit is
    /// about a nanosecond there), against the measured ratio refresh / iteration: the falling
    /// cantilevers 32x1x1 (model 19, measured 22) and 6x6x6 (22, 18-19), the 6x6x6 sloshing
    /// tank (22, 20) and the two-brick pendulum (13, 9-15; with curvature conditions 12,
    /// 18-27: their reduction of the tangent is not in the counts). The previous constants
    /// (3, 100, 2, 0.1 per flop, no per-entry factorization) gave 21-31, a refresh too dear on
    /// the large meshes.
    pub fn new(n: usize, nnz: usize, factor: Option<usize>) -> Self {
        let (n, nnz) = (n.max(1) as f64, nnz as f64);
        let factor = factor.map_or(8.0 * nnz, |f| f as f64);
        Self {
            iteration: Self::RESIDUAL_FIXED
                + Self::RESIDUAL_PER_ENTRY * nnz
                + Self::SOLVE_PER_FACTOR_ENTRY * factor,
            refresh: Self::ASSEMBLY_PER_ENTRY * nnz
                + Self::FACTOR_PER_ENTRY * factor
                + Self::FACTOR_PER_FLOP * factor * factor / n,
        }
    }
}

/// The steps and iterations so far on the current iteration matrix (since its assembly).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MatrixCycle {
    /// Accepted steps finished on it.
    pub steps: usize,
    /// Their iterations on it.
    pub iterations: usize,
}

/// The decisions of modified Newton (SUNDIALS-like): when to rebuild the iteration matrix and
/// when to stop, from the contraction rate `theta = |d_k| / |d_k-1|` of the corrections on one
/// matrix and a [`CostModel`].
#[derive(Debug, Clone, Copy)]
pub struct NewtonPolicy {
    /// The costs weighed.
    pub costs: CostModel,
    /// The contraction rate a fresh matrix is expected to reach.
    pub fresh_rate: f64,
}

impl NewtonPolicy {
    /// A matrix whose corrections shrink slower than this is rebuilt (it needs 22 iterations
    /// per decade).
    pub const RATE_MAX: f64 = 0.9;
    /// What a fresh matrix is expected to reach before one was observed.
    pub const FRESH_RATE_PRIOR: f64 = 0.1;
    /// The relative change of `c_K` a factorized matrix is kept across. The steps of a run on
    /// the grid `t = k dt` differ in their last bits (`k dt - (k - 1) dt`: 472 of 1000 steps
    /// change at dt = 5e-3), which an exact comparison took for a new step size: a
    /// refactorization every other step. A change by `delta` moves the matrix `M + c_K K` by
    /// at most `delta` relative, i.e. adds at most about `delta` to the contraction rate, which
    /// the rate test watches anyway; halved or doubled steps (rejections) still refactorize.
    pub const CK_CHANGE_MAX: f64 = 0.1;

    /// The A/B switch of the benchmarks: `ANCF_NEWTON_POLICY=legacy` runs the rules before
    /// the policy (a new matrix when a correction did not halve or `c_K` changed at all, the
    /// stop on the last correction alone).
    pub fn legacy() -> bool {
        static LEGACY: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *LEGACY.get_or_init(|| std::env::var("ANCF_NEWTON_POLICY").as_deref() == Ok("legacy"))
    }

    /// Whether a matrix assembled with `c_K = old` serves a step with `c_K = new`.
    pub fn same_matrix(old: f64, new: f64) -> bool {
        (new / old - 1.0).abs() <= Self::CK_CHANGE_MAX
    }

    /// Iterations for corrections from `from` down to `to` at the rate `rate` (< 1).
    pub fn iterations(rate: f64, from: f64, to: f64) -> f64 {
        if from <= to {
            0.0
        } else {
            ((to / from).ln() / rate.max(1e-12).ln()).ceil()
        }
    }

    /// The estimated error of the iterate after the correction of size `d` (in the stopping
    /// test's units) at the rate `theta` (None: the first correction on its matrix):
    /// `d max(1, theta / (1 - theta))`, the geometric series of the corrections still to come,
    /// and never less than the correction itself (the plain test of a fresh matrix's
    /// quadratic convergence).
    pub fn error_estimate(d: f64, theta: Option<f64>) -> f64 {
        match theta {
            Some(th) if th < 1.0 => d * (th / (1.0 - th)).max(1.0),
            Some(_) => f64::INFINITY,
            None => d,
        }
    }

    /// Whether to rebuild the matrix for the next iteration, after a correction of size `d`
    /// (the test's units) at the rate `theta` on the current matrix, with `left` iterations
    /// left in the step and `target` the tolerance: when the corrections stopped contracting
    /// (theta >= [`NewtonPolicy::RATE_MAX`]), when the stale matrix would not finish within
    /// `left`, or when finishing with it costs more than a fresh matrix and its iterations (its
    /// first correction the remaining error `d theta / (1 - theta)`, then at `fresh_rate`).
    pub fn refresh(&self, d: f64, theta: Option<f64>, left: usize, target: f64) -> bool {
        let Some(th) = theta else {
            return false;
        };
        if th >= Self::RATE_MAX {
            return true;
        }
        let stale = Self::iterations(th, d, target);
        if stale > left as f64 {
            return true;
        }
        let fresh = 1.0 + Self::iterations(self.fresh_rate, d * th / (1.0 - th), target);
        stale * self.costs.iteration > self.costs.refresh + fresh * self.costs.iteration
    }

    /// Whether the next step starts on a fresh matrix, after an accepted step that took `step`
    /// iterations on the current one, which had served `cycle` before it: the replacement rule
    /// of a deteriorating asset (the matrix's steps cost more iterations as the state leaves
    /// the one it was assembled at), renew when the last step cost more than the average step
    /// of the matrix's life so far, its assembly included:
    /// `step I >= (R + cycle.iterations I) / cycle.steps` (the age that minimizes the average
    /// cost per step when the iterations per step grow with the age).
    pub fn renew(&self, step: usize, cycle: MatrixCycle) -> bool {
        let c = &self.costs;
        cycle.steps > 0
            && step as f64 * c.iteration * cycle.steps as f64
                >= c.refresh + cycle.iterations as f64 * c.iteration
    }
}
