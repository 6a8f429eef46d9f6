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
        for j in 0..nc {
            let c = &blk[j * ld..(j + 1) * ld];
            let xj = x[j] / c[j].get();
            x[j] = xj;
            for (xi, a) in x[j + 1..].iter_mut().zip(&c[j + 1..nc]) {
                *xi -= a.get() * xj;
            }
        }
        if nd.npat == 0 {
            continue;
        }
        tmp.clear();
        tmp.resize(nd.npat, 0.0);
        // tmp = L_bot x_top, column by column: each entry's sum in the same order however
        // the rows are split (big blocks: in row chunks over the threads)
        let rows = |i0: usize, chunk: &mut [f64]| {
            for (j, &xj) in x.iter().enumerate() {
                let c = &blk[j * ld + nc + i0..j * ld + nc + i0 + chunk.len()];
                for (ti, a) in chunk.iter_mut().zip(c) {
                    *ti += a.get() * xj;
                }
            }
        };
        if par && nc * nd.npat >= PAR_BLOCK {
            tmp.par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(k, chunk)| rows(k * CHUNK, chunk));
        } else {
            rows(0, &mut tmp);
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
            let col =
                |(j, xj): (usize, &mut f64)| *xj -= dot(&blk[j * ld + nc..(j + 1) * ld], &tmp);
            if par && nc * nd.npat >= PAR_BLOCK {
                x.par_iter_mut().enumerate().for_each(col);
            } else {
                x.iter_mut().enumerate().for_each(col);
            }
        }
        for j in (0..nc).rev() {
            let c = &blk[j * ld..j * ld + nc];
            let s = x[j] - dot(&c[j + 1..], &x[j + 1..]);
            x[j] = s / c[j].get();
        }
    }
}

/// `a . b` with four partial sums (a fixed order: vectorizable and reproducible).
#[inline]
fn dot<T: Value>(a: &[T], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k].get() * y[k];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s += x.get() * y;
    }
    s
}

/// A stored factor value: f64, or f32 for the mixed-precision solves (half the memory traffic;
/// the arithmetic stays f64).
pub(crate) trait Value: Copy + Send + Sync {
    /// The value as f64.
    fn get(self) -> f64;
}

impl Value for f64 {
    #[inline(always)]
    fn get(self) -> f64 {
        self
    }
}

impl Value for f32 {
    #[inline(always)]
    fn get(self) -> f64 {
        self as f64
    }
}
