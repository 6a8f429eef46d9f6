//! Triangular solves with a supernodal Cholesky factor of faer (`L L^T`, permuted), split over
//! the elimination tree: the subtrees below a fixed work threshold are independent tasks (run in
//! parallel), the supernodes above them (the top separators) run after them in the forward
//! substitution and before them in the backward one.
//!
//! Deterministic whatever the thread count: the split depends only on the factor's structure,
//! and each task works on a private copy of its rows plus the rows outside it that it updates
//! (those of its root's pattern, an elimination tree property checked at construction), so
//! the arithmetic is the same on one thread as on many. A task's updates of the rows outside
//! it are summed in the task and added to them in task order.
//!
//! Why own solves: faer's supernodal solve runs its supernodes one after the other (its `Par`
//! only splits the dense products inside one supernode, which are small here), so the solves of
//! a reused iteration matrix, most of a modified-Newton run's time, did not scale with threads.

use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymbolicCholeskyRaw};
use multiversion::multiversion;
use rayon::prelude::*;

/// One supernode of a task: its first column in the task's local vector, its width, where its
/// values start, and its pattern's destinations (local indices into the task's vector).
#[derive(Debug, Clone, Copy)]
struct Node {
    col: usize,
    ncols: usize,
    val: usize,
    dst: usize,
    npat: usize,
}

/// Subtrees solved by one task: the columns `[lo, hi)` of the permuted system, followed in the
/// local vector by the rows `ext` outside it that its supernodes update (its root's pattern).
#[derive(Debug, Clone)]
struct Task {
    lo: usize,
    hi: usize,
    ext: Vec<usize>,
    nodes: Vec<Node>,
    /// Local destinations of every node's pattern rows.
    dst: Vec<usize>,
}

/// The split of a supernodal factor for the solves: parallel tasks, then the top supernodes
/// (a task on the whole vector, run sequentially).
#[derive(Debug, Clone)]
pub(crate) struct SupernodalSolve {
    n: usize,
    tasks: Vec<Task>,
    top: Task,
    /// `perm[i]`: the original index of permuted unknown i (faer's forward permutation).
    perm: Vec<usize>,
}

/// A task's subtree must hold at most this share of the factor's values (1/16: enough tasks for
/// a few threads; fixed, so the split does not depend on the thread count).
const TASK_SHARE: f64 = 1.0 / 16.0;

/// Below-diagonal blocks of at least this many values have their products split over the
/// threads (in row chunks of `CHUNK`, or by columns); each entry is computed the same way.
const PAR_BLOCK: usize = 1 << 15;
const CHUNK: usize = 256;

impl SupernodalSolve {
    /// The split of `symbolic`'s supernodal factor; None for a simplicial one.
    pub(crate) fn new(symbolic: &SymbolicCholesky<usize>) -> Option<Self> {
        let SymbolicCholeskyRaw::Supernodal(s) = symbolic.raw() else {
            return None;
        };
        let n = s.nrows();
        let ns = s.n_supernodes();
        let begin = |k: usize| s.supernode_begin()[k];
        let end = |k: usize| s.supernode_end()[k];
        let pattern = |k: usize| s.supernode(k).pattern();
        let val = |k: usize| s.col_ptr_for_val()[k];
        // the supernode of each column, the parent of each supernode (that of its first pattern row)
        let mut of_col = vec![0usize; n];
        for k in 0..ns {
            of_col[begin(k)..end(k)].fill(k);
        }
        let parent: Vec<Option<usize>> = (0..ns)
            .map(|k| pattern(k).first().map(|&r| of_col[r]))
            .collect();
        let mut work: Vec<f64> = (0..ns).map(|k| (val(k + 1) - val(k)) as f64).collect();
        let mut first = (0..ns).collect::<Vec<_>>();
        let mut count = vec![1usize; ns];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); ns];
        for k in 0..ns {
            if let Some(p) = parent[k] {
                if p <= k {
                    return None;
                }
                work[p] += work[k];
                first[p] = first[p].min(first[k]);
                count[p] += count[k];
                children[p].push(k);
            }
        }
        let total: f64 = (0..ns)
            .filter(|&k| parent[k].is_none())
            .map(|k| work[k])
            .sum();
        let threshold = TASK_SHARE * total;
        let (mut roots, mut top) = (Vec::new(), Vec::new());
        let mut stack: Vec<usize> = (0..ns).filter(|&k| parent[k].is_none()).collect();
        while let Some(k) = stack.pop() {
            if work[k] <= threshold {
                roots.push(k);
            } else {
                top.push(k);
                stack.extend(&children[k]);
            }
        }
        roots.sort_unstable();
        top.sort_unstable();
        let mut tasks = Vec::with_capacity(roots.len());
        for &r in &roots {
            // a subtree in postorder: its supernodes are `first[r]..=r`
            if count[r] != r + 1 - first[r] {
                return None;
            }
            let (lo, hi) = (begin(first[r]), end(r));
            let ext = pattern(r).to_vec();
            let len = hi - lo;
            let mut nodes = Vec::new();
            let mut dst = Vec::new();
            for k in first[r]..=r {
                let d0 = dst.len();
                for &row in pattern(k) {
                    dst.push(if (lo..hi).contains(&row) {
                        row - lo
                    } else {
                        len + ext.binary_search(&row).ok()?
                    });
                }
                nodes.push(Node {
                    col: begin(k) - lo,
                    ncols: end(k) - begin(k),
                    val: val(k),
                    dst: d0,
                    npat: dst.len() - d0,
                });
            }
            tasks.push(Task {
                lo,
                hi,
                ext,
                nodes,
                dst,
            });
        }
        let mut nodes = Vec::new();
        let mut dst = Vec::new();
        for &k in &top {
            let d0 = dst.len();
            dst.extend_from_slice(pattern(k));
            nodes.push(Node {
                col: begin(k),
                ncols: end(k) - begin(k),
                val: val(k),
                dst: d0,
                npat: dst.len() - d0,
            });
        }
        let top = Task {
            lo: 0,
            hi: n,
            ext: Vec::new(),
            nodes,
            dst,
        };
        let perm = match symbolic.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        Some(Self {
            n,
            tasks,
            top,
            perm,
        })
    }

    /// The number of parallel tasks.
    pub(crate) fn n_tasks(&self) -> usize {
        self.tasks.len()
    }

    /// Solve `A x = b` in place with the factor values `l` (faer's layout for the symbolic
    /// factorization this split was made from).
    pub(crate) fn solve_in_place<T: Value>(&self, l: &[T], b: &mut [f64]) {
        assert_eq!(b.len(), self.n, "the right-hand side's length");
        if rayon::current_num_threads() == 1 {
            // the same arithmetic on the calling thread (no hand-over to the pool)
            return self.solve_on(l, b, false);
        }
        // one hand-over to the pool for the whole solve, not one per phase
        rayon::scope(|_| self.solve_on(l, b, true));
    }

    /// [`SupernodalSolve::solve_in_place`] on the current thread's pool.
    fn solve_on<T: Value>(&self, l: &[T], b: &mut [f64], par: bool) {
        let mut x: Vec<f64> = self.perm.iter().map(|&i| b[i]).collect();
        // forward: the tasks on private copies, their outside updates added in task order
        let fw = |t: &Task| {
            let mut w = Vec::with_capacity(t.hi - t.lo + t.ext.len());
            w.extend_from_slice(&x[t.lo..t.hi]);
            w.resize(t.hi - t.lo + t.ext.len(), 0.0);
            forward(t, l, &mut w, par);
            w
        };
        let local: Vec<Vec<f64>> = if par {
            self.tasks.par_iter().map(fw).collect()
        } else {
            self.tasks.iter().map(fw).collect()
        };
        for (t, w) in self.tasks.iter().zip(&local) {
            let len = t.hi - t.lo;
            x[t.lo..t.hi].copy_from_slice(&w[..len]);
            for (&r, d) in t.ext.iter().zip(&w[len..]) {
                x[r] += d;
            }
        }
        forward(&self.top, l, &mut x, par);
        backward(&self.top, l, &mut x, par);
        let bw = |t: &Task| {
            let mut w = Vec::with_capacity(t.hi - t.lo + t.ext.len());
            w.extend_from_slice(&x[t.lo..t.hi]);
            w.extend(t.ext.iter().map(|&r| x[r]));
            backward(t, l, &mut w, par);
            w
        };
        let local: Vec<Vec<f64>> = if par {
            self.tasks.par_iter().map(bw).collect()
        } else {
            self.tasks.iter().map(bw).collect()
        };
        for (t, w) in self.tasks.iter().zip(&local) {
            x[t.lo..t.hi].copy_from_slice(&w[..t.hi - t.lo]);
        }
        for (&i, v) in self.perm.iter().zip(&x) {
            b[i] = *v;
        }
    }
}

/// `L y = w` over the task's supernodes, in place on its local vector: each supernode's
/// diagonal block by columns, then its rows below subtracted from their destinations.
fn forward<T: Value>(t: &Task, l: &[T], w: &mut [f64], par: bool) {
    let mut tmp = Vec::new();
    for nd in &t.nodes {
        let (nc, ld) = (nd.ncols, nd.ncols + nd.npat);
        let blk = &l[nd.val..nd.val + ld * nc];
        let x = &mut w[nd.col..nd.col + nc];
        lower_solve(blk, ld, x);
        if nd.npat == 0 {
            continue;
        }
        tmp.clear();
        tmp.resize(nd.npat, 0.0);
        // tmp = L_bot x_top, column by column: each entry's sum in the same order however
        // the rows are split (big blocks: in row chunks over the threads)
        let x = &*x;
        if par && nc * nd.npat >= PAR_BLOCK {
            tmp.par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(k, chunk)| add_columns(blk, ld, nc + k * CHUNK, x, chunk));
        } else {
            add_columns(blk, ld, nc, x, &mut tmp);
        }
        for (&d, v) in t.dst[nd.dst..nd.dst + nd.npat].iter().zip(&tmp) {
            w[d] -= v;
        }
    }
}

/// `L^T x = y` over the task's supernodes in reverse, in place on its local vector.
fn backward<T: Value>(t: &Task, l: &[T], w: &mut [f64], par: bool) {
    let mut tmp = Vec::new();
    for nd in t.nodes.iter().rev() {
        let (nc, ld) = (nd.ncols, nd.ncols + nd.npat);
        let blk = &l[nd.val..nd.val + ld * nc];
        tmp.clear();
        tmp.extend(t.dst[nd.dst..nd.dst + nd.npat].iter().map(|&d| w[d]));
        let x = &mut w[nd.col..nd.col + nc];
        if nd.npat > 0 {
            if par && nc * nd.npat >= PAR_BLOCK {
                x.par_chunks_mut(DOT_CHUNK)
                    .enumerate()
                    .for_each(|(k, xs)| sub_dots(blk, ld, k * DOT_CHUNK, nc, &tmp, xs));
            } else {
                sub_dots(blk, ld, 0, nc, &tmp, x);
            }
        }
        upper_solve(blk, ld, x);
    }
}

/// Columns of the backward products per parallel task.
const DOT_CHUNK: usize = 16;

// The loops below are the solves' arithmetic, compiled for AVX-512 and AVX2 (picked at run
// time, like the element kernels) as well as the portable baseline: without it the solves ran
// on SSE2's two lanes. They keep each entry's operations and their order (no fused
// multiply-adds: Rust does not contract `a * b + c`), so every target gives the same bits.

/// The diagonal block's forward substitution: `x <- L_11^-1 x` (`blk`: the supernode's
/// columns, leading dimension `ld`; its first `x.len()` rows are the lower triangle).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
fn lower_solve<T: Value>(blk: &[T], ld: usize, x: &mut [f64]) {
    let nc = x.len();
    for j in 0..nc {
        let c = &blk[j * ld..j * ld + nc];
        let xj = x[j] / c[j].get();
        x[j] = xj;
        for (xi, a) in x[j + 1..].iter_mut().zip(&c[j + 1..]) {
            *xi -= a.get() * xj;
        }
    }
}

/// The diagonal block's backward substitution: `x <- L_11^-T x`.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
fn upper_solve<T: Value>(blk: &[T], ld: usize, x: &mut [f64]) {
    let nc = x.len();
    let avx = multiversion::target::target_cfg_f!(any(
        target_feature = "avx2",
        target_feature = "avx512f"
    ));
    for j in (0..nc).rev() {
        let c = &blk[j * ld..j * ld + nc];
        let s = x[j] - dot(&c[j + 1..], &x[j + 1..], avx);
        x[j] = s / c[j].get();
    }
}

/// `out[i] += sum_j blk[j ld + off + i] x[j]`, the columns j in increasing order for every
/// entry (four columns per pass over `out`: one load and store of it per four columns, each
/// entry's additions still one column after the other).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
fn add_columns<T: Value>(blk: &[T], ld: usize, off: usize, x: &[f64], out: &mut [f64]) {
    let m = out.len();
    let col = |j: usize| &blk[j * ld + off..j * ld + off + m];
    let mut j = 0;
    while j + 4 <= x.len() {
        let (c0, c1, c2, c3) = (col(j), col(j + 1), col(j + 2), col(j + 3));
        let (x0, x1, x2, x3) = (x[j], x[j + 1], x[j + 2], x[j + 3]);
        for ((((o, a0), a1), a2), a3) in out.iter_mut().zip(c0).zip(c1).zip(c2).zip(c3) {
            let mut s = *o;
            s += a0.get() * x0;
            s += a1.get() * x1;
            s += a2.get() * x2;
            s += a3.get() * x3;
            *o = s;
        }
        j += 4;
    }
    for (j, &xj) in x.iter().enumerate().skip(j) {
        for (o, a) in out.iter_mut().zip(col(j)) {
            *o += a.get() * xj;
        }
    }
}

/// `x[k] -= dot(column j0 + k of the block below the diagonal, y)` for the columns
/// `j0..j0 + x.len()` (`nc`: the diagonal block's rows, where the block below starts); four
/// columns per pass over `y`, each column's dot the one of [`dot`].
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
fn sub_dots<T: Value>(blk: &[T], ld: usize, j0: usize, nc: usize, y: &[f64], x: &mut [f64]) {
    let m = y.len();
    let col = |j: usize| &blk[(j0 + j) * ld + nc..(j0 + j) * ld + nc + m];
    let mut k = 0;
    let full = m / 4 * 4;
    let avx = multiversion::target::target_cfg_f!(any(
        target_feature = "avx2",
        target_feature = "avx512f"
    ));
    while k + 4 <= x.len() {
        let acc = dots(avx, [col(k), col(k + 1), col(k + 2), col(k + 3)], y, full);
        let cs = [col(k), col(k + 1), col(k + 2), col(k + 3)];
        for ((xk, a), c) in x[k..k + 4].iter_mut().zip(&acc).zip(&cs) {
            let mut s = (a[0] + a[1]) + (a[2] + a[3]);
            for (p, q) in c[full..].iter().zip(&y[full..]) {
                s += p.get() * q;
            }
            *xk -= s;
        }
        k += 4;
    }
    for (k, xk) in x.iter_mut().enumerate().skip(k) {
        *xk -= dot(col(k), y, avx);
    }
}

/// The K columns' partial sums of [`sub_dots`] (K = 4) and [`dot`] (K = 1): `acc[k][l] = sum c_k[i] y[i]` over the
/// `i < full` with `i % 4 == l`, in increasing i (the portable loop; [`x86::dots4`] is the same
/// in one ymm register per column).
#[inline(always)]
fn dots4<T: Value, const K: usize>(cs: [&[T]; K], y: &[f64], full: usize) -> [[f64; 4]; K] {
    let mut acc = [[0.0f64; 4]; K];
    for i in (0..full).step_by(4) {
        let yi = [y[i], y[i + 1], y[i + 2], y[i + 3]];
        for (a, c) in acc.iter_mut().zip(&cs) {
            for l in 0..4 {
                a[l] += c[i + l].get() * yi[l];
            }
        }
    }
    acc
}

/// [`dots4`] in AVX: LLVM's SLP vectorizer made xmm pairs of the portable loop (the backward
/// solve's dots were its larger half). Each lane multiplies and then adds, rounded apart (no
/// fused multiply-add), in the portable loop's order: the same bits.
#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::Value;
    use std::arch::x86_64::{_mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd};
    use std::arch::x86_64::{_mm256_setzero_pd, _mm256_storeu_pd};

    /// # Safety
    /// The CPU runs AVX; every column and `y` hold at least `full` values (`full % 4 == 0`).
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn dots4<T: Value, const K: usize>(
        cs: [&[T]; K],
        y: &[f64],
        full: usize,
    ) -> [[f64; 4]; K] {
        assert!(full.is_multiple_of(4) && y.len() >= full && cs.iter().all(|c| c.len() >= full));
        let mut acc = [_mm256_setzero_pd(); K];
        for i in (0..full).step_by(4) {
            // SAFETY: i + 4 <= full, within every slice (asserted)
            unsafe {
                let yv = _mm256_loadu_pd(y.as_ptr().add(i));
                for (a, c) in acc.iter_mut().zip(&cs) {
                    *a = _mm256_add_pd(*a, _mm256_mul_pd(T::load4(c.as_ptr().add(i)), yv));
                }
            }
        }
        acc.map(|a| {
            let mut o = [0.0; 4];
            // SAFETY: o holds four values
            unsafe { _mm256_storeu_pd(o.as_mut_ptr(), a) };
            o
        })
    }
}

/// `a . b` with four partial sums (a fixed order: reproducible; [`dots`] with one column).
#[inline(always)]
fn dot<T: Value>(a: &[T], b: &[f64], avx: bool) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let full = n / 4 * 4;
    let [acc] = dots(avx, [a], b, full);
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in a[full..].iter().zip(&b[full..]) {
        s += x.get() * y;
    }
    s
}

/// [`dots4`] in AVX when `avx` (the calling clone's target has it: a constant there, so the
/// AVX loop inlines into it), else the portable loop.
#[inline(always)]
fn dots<T: Value, const K: usize>(
    avx: bool,
    cs: [&[T]; K],
    y: &[f64],
    full: usize,
) -> [[f64; 4]; K] {
    #[cfg(target_arch = "x86_64")]
    if avx {
        // SAFETY: `avx` is true only in a clone compiled for (and dispatched to) a CPU with
        // AVX; x86::dots4 checks the lengths
        return unsafe { x86::dots4(cs, y, full) };
    }
    let _ = avx;
    dots4(cs, y, full)
}

/// A stored factor value: f64, or f32 for the mixed-precision solves (half the memory traffic;
/// the arithmetic stays f64).
pub(crate) trait Value: Copy + Send + Sync {
    /// The value as f64.
    fn get(self) -> f64;
    /// Four values from `p` as f64 lanes.
    ///
    /// # Safety
    /// The CPU runs AVX; `p` points to four values.
    #[cfg(target_arch = "x86_64")]
    unsafe fn load4(p: *const Self) -> std::arch::x86_64::__m256d;
}

impl Value for f64 {
    #[inline(always)]
    fn get(self) -> f64 {
        self
    }
    #[cfg(target_arch = "x86_64")]
    #[inline]
    #[target_feature(enable = "avx")]
    unsafe fn load4(p: *const f64) -> std::arch::x86_64::__m256d {
        // SAFETY: the caller's
        unsafe { std::arch::x86_64::_mm256_loadu_pd(p) }
    }
}

impl Value for f32 {
    #[inline(always)]
    fn get(self) -> f64 {
        self as f64
    }
    #[cfg(target_arch = "x86_64")]
    #[inline]
    #[target_feature(enable = "avx")]
    unsafe fn load4(p: *const f32) -> std::arch::x86_64::__m256d {
        use std::arch::x86_64::{_mm256_cvtps_pd, _mm_loadu_ps};
        // SAFETY: the caller's (f32 to f64 is exact, as `get`)
        unsafe { _mm256_cvtps_pd(_mm_loadu_ps(p)) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The AVX dots give the portable loop's bits, for f64 and f32 factors, one and four
    /// columns, every length 0..40 (the solves' "same bits on every target").
    #[test]
    fn avx_dots_are_the_portable_ones_bitwise() {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            let val =
                |i: usize| ((i * 7919 % 1013) as f64 / 1013.0 - 0.5) * (1.0 + i as f64).sqrt();
            for n in 0..40 {
                let full = n / 4 * 4;
                let y: Vec<f64> = (0..n).map(|i| val(i + 5000)).collect();
                let c64: Vec<Vec<f64>> = (0..4)
                    .map(|k| (0..n).map(|i| val(i + 97 * k)).collect())
                    .collect();
                let c32: Vec<Vec<f32>> = c64
                    .iter()
                    .map(|c| c.iter().map(|&v| v as f32).collect())
                    .collect();
                let cs = [&c64[0][..], &c64[1], &c64[2], &c64[3]];
                // SAFETY: the CPU runs AVX (checked above)
                let got = unsafe { x86::dots4(cs, &y, full) };
                assert_eq!(
                    got.map(|a| a.map(f64::to_bits)),
                    dots4(cs, &y, full).map(|a| a.map(f64::to_bits))
                );
                let cs = [&c32[0][..], &c32[1], &c32[2], &c32[3]];
                // SAFETY: as above
                let got = unsafe { x86::dots4(cs, &y, full) };
                assert_eq!(
                    got.map(|a| a.map(f64::to_bits)),
                    dots4(cs, &y, full).map(|a| a.map(f64::to_bits))
                );
                let (a, b) = (dot(&c64[1], &y, true), dot(&c64[1], &y, false));
                assert_eq!(a.to_bits(), b.to_bits(), "n = {n}");
                assert!(n < 8 || a != 0.0, "a test that cannot see the sums");
            }
        }
    }
}
