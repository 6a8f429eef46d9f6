//! The triangular solves of the supernodal Cholesky factor, split over its elimination tree
//! (`src/supernodal.rs`): exact against the LU and bitwise independent of the thread count.

mod common;

use ancf_core::sparse::{CscMatrix, SparseLu};

/// The 7-point Laplacian on an m^3 grid plus a varying diagonal shift (symmetric positive
/// definite; its elimination tree has many subtrees).
fn laplacian3(m: usize) -> CscMatrix {
    let n = m * m * m;
    let id = |i: usize, j: usize, k: usize| (i * m + j) * m + k;
    let (mut col_ptr, mut row_idx, mut values) = (vec![0], Vec::new(), Vec::new());
    for c in 0..n {
        let (i, j, k) = (c / (m * m), (c / m) % m, c % m);
        let mut col = vec![(c, 6.1 + (c % 5) as f64 * 0.1)];
        for (ok, r) in [
            (i > 0, id(i.wrapping_sub(1), j, k)),
            (i + 1 < m, id(i + 1, j, k)),
            (j > 0, id(i, j.wrapping_sub(1), k)),
            (j + 1 < m, id(i, j + 1, k)),
            (k > 0, id(i, j, k.wrapping_sub(1))),
            (k + 1 < m, id(i, j, k + 1)),
        ] {
            if ok {
                col.push((r, -1.0));
            }
        }
        col.sort_by_key(|e| e.0);
        for (r, v) in col {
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

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
}

#[test]
fn split_cholesky_solves_match_the_lu_on_any_thread_count() {
    let a = laplacian3(14);
    let n = a.nrows;
    let mut chol = SparseLu::new_symmetric(&a).unwrap();
    chol.factorize(&a).unwrap();
    assert!(chol.is_cholesky());
    let tasks = chol.split_tasks();
    assert!(
        tasks >= 4,
        "{tasks} tasks: the split must have parallel work"
    );
    let b: Vec<f64> = (0..n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
    // (the solver is not Sync: each pool factorizes its own, sequentially, the same bits)
    let solve = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut s = SparseLu::new_symmetric(&a).unwrap();
            s.factorize(&a).unwrap();
            let mut x = b.clone();
            s.solve_in_place(&mut x).unwrap();
            x
        })
    };
    let x1 = solve(1);
    let res = max_diff(&a.mul_vec(&x1), &b);
    assert!(res < 1e-12, "residual {res:e}");
    let mut lu = SparseLu::new(&a).unwrap();
    lu.factorize(&a).unwrap();
    let mut xl = b.clone();
    lu.solve_in_place(&mut xl).unwrap();
    let d = max_diff(&x1, &xl);
    assert!(d < 1e-12, "Cholesky vs LU {d:e}");
    for threads in [2, 3] {
        let x = solve(threads);
        assert!(
            x1.iter().zip(&x).all(|(p, q)| p.to_bits() == q.to_bits()),
            "{threads} threads differ from 1"
        );
    }
}

/// A short falling-cantilever run (4x4x4 bricks, 1200 free coordinates: the split, mixed
/// precision Cholesky solves and the coloured residual) has the same bits on 1 and 2 threads.
#[test]
fn dynamic_run_is_bitwise_thread_independent() {
    use ancf_core::dynamics::DynamicOptions;
    use ancf_core::Constraints;
    let (mesh, m) = common::bar([1.0, 0.4, 0.4], [4, 4, 4], common::paper_svk());
    let mut c = Constraints::new(mesh.clone());
    c.clamp_plane(0, 0.0).unwrap();
    let red = c.reduce().unwrap();
    let opts = DynamicOptions {
        dt: 1e-3,
        t_end: 8e-3,
        rho_inf: 0.8,
        gravity: Some([0.0, 0.0, -9.81]),
        ..Default::default()
    };
    let e0 = mesh.reference_state().to_vec();
    let v0 = vec![0.0; m.n_dofs()];
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut states: Vec<f64> = Vec::new();
        let sum = pool.install(|| {
            m.simulate(&red, &e0, &v0, &opts, &mut |_, e, ev| {
                states.extend_from_slice(e);
                states.extend_from_slice(ev);
                Ok(())
            })
            .unwrap()
        });
        (states, sum.newton_iterations)
    };
    let (s1, n1) = run(1);
    let (s2, n2) = run(2);
    assert_eq!(n1, n2, "Newton iterations");
    assert_eq!(s1.len(), s2.len());
    let tip = s1[s1.len() / 2 - 1];
    assert!(tip.is_finite());
    assert!(
        s1.iter().zip(&s2).all(|(a, b)| a.to_bits() == b.to_bits()),
        "the states differ between 1 and 2 threads"
    );
}

/// Mixed precision (the Newton iteration matrices'): the factorization runs in f32 and the
/// solves read that factor, so a solve is exact only to about `cond(A) 6e-8`, and repeated
/// solves on the exact residual (what Newton does) converge to the f64 solution. A matrix that
/// is positive definite in f64 but singular in f32 (a 2 x 2 block `[[1, 1 - 1e-9], [1 - 1e-9,
/// 1]]`, whose off-diagonal rounds to 1) is factorized in f64 instead, still by Cholesky.
#[test]
fn mixed_precision_factor_refines_to_the_exact_solution() {
    let a = laplacian3(14);
    let n = a.nrows;
    let b: Vec<f64> = (0..n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
    let mut s = SparseLu::new_symmetric(&a).unwrap();
    s.set_mixed_precision(true);
    s.factorize(&a).unwrap();
    assert!(s.is_cholesky() && s.split_tasks() > 0, "a split Cholesky");
    let bn = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut x = b.clone();
    s.solve_in_place(&mut x).unwrap();
    let first = max_diff(&a.mul_vec(&x), &b) / bn;
    // an f32 factor: not the f64 one's 1e-12, but near f32's precision
    assert!(
        first > 1e-12 && first < 1e-5,
        "first solve's residual {first:e}"
    );
    let mut res = first;
    for _ in 0..6 {
        let mut d: Vec<f64> = b.iter().zip(a.mul_vec(&x)).map(|(p, q)| p - q).collect();
        s.solve_in_place(&mut d).unwrap();
        for (xi, di) in x.iter_mut().zip(&d) {
            *xi += di;
        }
        res = max_diff(&a.mul_vec(&x), &b) / bn;
    }
    assert!(res < 1e-14, "refined residual {res:e} (first {first:e})");

    let near = CscMatrix {
        nrows: 2,
        ncols: 2,
        col_ptr: vec![0, 2, 4],
        row_idx: vec![0, 1, 0, 1],
        values: vec![1.0, 1.0 - 1e-9, 1.0 - 1e-9, 1.0],
    };
    let a2 = CscMatrix::block_diagonal(&[&a, &near]);
    let mut s2 = SparseLu::new_symmetric(&a2).unwrap();
    s2.set_mixed_precision(true);
    s2.factorize(&a2).unwrap();
    assert!(
        s2.is_cholesky(),
        "the f64 factorization after the f32 one failed"
    );
    let mut x2: Vec<f64> = (0..a2.nrows).map(|i| i as f64).collect();
    s2.solve_in_place(&mut x2).unwrap();
    assert!(x2.iter().all(|v| v.is_finite()));
}
