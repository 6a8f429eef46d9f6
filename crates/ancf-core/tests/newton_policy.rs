//! The Newton policy of generalized-alpha (issue 22 point 1): the refactorization decision from
//! the contraction rate and a deterministic cost model, the stop on the estimated error, and the
//! iteration matrix kept when `c_K` changes in its last bits. The decisions in isolation, then a
//! run: the shipped two-brick sloshing tank with the locking-free form at k = 1e8 and tolerance
//! 1e-8 (the case whose matrix was refactorized in most steps), against the same run at
//! tolerance 1e-10, and with 1 and 2 threads.

use ancf_core::integrator::generalized_alpha::{CostModel, MatrixCycle, NewtonPolicy};
use ancf_core::scene::Scene;
use common::{col, run_scene, shipped, Rows};

mod common;

fn policy(iteration: f64, refresh: f64, fresh_rate: f64) -> NewtonPolicy {
    NewtonPolicy {
        costs: CostModel { iteration, refresh },
        fresh_rate,
    }
}

/// The geometric series of the corrections still to come, never below the correction itself.
#[test]
fn error_estimate_is_the_remaining_series() {
    assert_eq!(NewtonPolicy::error_estimate(1.0, None), 1.0);
    assert_eq!(NewtonPolicy::error_estimate(1.0, Some(0.1)), 1.0);
    assert!((NewtonPolicy::error_estimate(1.0, Some(0.75)) - 3.0).abs() < 1e-12);
    assert!(NewtonPolicy::error_estimate(1.0, Some(1.0)).is_infinite());
}

/// Refresh exactly when the stale matrix's iterations cost more than a fresh one's: at
/// theta = 0.5 from 1 down to 1e-6 the stale matrix needs 20 iterations; a fresh one (rate
/// 0.01, its first correction the remaining error 1) 1 + 3.
#[test]
fn refresh_weighs_the_costs() {
    let p = |refresh| policy(1.0, refresh, 0.01);
    assert_eq!(NewtonPolicy::iterations(0.5, 1.0, 1e-6), 20.0);
    assert_eq!(NewtonPolicy::iterations(0.01, 1.0, 1e-6), 3.0);
    // 20 > refresh + 4
    assert!(p(15.9).refresh(1.0, Some(0.5), 30, 1e-6));
    assert!(!p(16.1).refresh(1.0, Some(0.5), 30, 1e-6));
    // no rate yet: keep; no contraction: refresh; would not finish in the iterations left
    assert!(!p(0.0).refresh(1.0, None, 30, 1e-6));
    assert!(p(1e9).refresh(1.0, Some(NewtonPolicy::RATE_MAX), 30, 1e-6));
    assert!(p(1e9).refresh(1.0, Some(0.5), 19, 1e-6));
    assert!(!p(1e9).refresh(1.0, Some(0.5), 20, 1e-6));
    // converged already: nothing to gain
    assert!(!p(0.0).refresh(1e-7, Some(0.5), 30, 1e-6));
}

/// The replacement rule across steps: renew when the last step cost at least the average step
/// of the matrix's life, its assembly included; never after its first step, and a matrix that
/// stays as good as fresh is kept.
#[test]
fn renew_when_a_step_costs_more_than_the_average() {
    let p = policy(1.0, 20.0, 0.1);
    let cycle = |steps, iterations| MatrixCycle { steps, iterations };
    assert!(!p.renew(100, cycle(0, 0)));
    // 10 steps of 3 iterations: the average (20 + 30) / 10 = 5
    assert!(!p.renew(4, cycle(10, 30)));
    assert!(p.renew(5, cycle(10, 30)));
    // a dearer assembly keeps the matrix longer, a dearer iteration renews it sooner
    assert!(!policy(1.0, 40.0, 0.1).renew(5, cycle(10, 30)));
    assert!(policy(2.0, 20.0, 0.1).renew(4, cycle(10, 30)));
    assert!(!p.renew(3, cycle(1000, 3000)));
}

/// The calibrated model against the ratio refresh / iteration measured from the time split of
/// the benchmark runs (the counts of their first matrices): the falling cantilevers 32x1x1
/// (measured 22) and 6x6x6 (18-19), the 6x6x6 sloshing tank (20), the two-brick pendulum
/// (9-15), each within a factor 1.4.
#[test]
fn cost_model_matches_the_measured_ratios() {
    for (n, nnz, factor, measured) in [
        (1536, 216_576, 147_456, 22.0),
        (3528, 831_744, 2_135_808, 18.5),
        (3381, 754_965, 2_029_698, 20.0),
        (132, 13_968, 17_424, 12.0),
    ] {
        let c = CostModel::new(n, nnz, Some(factor));
        let ratio = c.refresh / c.iteration;
        assert!(
            ratio / measured < 1.4 && measured / ratio < 1.4,
            "n {n}: model {ratio:.1}, measured {measured}"
        );
    }
}

/// `c_K` of the steps `k dt - (k - 1) dt` on the grid differ in their last bits: the same matrix;
/// a halved step (a rejection) is not.
#[test]
fn grid_steps_keep_the_matrix() {
    let dt = 5e-3;
    let ck = |h: f64| h * h * 0.3;
    let mut changed = 0;
    for k in 2..1000 {
        let (h0, h1) = (
            (k - 1) as f64 * dt - (k - 2) as f64 * dt,
            k as f64 * dt - (k - 1) as f64 * dt,
        );
        changed += usize::from(h0 != h1);
        assert!(NewtonPolicy::same_matrix(ck(h0), ck(h1)));
    }
    assert!(changed > 100, "{changed}");
    assert!(!NewtonPolicy::same_matrix(ck(dt), ck(0.5 * dt)));
    assert!(!NewtonPolicy::same_matrix(ck(0.5 * dt), ck(dt)));
}

/// The model from counts: more factor entries cost more per iteration and per refresh; an
/// unknown factor is taken as 8 nnz.
#[test]
fn cost_model_grows_with_the_factor() {
    let a = CostModel::new(1000, 50_000, Some(100_000));
    let b = CostModel::new(1000, 50_000, Some(400_000));
    assert!(b.iteration > a.iteration && b.refresh > a.refresh);
    assert_eq!(
        CostModel::new(1000, 50_000, None),
        CostModel::new(1000, 50_000, Some(400_000))
    );
}

/// The shipped two-brick tank, mixed form at k = 1e8, 0.5 s (100 steps of 5e-3), no files.
fn mixed_tank(tolerance: &str) -> Scene {
    let text = shipped("sloshing_bricks_plain")
        .replace(
            "bulk_modulus = 1.0e6",
            "bulk_modulus = 1.0e8\nincompressibility = \"mixed\"",
        )
        .replace("t_end = 5.0", "t_end = 0.5")
        .replace("tolerance = 1e-6", &format!("tolerance = {tolerance}"))
        .replace("vtu_every = 20", "vtu_every = 0");
    Scene::from_toml(&text).unwrap()
}

fn gz(cols: &[String], rows: &Rows) -> Vec<f64> {
    let k = col(cols, "G_z");
    rows.iter().map(|(_, v)| v[k]).collect()
}

/// The factorizations are a small fraction of the steps (the legacy rule refactorized in over
/// half of them: every step whose size changed in its last bits, and every slow correction),
/// the iterations stay at a few per step, and the mass centre's height is the one of the run at
/// tolerance 1e-10 within 1e-6 of its range.
#[test]
fn mixed_tank_few_factorizations_same_answer() {
    let (cols, rows, rep) = run_scene(&mixed_tank("1e-8"));
    let (cols_ref, rows_ref, rep_ref) = run_scene(&mixed_tank("1e-10"));
    assert_eq!(rep.steps, 100);
    let (a, b) = (gz(&cols, &rows), gz(&cols_ref, &rows_ref));
    assert_eq!(a.len(), b.len());
    let range =
        b.iter().cloned().fold(f64::MIN, f64::max) - b.iter().cloned().fold(f64::MAX, f64::min);
    let diff = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "mixed tank 1e-8: {} steps, {} Newton, {} factorizations; 1e-10: {} Newton, {} factorizations; G_z range {range:.3e}, difference {diff:.2e}",
        rep.steps,
        rep.newton_iterations,
        rep.factorizations,
        rep_ref.newton_iterations,
        rep_ref.factorizations
    );
    assert!(range > 0.0);
    assert!(
        diff <= 1e-6 * range,
        "difference {diff:e} of range {range:e}"
    );
    // (the policy weighs the factorizations against the iterations they save, so a small
    // system like this one gets more of them than the 4 of the policy that kept its matrices
    // as long as each step alone allowed)
    assert!(
        rep.factorizations * 5 <= rep.steps,
        "{} factorizations in {} steps",
        rep.factorizations,
        rep.steps
    );
    // measured 3.9 per step with 15 matrices in 100 steps (the policy before the renewal
    // across steps: 6.5 with 4); `ANCF_NEWTON_POLICY=legacy` runs the rule before the policy
    assert!(
        rep.newton_iterations <= 5 * rep.steps,
        "{} iterations in {} steps",
        rep.newton_iterations,
        rep.steps
    );
}

/// The policy decides from counts and the iterates only: a run with 1 and with 2 threads takes
/// the same decisions and states, bitwise.
#[test]
fn policy_is_thread_count_independent() {
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run_scene(&mixed_tank("1e-8")))
    };
    let (c1, r1, s1) = run(1);
    let (c2, r2, s2) = run(2);
    assert_eq!(c1, c2);
    assert_eq!(
        (s1.newton_iterations, s1.factorizations),
        (s2.newton_iterations, s2.factorizations)
    );
    for ((t1, v1), (t2, v2)) in r1.iter().zip(&r2) {
        assert_eq!(t1.to_bits(), t2.to_bits());
        assert!(v1.iter().zip(v2).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}
