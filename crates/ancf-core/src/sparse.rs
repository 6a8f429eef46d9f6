//! Compressed sparse column matrices, the node-block pattern of a mesh, and a sparse LU whose
//! symbolic analysis is done once per pattern (faer).
//!
//! Pattern: node J's `dpn` columns all hold the rows of every node sharing an element with J
//! (including J), `dpn` consecutive rows per neighbour, neighbours in increasing order. So an
//! entry's position is `col_ptr[col] + dpn * rank(node_row in nbrs(node_col)) + local_row`, and
//! the assembly only needs the rank per element node pair (64 numbers for a brick).

mod symmetric;
pub use symmetric::SymmetricProduct;

use crate::error::{AncfError, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, NumericLu, SymbolicLu};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{MatMut, Par};

/// A square or rectangular CSC matrix with sorted row indices.
#[derive(Debug, Clone, PartialEq)]
pub struct CscMatrix {
    /// Number of rows.
    pub nrows: usize,
    /// Number of columns.
    pub ncols: usize,
    /// Start of each column in `row_idx` / `values` (length `ncols + 1`, last entry `nnz`).
    pub col_ptr: Vec<usize>,
    /// Row index of each stored entry, increasing within a column.
    pub row_idx: Vec<usize>,
    /// Value of each stored entry.
    pub values: Vec<f64>,
}

impl CscMatrix {
    /// The block-diagonal matrix of `blocks` (each block's entries contiguous in the values,
    /// in the blocks' order).
    pub fn block_diagonal(blocks: &[&CscMatrix]) -> CscMatrix {
        let mut m = CscMatrix {
            nrows: 0,
            ncols: 0,
            col_ptr: vec![0],
            row_idx: Vec::new(),
            values: Vec::new(),
        };
        for b in blocks {
            let (r0, nnz0) = (m.nrows, m.row_idx.len());
            m.col_ptr.extend(b.col_ptr[1..].iter().map(|&c| c + nnz0));
            m.row_idx.extend(b.row_idx.iter().map(|&r| r + r0));
            m.values.extend_from_slice(&b.values);
            m.nrows += b.nrows;
            m.ncols += b.ncols;
        }
        m
    }

    /// The pattern with the entries `extra` (row, column) added where it has none (zero values;
    /// the stored entries keep theirs).
    pub fn with_entries(&self, extra: &[(usize, usize)]) -> CscMatrix {
        let mut add: Vec<Vec<usize>> = vec![Vec::new(); self.ncols];
        for &(r, c) in extra {
            if self.position(r, c).is_none() {
                add[c].push(r);
            }
        }
        let mut out = CscMatrix {
            nrows: self.nrows,
            ncols: self.ncols,
            col_ptr: Vec::with_capacity(self.ncols + 1),
            row_idx: Vec::with_capacity(self.nnz() + extra.len()),
            values: Vec::with_capacity(self.nnz() + extra.len()),
        };
        out.col_ptr.push(0);
        for (c, rows) in add.iter_mut().enumerate() {
            rows.sort_unstable();
            rows.dedup();
            let (p0, p1) = (self.col_ptr[c], self.col_ptr[c + 1]);
            let mut entries: Vec<(usize, f64)> = (p0..p1)
                .map(|p| (self.row_idx[p], self.values[p]))
                .chain(rows.iter().map(|&r| (r, 0.0)))
                .collect();
            entries.sort_unstable_by_key(|e| e.0);
            for (r, v) in entries {
                out.row_idx.push(r);
                out.values.push(v);
            }
            out.col_ptr.push(out.row_idx.len());
        }
        out
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// `y = A x`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.nrows];
        for c in 0..self.ncols {
            let xc = x[c];
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                y[self.row_idx[p]] += self.values[p] * xc;
            }
        }
        y
    }

    /// `y = A x` for a structurally and numerically symmetric A: column j of A is row j, so each
    /// entry is a gathered dot product (no scattered writes; faster than [`CscMatrix::mul_vec`]).
    /// Large matrices split their rows over the threads (each entry's sum in the same order:
    /// the same bits whatever the thread count).
    pub fn mul_vec_symmetric(&self, x: &[f64]) -> Vec<f64> {
        use rayon::prelude::*;
        assert_eq!(
            self.nrows, self.ncols,
            "mul_vec_symmetric needs a square matrix"
        );
        // four partial sums per entry (a fixed order: the sum is not one latency-bound chain)
        let row = |c: usize| -> f64 {
            let (p0, p1) = (self.col_ptr[c], self.col_ptr[c + 1]);
            let (ri, vi) = (&self.row_idx[p0..p1], &self.values[p0..p1]);
            let (rc, vc) = (ri.chunks_exact(4), vi.chunks_exact(4));
            let (rr, vr) = (rc.remainder(), vc.remainder());
            let mut acc = [0.0f64; 4];
            for (r, v) in rc.zip(vc) {
                for k in 0..4 {
                    acc[k] += v[k] * x[r[k]];
                }
            }
            let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
            for (r, v) in rr.iter().zip(vr) {
                s += v * x[*r];
            }
            s
        };
        if self.nnz() < symmetric::PARALLEL_NNZ || rayon::current_num_threads() == 1 {
            return (0..self.ncols).map(row).collect();
        }
        let mut y = vec![0.0; self.ncols];
        y.par_chunks_mut(512).enumerate().for_each(|(k, chunk)| {
            for (j, yj) in chunk.iter_mut().enumerate() {
                *yj = row(512 * k + j);
            }
        });
        y
    }

    /// An error naming the first non-finite stored value (before a factorization).
    pub fn check_finite(&self) -> Result<()> {
        match self.values.iter().position(|v| !v.is_finite()) {
            Some(i) => Err(AncfError::Linear(format!(
                "the matrix has a non-finite entry (value {i} = {})",
                self.values[i]
            ))),
            None => Ok(()),
        }
    }

    /// Dense copy (tests, small problems).
    pub fn to_dense(&self) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; self.ncols]; self.nrows];
        for c in 0..self.ncols {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                d[self.row_idx[p]][c] += self.values[p];
            }
        }
        d
    }

    /// Position of entry (r, c) in `values`, if stored.
    pub fn position(&self, r: usize, c: usize) -> Option<usize> {
        let rows = &self.row_idx[self.col_ptr[c]..self.col_ptr[c + 1]];
        rows.binary_search(&r).ok().map(|p| p + self.col_ptr[c])
    }

    /// The same matrix without its stored zeros (for products; patterns shared with other
    /// matrices keep them).
    pub fn compact(&self) -> CscMatrix {
        let mut col_ptr = Vec::with_capacity(self.ncols + 1);
        col_ptr.push(0);
        let mut row_idx = Vec::new();
        let mut values = Vec::new();
        for c in 0..self.ncols {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                if self.values[p] != 0.0 {
                    row_idx.push(self.row_idx[p]);
                    values.push(self.values[p]);
                }
            }
            col_ptr.push(row_idx.len());
        }
        CscMatrix {
            nrows: self.nrows,
            ncols: self.ncols,
            col_ptr,
            row_idx,
            values,
        }
    }

    /// Transpose.
    pub fn transpose(&self) -> CscMatrix {
        let mut count = vec![0usize; self.nrows + 1];
        for &r in &self.row_idx {
            count[r + 1] += 1;
        }
        for i in 0..self.nrows {
            count[i + 1] += count[i];
        }
        let mut next = count.clone();
        let mut row_idx = vec![0; self.nnz()];
        let mut values = vec![0.0; self.nnz()];
        for c in 0..self.ncols {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                let r = self.row_idx[p];
                let q = next[r];
                next[r] += 1;
                row_idx[q] = c;
                values[q] = self.values[p];
            }
        }
        CscMatrix {
            nrows: self.ncols,
            ncols: self.nrows,
            col_ptr: count,
            row_idx,
            values,
        }
    }

    /// `self * other` (Gustavson, sorted rows; structural zeros kept so the pattern depends only
    /// on the operands' patterns).
    pub fn matmul(&self, other: &CscMatrix) -> CscMatrix {
        assert_eq!(self.ncols, other.nrows, "matmul: inner dimensions differ");
        let mut col_ptr = Vec::with_capacity(other.ncols + 1);
        col_ptr.push(0);
        let mut row_idx = Vec::new();
        let mut values = Vec::new();
        let mut acc = vec![0.0; self.nrows];
        let mut mark = vec![usize::MAX; self.nrows];
        let mut rows: Vec<usize> = Vec::new();
        for j in 0..other.ncols {
            rows.clear();
            for p in other.col_ptr[j]..other.col_ptr[j + 1] {
                let (k, bv) = (other.row_idx[p], other.values[p]);
                for q in self.col_ptr[k]..self.col_ptr[k + 1] {
                    let i = self.row_idx[q];
                    if mark[i] != j {
                        mark[i] = j;
                        acc[i] = 0.0;
                        rows.push(i);
                    }
                    acc[i] += self.values[q] * bv;
                }
            }
            rows.sort_unstable();
            for &i in &rows {
                row_idx.push(i);
                values.push(acc[i]);
            }
            col_ptr.push(row_idx.len());
        }
        CscMatrix {
            nrows: self.nrows,
            ncols: other.ncols,
            col_ptr,
            row_idx,
            values,
        }
    }

    /// faer view.
    pub fn as_faer(&self) -> SparseColMatRef<'_, usize, f64> {
        self.as_faer_with(&self.values)
    }

    /// faer view of this pattern with other `values` (the f32 ones of a mixed-precision
    /// factorization), one per stored entry.
    fn as_faer_with<'a, T>(&'a self, values: &'a [T]) -> SparseColMatRef<'a, usize, T> {
        SparseColMatRef::new(self.symbolic(), values)
    }

    /// faer view of the pattern alone.
    fn symbolic(&self) -> SymbolicSparseColMatRef<'_, usize> {
        SymbolicSparseColMatRef::new_checked(
            self.nrows,
            self.ncols,
            &self.col_ptr,
            None,
            &self.row_idx,
        )
    }

    /// The submatrix of the rows and columns in `keep` (sorted), with a map from its values to
    /// this matrix's, so later values can be gathered without searching.
    pub fn principal_submatrix(&self, keep: &[usize]) -> (CscMatrix, Vec<usize>) {
        let mut new_index = vec![usize::MAX; self.nrows];
        for (i, &k) in keep.iter().enumerate() {
            new_index[k] = i;
        }
        let mut col_ptr = Vec::with_capacity(keep.len() + 1);
        let mut row_idx = Vec::new();
        let mut src = Vec::new();
        col_ptr.push(0);
        for &c in keep {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                let r = new_index[self.row_idx[p]];
                if r != usize::MAX {
                    row_idx.push(r);
                    src.push(p);
                }
            }
            col_ptr.push(row_idx.len());
        }
        let values = src.iter().map(|&p| self.values[p]).collect();
        (
            CscMatrix {
                nrows: keep.len(),
                ncols: keep.len(),
                col_ptr,
                row_idx,
                values,
            },
            src,
        )
    }
}

/// The node-block sparsity pattern of a mesh and the per-element neighbour ranks.
#[derive(Debug, Clone)]
pub struct BlockPattern {
    /// Coordinates per node (the size of a node block).
    pub dpn: usize,
    /// The pattern as a matrix (values zero), `n_nodes * dpn` square.
    pub matrix: CscMatrix,
    /// `ranks[e * npe * npe + A * npe + B]`: rank of node(A) in the neighbour list of node(B).
    pub ranks: Vec<u32>,
    /// Nodes per element.
    pub npe: usize,
}

impl BlockPattern {
    /// Pattern of a mesh with `n_nodes` nodes, `dpn` DOF per node and flat connectivity `conn`.
    pub fn new(n_nodes: usize, dpn: usize, npe: usize, conn: &[usize]) -> Self {
        let mut nbrs: Vec<Vec<usize>> = vec![Vec::new(); n_nodes];
        for el in conn.chunks(npe) {
            for &b in el {
                nbrs[b].extend_from_slice(el);
            }
        }
        for l in nbrs.iter_mut() {
            l.sort_unstable();
            l.dedup();
        }
        let n = n_nodes * dpn;
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0usize);
        let mut row_idx = Vec::new();
        for l in &nbrs {
            for _ in 0..dpn {
                for &i in l {
                    row_idx.extend(i * dpn..(i + 1) * dpn);
                }
                col_ptr.push(row_idx.len());
            }
        }
        let mut ranks = Vec::with_capacity(conn.len() * npe);
        for el in conn.chunks(npe) {
            for &a in el {
                for &b in el {
                    let r = nbrs[b].binary_search(&a).expect("neighbour present");
                    ranks.push(r as u32);
                }
            }
        }
        let values = vec![0.0; row_idx.len()];
        let matrix = CscMatrix {
            nrows: n,
            ncols: n,
            col_ptr,
            row_idx,
            values,
        };
        // ranks were pushed as [A][B] with A outer: rank of A in nbrs(B).
        Self {
            dpn,
            matrix,
            ranks,
            npe,
        }
    }

    /// Position in `values` of (global row of node `na` local row `r`, global column `col`) given
    /// the rank of `na` in the neighbours of the column's node.
    #[inline]
    pub fn pos(&self, col: usize, rank: u32, r: usize) -> usize {
        self.matrix.col_ptr[col] + self.dpn * rank as usize + r
    }
}

/// LU with the symbolic analysis computed once per pattern and the numeric factorization redone
/// per matrix. Sparse (faer's supernodal/simplicial LU) for large sparse matrices; a dense
/// partial-pivoting LU (faer) for small or dense ones, e.g. reduced systems whose null-space basis
/// couples everything, where the sparse machinery only costs. faer runs sequentially here: it is
/// called outside the rayon element loops, and sequential factorizations keep results
/// independent of the thread count.
pub struct SparseLu {
    kind: LuKind,
    n: usize,
    factored: bool,
}

enum LuKind {
    Sparse {
        symbolic: SymbolicLu<usize>,
        numeric: NumericLu<usize, f64>,
        /// Scratch of the solves, allocated once (solves run every Newton iteration).
        solve_mem: std::cell::RefCell<MemBuffer>,
    },
    Dense {
        lu: Option<faer::linalg::solvers::PartialPivLu<f64>>,
    },
    /// Sparse Cholesky (AMD ordering) of a symmetric matrix; becomes `Sparse` LU the first
    /// time a matrix is not positive definite.
    Cholesky {
        symbolic: SymbolicCholesky<usize>,
        values: Vec<f64>,
        solve_mem: std::cell::RefCell<MemBuffer>,
        /// The solves split over the elimination tree (None: faer's solve, a simplicial
        /// factor).
        plan: Option<crate::supernodal::SupernodalSolve>,
        /// The factor rounded to f32 for the split solves ([`SparseLu::set_mixed_precision`]).
        single: Option<Vec<f32>>,
    },
}

/// The supernodal Cholesky factorization of `a` (upper triangle) in f32 into `low` (faer's
/// layout for `symbolic`, as the f64 one); false when it fails (not positive definite in f32).
fn factorize_f32(symbolic: &SymbolicCholesky<usize>, a: &CscMatrix, low: &mut [f32]) -> bool {
    let v32: Vec<f32> = a.values.iter().map(|&v| v as f32).collect();
    let a32 = a.as_faer_with(&v32);
    let mut mem =
        MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<f32>(Par::Seq, Default::default()));
    symbolic
        .factorize_numeric_llt(
            low,
            a32,
            faer::Side::Upper,
            LltRegularization::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .is_ok()
}

impl std::fmt::Debug for SparseLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let k = match self.kind {
            LuKind::Sparse { .. } => "sparse",
            LuKind::Dense { .. } => "dense",
            LuKind::Cholesky { .. } => "sparse Cholesky",
        };
        write!(f, "SparseLu(n = {}, {k})", self.n)
    }
}

impl SparseLu {
    /// Analysis of `pattern` (values ignored): dense when n <= 300 or more than 20% is stored.
    pub fn new(pattern: &CscMatrix) -> Result<Self> {
        if pattern.nrows != pattern.ncols {
            return Err(AncfError::Linear("LU needs a square matrix".into()));
        }
        faer::set_global_parallelism(Par::Seq);
        let n = pattern.nrows;
        let kind = if Self::is_dense(pattern) {
            LuKind::Dense { lu: None }
        } else {
            let symbolic = factorize_symbolic_lu(pattern.symbolic(), Default::default())
                .map_err(|e| AncfError::Linear(format!("symbolic LU failed: {e:?}")))?;
            let solve_mem = std::cell::RefCell::new(MemBuffer::new(
                symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
            ));
            LuKind::Sparse {
                symbolic,
                numeric: NumericLu::new(),
                solve_mem,
            }
        };
        Ok(Self {
            kind,
            n,
            factored: false,
        })
    }

    /// Like [`SparseLu::new`] for a symmetric pattern whose matrices are expected to be positive
    /// definite (mass matrices, `M + c_K K` of the reduced equations of motion): a sparse
    /// Cholesky with the AMD ordering, about half the work and fill of the LU; a matrix that is
    /// not positive definite switches the solver to LU for good (same results, slower).
    pub fn new_symmetric(pattern: &CscMatrix) -> Result<Self> {
        if pattern.nrows != pattern.ncols || Self::is_dense(pattern) {
            return Self::new(pattern);
        }
        faer::set_global_parallelism(Par::Seq);
        {
            let n = pattern.nrows;
            let symbolic = factorize_symbolic_cholesky(
                pattern.symbolic(),
                faer::Side::Upper,
                SymmetricOrdering::Amd,
                // supernodal always: faer's flop-ratio heuristic picks the simplicial
                // factorization for the banded systems of slender bars, whose solves are then
                // 20% slower than the LU's; the supernodal one halves the time of both
                CholeskySymbolicParams {
                    supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                    ..Default::default()
                },
            )
            .map_err(|e| AncfError::Linear(format!("symbolic Cholesky failed: {e:?}")))?;
            let solve_mem = std::cell::RefCell::new(MemBuffer::new(
                symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
            ));
            Ok(Self {
                kind: LuKind::Cholesky {
                    values: vec![0.0; symbolic.len_val()],
                    plan: crate::supernodal::SupernodalSolve::new(&symbolic),
                    single: None,
                    symbolic,
                    solve_mem,
                },
                n,
                factored: false,
            })
        }
    }

    /// Whether the matrices are factorized by Cholesky (false: LU, dense or sparse; a
    /// [`SparseLu::new_symmetric`] solver that met a matrix not positive definite is LU).
    pub fn is_cholesky(&self) -> bool {
        matches!(self.kind, LuKind::Cholesky { .. })
    }

    /// The stored entries of the factor, where the analysis knows them: `L` of the sparse
    /// Cholesky (supernodal, with its padding), `n^2` for the dense LU; None for the sparse LU
    /// (its fill is known only after the pivoting). For cost models (the Newton policy).
    pub fn factor_entries(&self) -> Option<usize> {
        match &self.kind {
            LuKind::Cholesky { symbolic, .. } => Some(symbolic.len_val()),
            LuKind::Dense { .. } => Some(self.n * self.n),
            LuKind::Sparse { .. } => None,
        }
    }

    /// Mixed-precision solves (a supernodal Cholesky only; the others ignore it): the solves
    /// read an f32 factor, half the memory traffic of the f64 one, the arithmetic staying f64,
    /// and the factorization runs in f32 (a third less time on the 6^3 tank's iteration
    /// matrices, the same Newton counts; one that fails in f32 is made in f64 and rounded). A
    /// solve is then exact to about `cond(A) 6e-8` relative, like an inexact Krylov solve:
    /// right for the corrections of a Newton iteration, which converges on the exact residual,
    /// not for a one-off solve that must be exact.
    pub fn set_mixed_precision(&mut self, on: bool) {
        if let LuKind::Cholesky {
            values,
            single,
            plan: Some(_),
            ..
        } = &mut self.kind
        {
            *single = on.then(|| values.iter().map(|&v| v as f32).collect());
        }
    }

    /// The number of independent tasks (subtrees of the elimination tree, solved in parallel)
    /// of the triangular solves of a supernodal Cholesky factor; 0 for the other kinds.
    pub fn split_tasks(&self) -> usize {
        match &self.kind {
            LuKind::Cholesky { plan: Some(p), .. } => p.n_tasks(),
            _ => 0,
        }
    }

    /// The dense path: n <= 300 or more than 20% of the entries stored.
    fn is_dense(pattern: &CscMatrix) -> bool {
        let n = pattern.nrows;
        n <= 300 || (pattern.nnz() as f64) > 0.2 * (n as f64) * (n as f64)
    }

    /// Numeric factorization of `a` (same pattern as at construction).
    pub fn factorize(&mut self, a: &CscMatrix) -> Result<()> {
        debug_assert_eq!(a.nrows, self.n);
        self.factored = false;
        a.check_finite()?;
        if let LuKind::Cholesky {
            symbolic,
            values,
            single,
            ..
        } = &mut self.kind
        {
            // mixed precision: the factorization itself in f32 (the solves read an f32 factor
            // anyway); one that fails there (not positive definite in f32) is made in f64
            if let Some(low) = single.as_mut() {
                if factorize_f32(symbolic, a, low) {
                    self.factored = true;
                    return Ok(());
                }
            }
            let mut mem = MemBuffer::new(
                symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
            );
            let ok = symbolic
                .factorize_numeric_llt(
                    values,
                    a.as_faer(),
                    faer::Side::Upper,
                    LltRegularization::default(),
                    Par::Seq,
                    MemStack::new(&mut mem),
                    Default::default(),
                )
                .is_ok();
            if ok {
                if let Some(low) = single {
                    for (l, v) in low.iter_mut().zip(values.iter()) {
                        *l = *v as f32;
                    }
                }
                self.factored = true;
                return Ok(());
            }
            // not positive definite: LU from now on
            *self = Self::new(a)?;
        }
        match &mut self.kind {
            LuKind::Cholesky { .. } => unreachable!("handled above"),
            LuKind::Sparse {
                symbolic, numeric, ..
            } => {
                let mut mem = MemBuffer::new(
                    symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
                );
                symbolic
                    .factorize_numeric_lu(
                        numeric,
                        a.as_faer(),
                        Par::Seq,
                        MemStack::new(&mut mem),
                        Default::default(),
                    )
                    .map_err(|e| {
                        AncfError::Linear(format!(
                            "the matrix is singular ({e:?}); is the problem under-constrained?"
                        ))
                    })?;
            }
            LuKind::Dense { lu } => {
                let mut m = faer::Mat::<f64>::zeros(self.n, self.n);
                for c in 0..a.ncols {
                    for p in a.col_ptr[c]..a.col_ptr[c + 1] {
                        m[(a.row_idx[p], c)] += a.values[p];
                    }
                }
                *lu = Some(m.partial_piv_lu());
            }
        }
        self.factored = true;
        Ok(())
    }

    /// Solve `A x = b` in place; fails if the solution is not finite (singular matrix).
    pub fn solve_in_place(&self, b: &mut [f64]) -> Result<()> {
        if !self.factored {
            return Err(AncfError::Linear(
                "solve before a successful factorization".into(),
            ));
        }
        let n = b.len();
        match &self.kind {
            LuKind::Cholesky {
                plan: Some(plan),
                single: Some(low),
                ..
            } => plan.solve_in_place(low, b),
            LuKind::Cholesky {
                plan: Some(plan),
                values,
                ..
            } => plan.solve_in_place(values, b),
            LuKind::Cholesky {
                symbolic,
                values,
                solve_mem,
                plan: None,
                ..
            } => {
                let llt = LltRef::<'_, usize, f64>::new(symbolic, values);
                let mut mem = solve_mem.borrow_mut();
                let rhs = MatMut::from_column_major_slice_mut(b, n, 1);
                llt.solve_in_place_with_conj(
                    faer::Conj::No,
                    rhs,
                    Par::Seq,
                    MemStack::new(&mut mem),
                );
            }
            LuKind::Sparse {
                symbolic,
                numeric,
                solve_mem,
            } => {
                let lu = faer::sparse::linalg::lu::LuRef::new_unchecked(symbolic, numeric);
                let mut mem = solve_mem.borrow_mut();
                let rhs = MatMut::from_column_major_slice_mut(b, n, 1);
                lu.solve_in_place_with_conj(faer::Conj::No, rhs, Par::Seq, MemStack::new(&mut mem));
            }
            LuKind::Dense { lu } => {
                use faer::linalg::solvers::Solve;
                let lu = lu.as_ref().expect("factored");
                let rhs = MatMut::from_column_major_slice_mut(b, n, 1);
                lu.solve_in_place(rhs);
            }
        }
        if let Some(i) = b.iter().position(|v| !v.is_finite()) {
            return Err(AncfError::Linear(format!(
                "the solution has a non-finite entry at {i}: the matrix is singular or ill-conditioned"
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
impl CscMatrix {
    /// The `n` x `n` matrix whose column `c` holds the (row, value) entries `column(c)`, rows
    /// increasing (the test matrices).
    pub(crate) fn square_from_columns(
        n: usize,
        column: impl Fn(usize) -> Vec<(usize, f64)>,
    ) -> CscMatrix {
        let (mut col_ptr, mut row_idx, mut values) = (vec![0], Vec::new(), Vec::new());
        for c in 0..n {
            for (r, v) in column(c) {
                row_idx.push(r);
                values.push(v);
            }
            col_ptr.push(row_idx.len());
        }
        CscMatrix {
            nrows: n,
            ncols: n,
            col_ptr,
            row_idx,
            values,
        }
    }
}

#[cfg(test)]
mod tests;
