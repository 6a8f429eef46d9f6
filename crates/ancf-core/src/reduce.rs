//! Elimination of linear constraints in preprocessing: `e = B q + e_p(t)` (docs/design.md §4).
//!
//! A sparse reduced-row-echelon elimination of `C`, row by row in the given order, with threshold
//! pivoting (|pivot| >= 0.5 of the row's largest entry) and, among the admissible columns, the one
//! that occurs in the fewest pivot rows so far (Markowitz-like): that choice keeps the pivot rows,
//! and so B, sparse when the constraints are local. The rank is revealed row by row: a row that
//! eliminates to below `tol` times its original norm is dependent; it is *redundant* (reported and
//! dropped) if its right-hand side eliminates to zero too, and *inconsistent* (an error naming it
//! and the rows it depends on) otherwise. (faer has no rank-revealing sparse factorization;
//! the tests check the rank against a dense SVD.)
//!
//! Each pivot row reads `e_p + sum_free c_k e_k = d_p(t)`, with `d_p` a combination of the
//! original right-hand sides, so `e_p = d_p(t) - sum c_k q_k`: B has the identity on independent
//! coordinates and `-c` on dependent ones, `e_p(t)` has `d_p(t)` on dependent coordinates.

use crate::error::{AncfError, Result};
use crate::sparse::CscMatrix;
use crate::time_function::TimeFunction;
use std::collections::{BTreeMap, HashMap};

/// One scalar constraint `sum c_i e_i = rhs + f(t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintRow {
    /// Name for reports (redundant and inconsistent rows are named by it).
    pub name: String,
    /// The nonzero coefficients `(i, c_i)`, `i` a full coordinate index.
    pub entries: Vec<(usize, f64)>,
    /// Constant right-hand side.
    pub rhs: f64,
    /// Time-dependent part `f(t)` of the right-hand side, if any.
    pub rhs_fn: Option<TimeFunction>,
}

impl ConstraintRow {
    /// `d(t)` and its first two time derivatives.
    pub fn d(&self, t: f64) -> [f64; 3] {
        let mut out = [self.rhs, 0.0, 0.0];
        if let Some(f) = &self.rhs_fn {
            let v = f.eval(t);
            for k in 0..3 {
                out[k] += v[k];
            }
        }
        out
    }
}

/// A pivot row: coefficient 1 at `col`, free entries elsewhere, rhs as a combination of rows.
#[derive(Debug, Clone)]
struct Pivot {
    col: usize,
    free: BTreeMap<usize, f64>,
    rhs: BTreeMap<usize, f64>,
}

/// The reduced coordinates of a constrained model.
#[derive(Debug, Clone)]
pub struct Reduction {
    /// Number of full coordinates `e`.
    pub n_full: usize,
    /// Number of reduced coordinates `q` (independent coordinates): `n_full - rank`.
    pub n_reduced: usize,
    /// Number of independent constraint rows kept (pivot rows).
    pub rank: usize,
    /// `n_full x n_reduced`
    pub b: CscMatrix,
    bt: CscMatrix,
    /// Full index of each reduced coordinate.
    pub independent: Vec<usize>,
    /// Names of the dropped (redundant) rows.
    pub redundant: Vec<String>,
    /// Indices of the dropped rows.
    pub redundant_rows: Vec<usize>,
    /// `e_p` of the rows without time functions (constant), computed once.
    e_p_static: Vec<f64>,
    /// The dependent coordinates whose right-hand side combines rows with time functions, and
    /// those rows' coefficients (only these are evaluated at each time).
    timed: Vec<(usize, Vec<(usize, f64)>)>,
    rows: Vec<ConstraintRow>,
    /// B only selects the independent coordinates (every dependent one is prescribed, as with
    /// supports): `B^T K B` is then K's principal submatrix, gathered without products.
    selection: bool,
    /// For a selection: the first K pattern seen, its principal submatrix and the positions
    /// of its values in K (a model's tangent keeps its pattern, so later calls only gather).
    gather: std::sync::OnceLock<(CscMatrix, CscMatrix, Vec<usize>)>,
}

fn rhs_at(rows: &[ConstraintRow], comb: &BTreeMap<usize, f64>, t: f64, k: usize) -> f64 {
    comb.iter().map(|(&r, &c)| c * rows[r].d(t)[k]).sum()
}

/// The pivot rows of a sparse Gauss-Jordan elimination of the constraint rows, and the rows
/// found redundant on the way.
struct Elimination {
    pivots: Vec<Pivot>,
    redundant: Vec<String>,
    redundant_rows: Vec<usize>,
}

/// Row by row: reduce against the pivots so far, drop a dependent row (redundant) or refuse it
/// (inconsistent), else take its pivot by threshold and fewest occurrences (ties: the lowest
/// column) and eliminate that column from the earlier pivot rows.
fn eliminate(n_full: usize, rows: &[ConstraintRow], tol: f64) -> Result<Elimination> {
    let mut pivots: Vec<Pivot> = Vec::new();
    let mut pivot_of: HashMap<usize, usize> = HashMap::new();
    let mut occurs: HashMap<usize, Vec<usize>> = HashMap::new(); // free col -> pivot rows
    let mut redundant = Vec::new();
    let mut redundant_rows = Vec::new();
    for (ri, row) in rows.iter().enumerate() {
        for &(c, v) in &row.entries {
            if c >= n_full || !v.is_finite() {
                return Err(AncfError::input(format!(
                    "constraint '{}' has a bad entry ({c}, {v})",
                    row.name
                )));
            }
        }
        let mut r: BTreeMap<usize, f64> = BTreeMap::new();
        for &(c, v) in &row.entries {
            *r.entry(c).or_default() += v;
        }
        let norm0 = r.values().map(|v| v * v).sum::<f64>().sqrt();
        let mut rhs: BTreeMap<usize, f64> = BTreeMap::from([(ri, 1.0)]);
        // eliminate existing pivot columns (pivot rows hold no other pivot column)
        let hits: Vec<(usize, f64)> = r
            .iter()
            .filter_map(|(&c, &v)| pivot_of.get(&c).map(|&p| (p, v)))
            .collect();
        for (p, v) in hits {
            let pv = &pivots[p];
            r.remove(&pv.col);
            for (&c, &w) in &pv.free {
                *r.entry(c).or_default() -= v * w;
            }
            for (&k, &w) in &pv.rhs {
                *rhs.entry(k).or_default() -= v * w;
            }
        }
        let max = r.values().fold(0.0f64, |m, v| m.max(v.abs()));
        r.retain(|_, v| v.abs() > 1e-14 * max.max(norm0));
        if norm0 == 0.0 || max <= tol * norm0 {
            // dependent: redundant if the rhs also vanishes, an error otherwise
            dependent_row(rows, ri, &rhs, tol)?;
            redundant.push(row.name.clone());
            redundant_rows.push(ri);
            continue;
        }
        // threshold + fewest-occurrence pivot choice (ties: lowest column)
        let (&col, &pv) = r
            .iter()
            .filter(|(_, v)| v.abs() >= 0.5 * max)
            .min_by_key(|(c, _)| (occurs.get(c).map_or(0, |l| l.len()), **c))
            .expect("non-empty row");
        r.remove(&col);
        for v in r.values_mut() {
            *v /= pv;
        }
        for v in rhs.values_mut() {
            *v /= pv;
        }
        let new_id = pivots.len();
        // eliminate the new pivot column from the pivot rows that hold it
        if let Some(list) = occurs.remove(&col) {
            for p in list {
                let Some(w) = pivots[p].free.remove(&col) else {
                    continue;
                };
                for (&c, &v) in &r {
                    let e = pivots[p].free.entry(c).or_default();
                    *e -= w * v;
                    occurs.entry(c).or_default().push(p);
                }
                for (&k, &v) in &rhs {
                    *pivots[p].rhs.entry(k).or_default() -= w * v;
                }
                pivots[p].free.retain(|_, v| *v != 0.0);
            }
        }
        for &c in r.keys() {
            occurs.entry(c).or_default().push(new_id);
        }
        pivot_of.insert(col, new_id);
        pivots.push(Pivot { col, free: r, rhs });
    }
    Ok(Elimination {
        pivots,
        redundant,
        redundant_rows,
    })
}

/// A row that reduced to zero: `Ok` when its right-hand side vanishes too (checked at several
/// times: the row is redundant), an error naming the rows it contradicts otherwise.
fn dependent_row(
    rows: &[ConstraintRow],
    ri: usize,
    rhs: &BTreeMap<usize, f64>,
    tol: f64,
) -> Result<()> {
    let scale = rhs
        .iter()
        .map(|(&k, &c)| c.abs() * rows[k].d(0.0)[0].abs().max(1.0))
        .sum::<f64>();
    let consistent = [0.0, 0.37, 1.3, 2.9]
        .iter()
        .all(|&t| rhs_at(rows, rhs, t, 0).abs() <= 1e3 * tol * scale);
    if consistent {
        return Ok(());
    }
    let others: Vec<String> = rhs
        .iter()
        .filter(|(&k, c)| k != ri && c.abs() > tol)
        .map(|(&k, _)| format!("'{}'", rows[k].name))
        .collect();
    Err(AncfError::input(format!(
        "inconsistent constraints: '{}' contradicts {} (no state satisfies them all)",
        rows[ri].name,
        if others.is_empty() {
            "itself".to_string()
        } else {
            others.join(", ")
        }
    )))
}

/// The independent coordinates and B, column by column: independent coordinate k has 1 at its
/// own row and `-c` at the dependent rows whose pivot row holds it.
fn null_space_basis(n_full: usize, pivots: &[Pivot]) -> (Vec<usize>, CscMatrix) {
    let mut is_dep = vec![false; n_full];
    for p in pivots {
        is_dep[p.col] = true;
    }
    let independent: Vec<usize> = (0..n_full).filter(|&c| !is_dep[c]).collect();
    let mut qi = vec![usize::MAX; n_full];
    for (k, &c) in independent.iter().enumerate() {
        qi[c] = k;
    }
    // B column by column: independent coordinate k -> 1 at its row, -c at dependent rows.
    let mut cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); independent.len()];
    for (k, &c) in independent.iter().enumerate() {
        cols[k].push((c, 1.0));
    }
    for p in pivots {
        for (&c, &v) in &p.free {
            cols[qi[c]].push((p.col, -v));
        }
    }
    let mut col_ptr = vec![0];
    let mut row_idx = Vec::new();
    let mut values = Vec::new();
    for mut col in cols {
        col.sort_by_key(|&(r, _)| r);
        for (r, v) in col {
            row_idx.push(r);
            values.push(v);
        }
        col_ptr.push(row_idx.len());
    }
    let b = CscMatrix {
        nrows: n_full,
        ncols: independent.len(),
        col_ptr,
        row_idx,
        values,
    };
    (independent, b)
}

/// `e_p` split into the constant right-hand sides (computed once) and, per dependent
/// coordinate, the rows with time functions and their coefficients (evaluated per call).
#[allow(clippy::type_complexity)] // (coordinate, [(row, coefficient)]) as stored in Reduction
fn rheonomic_parts(
    n_full: usize,
    pivots: &[Pivot],
    rows: &[ConstraintRow],
) -> (Vec<f64>, Vec<(usize, Vec<(usize, f64)>)>) {
    let mut e_p_static = vec![0.0; n_full];
    let mut timed = Vec::new();
    for p in pivots {
        e_p_static[p.col] = p.rhs.iter().map(|(&r, &c)| c * rows[r].rhs).sum();
        let terms: Vec<(usize, f64)> = p
            .rhs
            .iter()
            .filter(|(&r, _)| rows[r].rhs_fn.is_some())
            .map(|(&r, &c)| (r, c))
            .collect();
        if !terms.is_empty() {
            timed.push((p.col, terms));
        }
    }
    (e_p_static, timed)
}

impl Reduction {
    /// Eliminate `rows` on `n_full` coordinates; `tol` is the relative rank tolerance.
    pub fn new(n_full: usize, rows: &[ConstraintRow], tol: f64) -> Result<Self> {
        let Elimination {
            pivots,
            redundant,
            redundant_rows,
        } = eliminate(n_full, rows, tol)?;
        let rank = pivots.len();
        let (independent, b) = null_space_basis(n_full, &pivots);
        let bt = b.transpose();
        let selection = b.values.len() == independent.len();
        let (e_p_static, timed) = rheonomic_parts(n_full, &pivots, rows);
        Ok(Self {
            selection,
            gather: std::sync::OnceLock::new(),
            n_full,
            n_reduced: independent.len(),
            rank,
            b,
            bt,
            independent,
            redundant,
            redundant_rows,
            e_p_static,
            timed,
            rows: rows.to_vec(),
        })
    }

    /// The rheonomic part `e_p(t)` (k = 0), its velocity (1) or acceleration (2).
    pub fn e_p(&self, t: f64, k: usize) -> Vec<f64> {
        let mut out = if k == 0 {
            self.e_p_static.clone()
        } else {
            vec![0.0; self.n_full]
        };
        for (col, terms) in &self.timed {
            out[*col] += terms
                .iter()
                .map(|&(r, c)| {
                    let f = self.rows[r].rhs_fn.as_ref().expect("timed rows have one");
                    c * f.eval(t)[k]
                })
                .sum::<f64>();
        }
        out
    }

    /// Whether `e_p` depends on time (some kept row has a time function).
    pub fn is_rheonomic(&self) -> bool {
        !self.timed.is_empty()
    }

    /// `e = B q + e_p(t)`.
    pub fn expand(&self, q: &[f64], t: f64) -> Result<Vec<f64>> {
        if q.len() != self.n_reduced {
            return Err(AncfError::input(format!(
                "q has {} entries, the reduced model has {}",
                q.len(),
                self.n_reduced
            )));
        }
        let mut e = self.b.mul_vec(q);
        for (a, b) in e.iter_mut().zip(self.e_p(t, 0)) {
            *a += b;
        }
        Ok(e)
    }

    /// The full velocity `e' = B q' + e_p'(t)`.
    pub fn expand_velocity(&self, v: &[f64], t: f64) -> Vec<f64> {
        let mut ev = self.b.mul_vec(v);
        for (x, y) in ev.iter_mut().zip(self.e_p(t, 1)) {
            *x += y;
        }
        ev
    }

    /// The reduced coordinates of a full state (its independent coordinates).
    pub fn project(&self, e: &[f64]) -> Vec<f64> {
        self.independent.iter().map(|&c| e[c]).collect()
    }

    /// `B^T f`.
    pub fn reduce_vector(&self, f: &[f64]) -> Vec<f64> {
        (0..self.n_reduced)
            .map(|k| {
                (self.b.col_ptr[k]..self.b.col_ptr[k + 1])
                    .map(|p| self.b.values[p] * f[self.b.row_idx[p]])
                    .sum()
            })
            .collect()
    }

    /// `B^T K B` (pattern and values; the pattern depends only on those of K and B).
    pub fn reduce_matrix(&self, k: &CscMatrix) -> CscMatrix {
        let mut out = CscMatrix {
            nrows: 0,
            ncols: 0,
            col_ptr: vec![0],
            row_idx: Vec::new(),
            values: Vec::new(),
        };
        self.reduce_matrix_into(k, &mut out);
        out
    }

    /// `B^T K B` into `out`. When B is a selection (supports only) and K has the pattern of the
    /// first call, only the values are gathered into `out`'s storage (Newton loops call this
    /// every iteration on a tangent of fixed pattern).
    pub fn reduce_matrix_into(&self, k: &CscMatrix, out: &mut CscMatrix) {
        if !self.selection {
            let kb = k.matmul(&self.b);
            *out = self.bt.matmul(&kb);
            return;
        }
        let (pattern, sub, src) = self.gather.get_or_init(|| {
            let (sub, src) = k.principal_submatrix(&self.independent);
            let mut pattern = k.clone();
            pattern.values = Vec::new();
            (pattern, sub, src)
        });
        if k.col_ptr != pattern.col_ptr || k.row_idx != pattern.row_idx {
            *out = k.principal_submatrix(&self.independent).0;
            return;
        }
        if out.col_ptr != sub.col_ptr || out.row_idx != sub.row_idx {
            *out = sub.clone();
        }
        for (v, &p) in out.values.iter_mut().zip(src) {
            *v = k.values[p];
        }
    }

    /// Largest constraint violation `|C e - d(t)|` over the kept rows.
    pub fn violation(&self, e: &[f64], t: f64) -> f64 {
        self.rows
            .iter()
            .map(|r| (r.entries.iter().map(|&(c, v)| v * e[c]).sum::<f64>() - r.d(t)[0]).abs())
            .fold(0.0, f64::max)
    }
}
