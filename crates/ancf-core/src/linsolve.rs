//! The linear solver of the iteration matrix `c_M M + c_C C + c_K K`: the direct sparse
//! Cholesky / LU of [`crate::sparse::SparseLu`] for small and constrained systems, and
//! preconditioned Krylov methods (faer's conjugate gradients for the symmetric positive definite
//! matrix, BiCGStab for the fluid's non-symmetric one) for large meshes, where the direct
//! factorization of a 3D mesh costs like n^2 (fill like n^(4/3)).
//!
//! Why Krylov works here: in a dynamic step `c_M M` dominates (`c_K ~ beta h^2`), so the
//! iteration matrix is well conditioned and the iteration count hardly grows with the mesh
//! (measured, 1.2e6 Pa SVK cube, dt 1e-3, relative residual 1e-8, node-block Jacobi: 86, 75, 64
//! iterations on 4^3, 8^3, 12^3 bricks; point Jacobi needs 1.8x as many). The preconditioner is
//! node-block Jacobi: the reduced coordinates are grouped by the mesh node they mostly act on
//! (the largest entry of their column of `B`), and each group's diagonal block is inverted
//! once per assembly (12 x 12 for an ANCF node). Every product runs in a fixed order (gathered
//! row dot products, rows split over threads), so results do not depend on the thread count.
//!
//! Inexact Newton: the Krylov solve stops at a relative residual tied to the Newton tolerance
//! (`1e4 DynamicOptions::tolerance`, within [1e-10, 1e-6]), so the converged state equals the direct one to
//! the Newton tolerance (tests/iterative.rs).

use crate::error::{AncfError, Result};
use crate::sparse::{CscMatrix, SparseLu};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::bicgstab::{bicgstab, bicgstab_scratch, BicgParams};
use faer::matrix_free::conjugate_gradient::{
    conjugate_gradient, conjugate_gradient_scratch, CgParams,
};
use faer::matrix_free::{InitialGuessStatus, LinOp, Precond};
use faer::{MatMut, MatRef, Par};
use rayon::prelude::*;
use std::cell::Cell;

/// How the iteration matrix can be factorized (it lives with the solvers that use it; the
/// integrators re-export it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatrixStructure {
    /// Symmetric positive definite: sparse Cholesky (LU if a matrix turns out indefinite).
    SymmetricPositiveDefinite,
    /// Anything else (augmented saddle point systems, non-symmetric tangents): LU.
    General,
}

/// Which linear solver the implicit drivers use for the iteration matrix.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum LinearSolverKind {
    /// Direct below 30000 unknowns for a Newton matrix the run reuses (5000 for a matrix
    /// solved once) or with nonlinear constraints, Krylov above.
    #[default]
    Auto,
    /// Sparse Cholesky (symmetric positive definite) or LU.
    Direct,
    /// Preconditioned CG (symmetric positive definite) or BiCGStab (otherwise); a system with
    /// nonlinear constraints (a saddle point) gets BiCGStab only when its preconditioner groups
    /// cover the multipliers (the multibody system's do), else it stays direct.
    Iterative,
}

/// Unknowns from which `Auto` picks the Krylov solver for a matrix solved once (the initial
/// accelerations' mass matrix, a Newton matrix rebuilt every iteration). The crossover
/// measured on brick cubes (one iteration matrix, 2 threads): direct 11 ms vs 15 ms on 1200
/// DOF, 0.35 s vs 0.13 s on 7776 DOF; the direct solver keeps its edge (and its robustness
/// for stiff static-like steps) on the small meshes most scenes use.
pub const ITERATIVE_THRESHOLD: usize = 5000;

/// Unknowns from which `Auto` picks the Krylov solver for a Newton matrix the run reuses
/// (`reuse_jacobian`, the default: a factorization serves many solves). Measured on a 2-core
/// Ice Lake Xeon (2.6 GHz), 8^3 bricks (7776 / 7533 reduced DOF): Neo-Hookean solid 3.95 s
/// direct vs 21.6 s Krylov for 20 steps (one factorization, 89 solves: 21 ms against 222 ms
/// per solve), the sloshing fluid 4.28 s vs 16.0 s; on a water core in a soft sleeve (6186
/// DOF, k / E = 17) 22 s vs 257 s (52641 Krylov iterations); 12^3 bricks (24336 DOF): a
/// factorization 4.2 s and 1.4 GB, then 97 ms per solve against the Krylov's 369 ms (25
/// iterations), so the direct solver has paid for its factorization after 16 solves.
pub const ITERATIVE_THRESHOLD_REUSED: usize = 30_000;

impl LinearSolverKind {
    /// The name used in scene files and summaries.
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Direct => "direct",
            Self::Iterative => "iterative",
        }
    }

    /// The kind called `name` ("auto", "direct", "iterative"); an error naming the choices.
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "auto" => Ok(Self::Auto),
            "direct" => Ok(Self::Direct),
            "iterative" => Ok(Self::Iterative),
            other => Err(AncfError::input(format!(
                "linear_solver: {other:?} is not one of \"auto\", \"direct\", \"iterative\""
            ))),
        }
    }

    /// Whether a system of `n` unknowns (`constrained`: with multipliers in the matrix that
    /// the preconditioner's groups do not cover) gets the Krylov solver.
    /// `Auto` follows the environment variable `ANCF_LINEAR_SOLVER` (`direct` or `iterative`)
    /// when it is set, so a whole test suite can be rerun with either solver forced.
    pub fn uses_krylov(self, n: usize, constrained: bool) -> bool {
        self.krylov_above(n, constrained, ITERATIVE_THRESHOLD)
    }

    /// [`LinearSolverKind::uses_krylov`] for a Newton matrix whose factorization the run
    /// reuses: `Auto` stays direct up to [`ITERATIVE_THRESHOLD_REUSED`] unknowns.
    pub fn uses_krylov_reused(self, n: usize, constrained: bool) -> bool {
        self.krylov_above(n, constrained, ITERATIVE_THRESHOLD_REUSED)
    }

    fn krylov_above(self, n: usize, constrained: bool, threshold: usize) -> bool {
        !constrained
            && match self {
                Self::Auto => match std::env::var("ANCF_LINEAR_SOLVER").as_deref() {
                    Ok("iterative") => true,
                    Ok("direct") => false,
                    _ => n >= threshold,
                },
                Self::Direct => false,
                Self::Iterative => true,
            }
    }
}

/// Whether the Newton iteration matrices' Cholesky solves read the factor in f32: yes unless
/// the environment variable `ANCF_MIXED_PRECISION` is `0` (the A/B switch of the benchmarks).
fn mixed_precision() -> bool {
    std::env::var("ANCF_MIXED_PRECISION").as_deref() != Ok("0")
}

/// A factorized (direct) or preconditioned (Krylov) iteration matrix.
#[derive(Debug)]
#[allow(clippy::large_enum_variant)] // one per run: boxing the direct solver buys nothing
pub enum LinearSolver {
    /// Sparse Cholesky or LU factorization, solved by triangular substitution.
    Direct(SparseLu),
    /// Preconditioned CG or BiCGStab on the matrix with its node-block Jacobi preconditioner.
    Krylov(Box<Krylov>),
}

impl LinearSolver {
    /// A solver for matrices of `pattern`'s pattern. `groups[i]` is the group (mesh node) of
    /// unknown i for the block preconditioner (`None`: point Jacobi). A positive `tolerance`
    /// (a Newton iteration matrix's: the Newton tolerance) allows inexact solves: the Krylov
    /// solves' relative tolerance, and the supernodal Cholesky's mixed-precision solves
    /// ([`SparseLu::set_mixed_precision`]: exact to ~1e-7 cond(A), far below the modified
    /// Newton's own contraction; Newton converges on the exact residual). Zero: exact solves.
    pub fn new(
        pattern: &CscMatrix,
        structure: MatrixStructure,
        krylov: bool,
        groups: Option<&[u32]>,
        tolerance: f64,
    ) -> Result<Self> {
        if krylov {
            Ok(Self::Krylov(Box::new(Krylov::new(
                pattern, structure, groups, tolerance,
            )?)))
        } else {
            Ok(Self::Direct(match structure {
                MatrixStructure::SymmetricPositiveDefinite => {
                    let mut s = SparseLu::new_symmetric(pattern)?;
                    s.set_mixed_precision(tolerance > 0.0 && mixed_precision());
                    s
                }
                MatrixStructure::General => SparseLu::new(pattern)?,
            }))
        }
    }

    /// Numeric factorization (direct) or a new preconditioner and operator (Krylov) for `a`.
    pub fn factorize(&mut self, a: &CscMatrix) -> Result<()> {
        match self {
            Self::Direct(lu) => lu.factorize(a),
            Self::Krylov(k) => k.update(a),
        }
    }

    /// Solve in place; returns the Krylov iterations (0 for the direct solver).
    pub fn solve_in_place(&self, b: &mut [f64]) -> Result<usize> {
        match self {
            Self::Direct(lu) => lu.solve_in_place(b).map(|_| 0),
            Self::Krylov(k) => k.solve_in_place(b),
        }
    }

    /// A direct solver that factorizes by LU (not Cholesky).
    pub fn is_general_lu(&self) -> bool {
        matches!(self, Self::Direct(lu) if !lu.is_cholesky())
    }

    /// The direct solver's factor entries ([`SparseLu::factor_entries`]); None for Krylov or
    /// where unknown.
    pub fn factor_entries(&self) -> Option<usize> {
        match self {
            Self::Direct(lu) => lu.factor_entries(),
            Self::Krylov(_) => None,
        }
    }

    /// "direct" or "iterative".
    pub fn name(&self) -> &'static str {
        match self {
            Self::Direct(_) => "direct",
            Self::Krylov(_) => "iterative",
        }
    }
}

/// Krylov solver state: the matrix (rows gathered for the products), the block inverses.
pub struct Krylov {
    symmetric: bool,
    n: usize,
    /// The matrix by rows (CSC of the transpose; for a symmetric matrix the matrix itself).
    rows: CscMatrix,
    /// For a general matrix: `rows.values[k] = a.values[perm[k]]`.
    perm: Option<Vec<usize>>,
    /// Unknowns of each preconditioner block, and the blocks' inverses (row-major, `len^2`).
    blocks: Vec<Vec<usize>>,
    inverses: Vec<Vec<f64>>,
    rel_tolerance: f64,
    max_iterations: usize,
    mem: std::cell::RefCell<MemBuffer>,
    updated: Cell<bool>,
}

impl std::fmt::Debug for Krylov {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let method = if self.symmetric { "CG" } else { "BiCGStab" };
        write!(
            f,
            "Krylov({method}, n = {}, {} blocks)",
            self.n,
            self.blocks.len()
        )
    }
}

impl Krylov {
    fn new(
        pattern: &CscMatrix,
        structure: MatrixStructure,
        groups: Option<&[u32]>,
        tolerance: f64,
    ) -> Result<Self> {
        let n = pattern.nrows;
        if pattern.ncols != n {
            return Err(AncfError::Linear(
                "a Krylov solver needs a square matrix".into(),
            ));
        }
        let symmetric = structure == MatrixStructure::SymmetricPositiveDefinite;
        let (rows, perm) = if symmetric {
            (pattern.clone(), None)
        } else {
            let (t, p) = transpose_with_permutation(pattern);
            (t, Some(p))
        };
        let blocks = match groups {
            Some(g) if g.len() == n => {
                let mut by: std::collections::BTreeMap<u32, Vec<usize>> = Default::default();
                for (i, &k) in g.iter().enumerate() {
                    by.entry(k).or_default().push(i);
                }
                by.into_values().collect()
            }
            _ => (0..n).map(|i| vec![i]).collect(),
        };
        let op = RowOp { rows: &rows, n };
        let pre = IdentityOp { n };
        let scratch = if symmetric {
            conjugate_gradient_scratch(&pre, &op, 1, Par::Seq)
        } else {
            bicgstab_scratch(&pre, &pre, &op, 1, Par::Seq)
        };
        Ok(Self {
            symmetric,
            n,
            rows,
            perm,
            blocks,
            inverses: Vec::new(),
            // inexact Newton: each correction accurate to 1e-6 relative (1e4 x the Newton
            // tolerance when that is looser than 1e-10) is far below the modified Newton's own
            // contraction; the accepted state still meets the Newton tolerance
            rel_tolerance: (1e4 * tolerance).clamp(1e-10, 1e-6),
            // (typical: 40-90; a solve that needs thousands is better done directly)
            max_iterations: 2000,
            mem: std::cell::RefCell::new(MemBuffer::new(scratch.or(StackReq::EMPTY))),
            updated: Cell::new(false),
        })
    }

    fn update(&mut self, a: &CscMatrix) -> Result<()> {
        self.updated.set(false);
        a.check_finite()?;
        match &self.perm {
            None => self.rows.values.copy_from_slice(&a.values),
            Some(p) => {
                for (v, &k) in self.rows.values.iter_mut().zip(p) {
                    *v = a.values[k];
                }
            }
        }
        let rows = &self.rows;
        self.inverses = self
            .blocks
            .par_iter()
            .map(|b| block_inverse(rows, b))
            .collect::<Result<Vec<_>>>()?;
        self.updated.set(true);
        Ok(())
    }

    fn solve_in_place(&self, b: &mut [f64]) -> Result<usize> {
        if !self.updated.get() {
            return Err(AncfError::Linear(
                "solve before a successful preconditioner update".into(),
            ));
        }
        let n = self.n;
        let rhs = faer::Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        let mut x = faer::Mat::<f64>::zeros(n, 1);
        let op = RowOp {
            rows: &self.rows,
            n,
        };
        let pre = BlockJacobi {
            blocks: &self.blocks,
            inverses: &self.inverses,
            n,
        };
        let mut mem = self.mem.borrow_mut();
        let stack = MemStack::new(&mut mem);
        let (iterations, residual) = if self.symmetric {
            // (not `InitialGuessStatus::Zero`: faer 0.24.4's CG then leaves the residual
            // uninitialized; x = 0 with `MaybeNonZero` costs one product more)
            let p = CgParams {
                initial_guess: InitialGuessStatus::MaybeNonZero,
                rel_tolerance: self.rel_tolerance,
                max_iters: self.max_iterations,
                ..Default::default()
            };
            let info = conjugate_gradient(
                x.as_mut(),
                &pre,
                &op,
                rhs.as_ref(),
                p,
                |_| {},
                Par::Seq,
                stack,
            )
            .map_err(|e| krylov_failed("conjugate gradients", e))?;
            (info.iter_count, info.rel_residual)
        } else {
            let p = BicgParams {
                initial_guess: InitialGuessStatus::MaybeNonZero,
                rel_tolerance: self.rel_tolerance,
                max_iters: self.max_iterations,
                ..Default::default()
            };
            let id = IdentityOp { n };
            let info = bicgstab(
                x.as_mut(),
                &id,
                &pre,
                &op,
                rhs.as_ref(),
                p,
                |_| {},
                Par::Seq,
                stack,
            )
            .map_err(|e| krylov_failed("BiCGStab", e))?;
            (info.iter_count, info.rel_residual)
        };
        if !residual.is_finite() {
            return Err(AncfError::Linear(
                "the Krylov solve produced a non-finite residual".into(),
            ));
        }
        for (i, v) in b.iter_mut().enumerate() {
            *v = x[(i, 0)];
        }
        Ok(iterations)
    }
}

/// The transpose of `a` and, for each of its values, the index of the value in `a`.
fn transpose_with_permutation(a: &CscMatrix) -> (CscMatrix, Vec<usize>) {
    let mut count = vec![0usize; a.nrows + 1];
    for &r in &a.row_idx {
        count[r + 1] += 1;
    }
    for i in 0..a.nrows {
        count[i + 1] += count[i];
    }
    let col_ptr = count.clone();
    let mut next = count;
    let mut row_idx = vec![0; a.nnz()];
    let mut perm = vec![0; a.nnz()];
    for c in 0..a.ncols {
        for p in a.col_ptr[c]..a.col_ptr[c + 1] {
            let r = a.row_idx[p];
            row_idx[next[r]] = c;
            perm[next[r]] = p;
            next[r] += 1;
        }
    }
    let t = CscMatrix {
        nrows: a.ncols,
        ncols: a.nrows,
        col_ptr,
        row_idx,
        values: perm.iter().map(|&p| a.values[p]).collect(),
    };
    (t, perm)
}

/// The inverse of `a`'s principal block on `idx` (row-major), by Gauss-Jordan with partial
/// pivoting: the blocks are small (12 x 12 for an ANCF node).
fn block_inverse(a: &CscMatrix, idx: &[usize]) -> Result<Vec<f64>> {
    let w = idx.len();
    let mut m = vec![0.0; w * w];
    // `a` is stored by rows here (`rows`): column c of the storage is row c of the matrix
    for (li, &i) in idx.iter().enumerate() {
        for p in a.col_ptr[i]..a.col_ptr[i + 1] {
            if let Ok(lj) = idx.binary_search(&a.row_idx[p]) {
                m[li * w + lj] = a.values[p];
            }
        }
    }
    let mut inv = vec![0.0; w * w];
    for i in 0..w {
        inv[i * w + i] = 1.0;
    }
    for c in 0..w {
        let piv = (c..w)
            .max_by(|&x, &y| m[x * w + c].abs().total_cmp(&m[y * w + c].abs()))
            .unwrap_or(c);
        let d = m[piv * w + c];
        if !(d.abs() > 0.0) || !d.is_finite() {
            return Err(AncfError::Linear(format!(
                "the preconditioner block of unknowns {:?} is singular",
                &idx[..w.min(4)]
            )));
        }
        if piv != c {
            for k in 0..w {
                m.swap(piv * w + k, c * w + k);
                inv.swap(piv * w + k, c * w + k);
            }
        }
        for k in 0..w {
            m[c * w + k] /= d;
            inv[c * w + k] /= d;
        }
        for r in 0..w {
            if r != c {
                let f = m[r * w + c];
                if f != 0.0 {
                    for k in 0..w {
                        m[r * w + k] -= f * m[c * w + k];
                        inv[r * w + k] -= f * inv[c * w + k];
                    }
                }
            }
        }
    }
    Ok(inv)
}

/// The error of the Krylov method `method` that failed with `e`.
fn krylov_failed(method: &str, e: impl std::fmt::Debug) -> AncfError {
    AncfError::Linear(format!(
        "{method} failed on the iteration matrix ({e:?}); try linear_solver = \"direct\""
    ))
}

/// `y = A x` with A stored by rows: gathered dot products, rows split over threads (each row's
/// sum in a fixed order: the same bits whatever the thread count).
#[derive(Debug)]
struct RowOp<'a> {
    rows: &'a CscMatrix,
    n: usize,
}

fn col_slice<'a>(m: MatRef<'a, f64>) -> &'a [f64] {
    m.col(0)
        .try_as_col_major()
        .expect("faer passes contiguous columns")
        .as_slice()
}

fn col_slice_mut<'a>(m: MatMut<'a, f64>) -> &'a mut [f64] {
    m.col_mut(0)
        .try_as_col_major_mut()
        .expect("faer passes contiguous columns")
        .as_slice_mut()
}

/// The [`LinOp`] items the operators here share around their own `apply`: `n` x `n`, no
/// scratch, and real, so that `conj_apply` is `apply`.
macro_rules! square_real_op {
    () => {
        fn apply_scratch(&self, _: usize, _: Par) -> StackReq {
            StackReq::EMPTY
        }
        fn nrows(&self) -> usize {
            self.n
        }
        fn ncols(&self) -> usize {
            self.n
        }
        fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, p: Par, s: &mut MemStack) {
            self.apply(out, rhs, p, s)
        }
    };
}

impl LinOp<f64> for RowOp<'_> {
    square_real_op!();
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _: Par, _: &mut MemStack) {
        let (x, y) = (col_slice(rhs), col_slice_mut(out));
        let a = self.rows;
        y.par_chunks_mut(256).enumerate().for_each(|(k, chunk)| {
            for (j, yi) in chunk.iter_mut().enumerate() {
                let c = 256 * k + j;
                let (p0, p1) = (a.col_ptr[c], a.col_ptr[c + 1]);
                *yi = a.row_idx[p0..p1]
                    .iter()
                    .zip(&a.values[p0..p1])
                    .map(|(&r, &v)| v * x[r])
                    .sum();
            }
        });
    }
}

#[derive(Debug)]
struct IdentityOp {
    n: usize,
}

impl LinOp<f64> for IdentityOp {
    square_real_op!();
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _: Par, _: &mut MemStack) {
        col_slice_mut(out).copy_from_slice(col_slice(rhs));
    }
}

impl Precond<f64> for IdentityOp {
    fn apply_in_place_scratch(&self, _: usize, _: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn apply_in_place(&self, _: MatMut<'_, f64>, _: Par, _: &mut MemStack) {}
    fn conj_apply_in_place(&self, _: MatMut<'_, f64>, _: Par, _: &mut MemStack) {}
}

/// Node-block Jacobi: `z_b = D_b^-1 r_b` for every block b.
#[derive(Debug)]
struct BlockJacobi<'a> {
    blocks: &'a [Vec<usize>],
    inverses: &'a [Vec<f64>],
    n: usize,
}

impl LinOp<f64> for BlockJacobi<'_> {
    square_real_op!();
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _: Par, _: &mut MemStack) {
        let (x, y) = (col_slice(rhs), col_slice_mut(out));
        for (b, inv) in self.blocks.iter().zip(self.inverses) {
            let w = b.len();
            for (li, &i) in b.iter().enumerate() {
                y[i] = b
                    .iter()
                    .enumerate()
                    .map(|(lj, &j)| inv[li * w + lj] * x[j])
                    .sum();
            }
        }
    }
}

impl Precond<f64> for BlockJacobi<'_> {}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small SPD (and a non-symmetric) tridiagonal-block matrix: Krylov equals a dense solve.
    fn matrix(n: usize, skew: f64) -> CscMatrix {
        CscMatrix::square_from_columns(n, |c| {
            (c.saturating_sub(1)..(c + 2).min(n))
                .map(|r| {
                    let v = if r == c {
                        4.0 + (c % 3) as f64
                    } else if r < c {
                        -1.0 + skew
                    } else {
                        -1.0 - skew
                    };
                    (r, v)
                })
                .collect()
        })
    }

    #[test]
    fn krylov_solves_match_the_direct_ones() {
        for (skew, structure) in [
            (0.0, MatrixStructure::SymmetricPositiveDefinite),
            (0.3, MatrixStructure::General),
        ] {
            let a = matrix(40, skew);
            let groups: Vec<u32> = (0..40).map(|i| i / 4).collect();
            let b: Vec<f64> = (0..40).map(|i| (i as f64).sin()).collect();
            let mut d = LinearSolver::new(&a, structure, false, None, 1e-10).unwrap();
            d.factorize(&a).unwrap();
            let mut xd = b.clone();
            d.solve_in_place(&mut xd).unwrap();
            for g in [None, Some(&groups[..])] {
                let mut k = LinearSolver::new(&a, structure, true, g, 1e-14).unwrap();
                k.factorize(&a).unwrap();
                let mut xk = b.clone();
                let its = k.solve_in_place(&mut xk).unwrap();
                assert!(its > 0 && its < 40, "{its} iterations");
                let err = xk
                    .iter()
                    .zip(&xd)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(err < 1e-9, "{structure:?} {g:?}: {err:e}");
            }
        }
    }

    #[test]
    fn a_singular_block_is_an_error() {
        let mut a = matrix(8, 0.0);
        a.values.iter_mut().for_each(|v| *v = 0.0);
        let mut k = LinearSolver::new(
            &a,
            MatrixStructure::SymmetricPositiveDefinite,
            true,
            None,
            1e-8,
        )
        .unwrap();
        let e = k.factorize(&a).unwrap_err().to_string();
        assert!(e.contains("singular"), "{e}");
    }
}
