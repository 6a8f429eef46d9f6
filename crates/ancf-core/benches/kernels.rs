//! `cargo bench -p ancf-core --bench kernels`
//!
//! Internal forces and tangent stiffness of brick meshes with 8, 64 and 512 elements at a deformed
//! state, on 1 and 2 threads (criterion reports time per call; throughput is in elements, so
//! "elem/s" inverts to microseconds per element), and one static cantilever solve end to end.

use ancf_core::loads::{nodes_on_plane, traction_forces};
use ancf_core::{
    ElementKind, Mesh, Model, NewtonianFluid, SaintVenantKirchhoff, StaticOptions, StaticProblem,
};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::sync::Arc;

#[path = "../examples/common/brick_state.rs"]
mod brick_state;
use brick_state::{deformed, model};

fn bench_kernels(c: &mut Criterion) {
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for cells in [2usize, 4, 8] {
            let m = model(cells);
            let e = deformed(&m);
            let n_el = m.mesh().n_elements() as u64;
            let mut g = c.benchmark_group(format!("brick_forces_{threads}t"));
            g.throughput(Throughput::Elements(n_el));
            g.bench_with_input(BenchmarkId::from_parameter(n_el), &e, |b, e| {
                b.iter(|| pool.install(|| m.internal_forces(e).unwrap()))
            });
            g.finish();
            let mut g = c.benchmark_group(format!("brick_tangent_{threads}t"));
            g.throughput(Throughput::Elements(n_el));
            if cells == 8 {
                g.sample_size(10);
            }
            let mut k = m.pattern();
            g.bench_with_input(BenchmarkId::from_parameter(n_el), &e, |b, e| {
                b.iter(|| {
                    pool.install(|| {
                        k.values.fill(0.0);
                        m.add_tangent(e, None, 1.0, &mut k).unwrap()
                    })
                })
            });
            g.finish();
        }
    }
}

/// One element's kernels alone (no assembly): the per-element cost comparable to Chrono's
/// element-level numbers.
fn bench_element(c: &mut Criterion) {
    use ancf_core::kernel::{element_forces, element_tangent, element_tangent_general, Workspace};
    fn one<const NF: usize>(c: &mut Criterion, kind: ElementKind, name: &str) {
        let mesh = Mesh::box_mesh([1.0, 1.0, 1.0], [1, 1, 1], kind, [0.0; 3]).unwrap();
        let svk = Arc::new(SaintVenantKirchhoff::new(1.2e6, 0.3, 1500.0).unwrap());
        let m = Model::new(Arc::new(mesh), svk.clone()).unwrap();
        let e = deformed(&m);
        let geo = m.geometry().of(0);
        let x = m.mesh().gather::<NF>(0, &e);
        let mut ws = Workspace::default();
        let mut f = [[0.0; NF]; 3];
        let mut planes = vec![0.0; 9 * NF * NF];
        let mut g = c.benchmark_group(format!("element_{name}"));
        g.bench_function("forces", |b| {
            b.iter(|| element_forces::<NF, _>(geo, &x, None, svk.as_ref(), &mut ws, &mut f))
        });
        g.bench_function("tangent", |b| {
            b.iter(|| element_tangent::<NF, _>(geo, &x, None, svk.as_ref(), &mut ws, &mut planes))
        });
        // the general kernel (all blocks, full 9x9 material tangent) on a moving fluid
        let fluid = NewtonianFluid::new(1000.0, 1.0, 1.0e6, 0.0).unwrap();
        let v = m.mesh().gather::<NF>(0, &deformed(&m));
        g.bench_function("tangent_general_fluid", |b| {
            b.iter(|| {
                element_tangent_general::<NF, _>(geo, &x, Some(&v), &fluid, &mut ws, &mut planes)
            })
        });
        g.finish();
    }
    one::<32>(c, ElementKind::Brick3843, "brick3843");
    one::<16>(c, ElementKind::TetAncf, "tet_ancf");
    one::<4>(c, ElementKind::Tet4, "tet4");
}

fn bench_static(c: &mut Criterion) {
    let mesh = Arc::new(
        Mesh::box_mesh(
            [1.0, 0.1, 0.1],
            [16, 1, 1],
            ElementKind::Brick3843,
            [0.0; 3],
        )
        .unwrap(),
    );
    let m = Model::new(
        mesh.clone(),
        Arc::new(SaintVenantKirchhoff::new(1.0e7, 0.3, 1000.0).unwrap()),
    )
    .unwrap();
    let fixed = m
        .node_dofs(&nodes_on_plane(&mesh, 0, 0.0).unwrap())
        .unwrap();
    let forces = traction_forces(&mesh, 0, 1.0, &|_| [0.0, 0.0, -100.0]).unwrap();
    let p = StaticProblem {
        fixed_dofs: fixed,
        forces: Some(forces),
        ..Default::default()
    };
    let mut g = c.benchmark_group("static_cantilever_16x1x1");
    g.sample_size(20);
    g.bench_function("solve", |b| {
        b.iter(|| m.solve_static(&p, &StaticOptions::default()).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench_element, bench_kernels, bench_static);
criterion_main!(benches);
