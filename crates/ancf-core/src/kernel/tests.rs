//! The kernels' unit tests (kernel.rs).

use super::*;
use crate::{ElementKind, Mesh, Model, NeoHookean, NewtonianFluid, SaintVenantKirchhoff};
use std::sync::Arc;

/// The structured tangent by its definition, point by point and block by block in plain
/// arithmetic: `K_ab = c1 u_a u_b^T + c2 u_b u_a^T + (g_a.A g_b) B + (g_a.Sg g_b) I`.
fn reference<const NF: usize>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: &[[f64; NF]; 3],
    mat: &dyn Material,
    damping: bool,
) -> Vec<f64> {
    let mut k = vec![0.0; 9 * NF * NF];
    for q in 0..geo.nq {
        let (f, fd) = (
            deformation_gradient(geo, q, x),
            deformation_gradient(geo, q, v),
        );
        let t = if damping {
            mat.damping_terms(&f, &fd).expect("a rate-dependent law")
        } else {
            mat.tangent_terms(&f, &fd)
        }
        .scaled(geo.wdet[q]);
        let (am, bm) = t.ab.unwrap_or((Matrix3::zeros(), Matrix3::zeros()));
        let (g0, g1, g2) = geo.g_rows(q);
        let g = |a: usize| nalgebra::Vector3::new(g0[a], g1[a], g2[a]);
        for a in 0..NF {
            for b in 0..NF {
                let (ua, ub) = (t.l * g(a), t.l * g(b));
                let (ga, gs) = (g(a).dot(&(am * g(b))), g(a).dot(&(t.sg * g(b))));
                let blk = ua * ub.transpose() * t.c1
                    + ub * ua.transpose() * t.c2
                    + bm * ga
                    + Matrix3::identity() * gs;
                for i in 0..3 {
                    for kk in 0..3 {
                        k[((3 * i + kk) * NF + a) * NF + b] += blk[(i, kk)];
                    }
                }
            }
        }
    }
    k
}

/// Every SIMD level this CPU runs gives the same bits as the scalar body (same fused
/// operations in the same order), and all agree with the definition to 1e-12 of the largest
/// entry, on every block a <= b (the planes start as NaN: an entry left out fails).
fn levels_agree<const NF: usize>(kind: ElementKind, mat: Arc<dyn Material>, damping: bool) {
    let mesh = Mesh::box_mesh([1.0, 0.8, 0.6], [1, 1, 1], kind, [0.0; 3]).unwrap();
    let m = Model::new(Arc::new(mesh), mat.clone()).unwrap();
    let mut e = m.mesh().reference_state().to_vec();
    for (i, v) in e.iter_mut().enumerate() {
        *v += 0.05 * (0.37 * i as f64).sin();
    }
    let vel: Vec<f64> = (0..e.len())
        .map(|i| 0.3 * (0.21 * i as f64).cos())
        .collect();
    let (geo, x, v) = (
        m.geometry().of(0),
        m.mesh().gather::<NF>(0, &e),
        m.mesh().gather::<NF>(0, &vel),
    );
    let want = reference::<NF>(geo, &x, &v, mat.as_ref(), damping);
    let scale = want.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let mut first: Option<Vec<f64>> = None;
    let levels = simd::Level::available();
    for &level in &levels {
        let mut ws = Workspace::default();
        let mut planes = vec![f64::NAN; 9 * NF * NF];
        let terms = |_: usize, f: &Matrix3<f64>, fd: &Matrix3<f64>| {
            if damping {
                mat.damping_terms(f, fd).unwrap_or_else(TangentTerms::zero)
            } else {
                mat.tangent_terms(f, fd)
            }
        };
        tangent_body::<NF>(geo, &x, Some(&v), terms, level, &mut ws, &mut planes);
        for p in 0..9 {
            for a in 0..NF {
                for b in a..NF {
                    let n = (p * NF + a) * NF + b;
                    let err = (planes[n] - want[n]).abs();
                    assert!(
                        err <= 1e-12 * scale,
                        "{kind:?} {level:?} plane {p} a {a} b {b}: {} vs {} (scale {scale})",
                        planes[n],
                        want[n]
                    );
                    if let Some(f) = &first {
                        assert_eq!(
                            f[n].to_bits(),
                            planes[n].to_bits(),
                            "{kind:?} {level:?} entry {n}"
                        );
                    }
                }
            }
        }
        first.get_or_insert(planes);
    }
    assert!(
        levels.len() >= 2
            || !cfg!(target_arch = "x86_64")
            || !std::arch::is_x86_feature_detected!("avx2")
    );
}

#[test]
fn simd_levels_agree_with_the_definition() {
    let svk = || Arc::new(SaintVenantKirchhoff::new(1.2e6, 0.3, 1500.0).unwrap());
    let nh = Arc::new(NeoHookean::new(1.2e6, 0.3, 1500.0).unwrap());
    let fluid = Arc::new(NewtonianFluid::new(1000.0, 1.0, 1.0e6, 0.5).unwrap());
    levels_agree::<32>(ElementKind::Brick3843, svk(), false);
    levels_agree::<32>(ElementKind::Brick3843, nh.clone(), false);
    levels_agree::<32>(ElementKind::Brick3843, fluid.clone(), true);
    levels_agree::<16>(ElementKind::TetAncf, svk(), false);
    levels_agree::<4>(ElementKind::Tet4, svk(), false);
    levels_agree::<8>(ElementKind::Hex8, nh, false);
}

/// The build keeps `.cargo/config.toml`'s cfg (a RUSTFLAGS variable would replace it and
/// silently send Skylake-class CPUs back to the AVX2 kernels).
#[test]
// the constant is the point: it is the build's configuration
#[allow(clippy::assertions_on_constants)]
fn avx512_dispatch_cfg_is_set() {
    assert!(
        cfg!(multiversion_allow_slow_avx512),
        "built without --cfg multiversion_allow_slow_avx512 (RUSTFLAGS replaces \
         .cargo/config.toml's rustflags: add it there)"
    );
}
