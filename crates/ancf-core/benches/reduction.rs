//! `cargo bench -p ancf-core --bench reduction`
//!
//! Time and memory of building and reducing all-interface curvature continuity on n x n x n brick
//! blocks, with nnz(B) per column (printed table; one run each, these are seconds-long jobs).
//! Memory: the growth of the process's peak resident set (VmHWM) across the step.

use ancf_core::{Constraints, ElementKind, Mesh};
use std::sync::Arc;
use std::time::Instant;

fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM")).map(|l| {
                l.split_whitespace()
                    .nth(1)
                    .unwrap_or("0")
                    .parse::<f64>()
                    .unwrap_or(0.0)
            })
        })
        .unwrap_or(0.0)
        / 1024.0
}

fn main() {
    let sizes: Vec<usize> = std::env::args().filter_map(|a| a.parse().ok()).collect();
    let sizes = if sizes.is_empty() {
        vec![2, 6, 12]
    } else {
        sizes
    };
    println!("cells      n_full    rows     rank  n_reduced  redundant  build_s  reduce_s  nnz(B)  nnz/col  max/col  peak_MB");
    for n in sizes {
        let mesh =
            Arc::new(Mesh::box_mesh([1.0; 3], [n; 3], ElementKind::Brick3843, [0.0; 3]).unwrap());
        let t0 = Instant::now();
        let mut c = Constraints::new(mesh.clone());
        let rows = c.curvature_continuity_on_interfaces().unwrap();
        let build = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let red = c.reduce().unwrap();
        let reduce = t1.elapsed().as_secs_f64();
        let b = &red.b;
        let max_col = (0..b.ncols)
            .map(|k| b.col_ptr[k + 1] - b.col_ptr[k])
            .max()
            .unwrap_or(0);
        println!(
            "{n:2}x{n:2}x{n:2} {:9} {rows:8} {:8} {:9} {:10} {build:8.3} {reduce:9.3} {:8} {:8.2} {max_col:8} {:8.1}",
            red.n_full,
            red.rank,
            red.n_reduced,
            red.redundant.len(),
            b.nnz(),
            b.nnz() as f64 / b.ncols.max(1) as f64,
            peak_rss_mb()
        );
    }
}
