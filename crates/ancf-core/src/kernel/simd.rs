//! The structured tangent's main loop (the `K_ik[a][b]` planes) in explicit SIMD: AVX-512
//! (blocks of 8 b's, one zmm register per plane), AVX2 + FMA (blocks of 4 b's, one ymm per
//! plane, the planes in two passes so that the accumulators fit the 16 registers), and a
//! portable scalar body for every other target. All three run the same fused operations in the
//! same order for every entry, so they give the same bits (a test checks it); the choice is
//! made at run time from the CPU ([`level`]).
//!
//! ## The 21-multiply-add form
//! Per point q and pair (a, b), with the per-(q, a) scalars `p = (c1 + c2) u_a`,
//! `m = (c1 - c2) u_a`, `alpha = A^T g_a`, `sigma = Sg^T g_a` and the lanes `u_b`, `g_b`, the
//! c1/c2 part of a block, `c1 u_a u_b^T + c2 u_b u_a^T`, is accumulated as its diagonal
//! `p_i u_b[i]`, the sums `Sigma_ik = K_ik + K_ki = p_i u_b[k] + p_k u_b[i]` and the differences
//! `Delta_ik = K_ik - K_ki = m_i u_b[k] - m_k u_b[i]` (i < k): 3 + 6 + 6 = 15 multiply-adds
//! instead of 18, and the symmetric `B` enters the 6 symmetric accumulators only (6 instead of 9):
//! 21 multiply-adds where the plain form takes 27. With the two quadratic forms
//! `g_a.A g_b = alpha.g_b` (3) and `g_a.Sg g_b = sigma.g_b` (3, into its own accumulator added
//! to the diagonal at the end, instead of once per point and diagonal plane) a lane costs 27
//! operations per point, against 36. At the end `K_ik = (Sigma + Delta) / 2`,
//! `K_ki = (Sigma - Delta) / 2` (the halving is exact). 10 accumulators per block of lanes.
//!
//! `ANCF_KERNEL_SIMD=avx2` (or `scalar`) caps the level, for benchmarks and for checking the
//! AVX2 body on an AVX-512 machine; the results do not change with it.

use std::sync::OnceLock;

/// Rows of the per-(q, a) scalar table: `p` (0..3), `m` (3..6), `alpha` (6..9), `sigma` (9..12).
pub(super) const ROWS: usize = 12;

/// The instruction sets the planes loop has a body for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Level {
    /// Portable scalar code (any target).
    Scalar,
    /// AVX2 + FMA, 4 lanes per register.
    Avx2,
    /// AVX-512 F/VL/DQ + FMA, 8 lanes per register.
    Avx512,
}

impl Level {
    /// The levels this CPU runs, lowest first (for the tests).
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn available() -> Vec<Level> {
        [Level::Scalar, Level::Avx2, Level::Avx512]
            .into_iter()
            .filter(|l| *l <= detected())
            .collect()
    }
}

fn detected() -> Level {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        if has!("avx512f") && has!("avx512vl") && has!("avx512dq") && has!("fma") {
            return Level::Avx512;
        }
        if has!("avx2") && has!("fma") {
            return Level::Avx2;
        }
    }
    Level::Scalar
}

/// The level the kernels run at: the CPU's, capped by `ANCF_KERNEL_SIMD` (`avx512`, `avx2`,
/// `scalar`; anything else is ignored). Read once per process.
pub(crate) fn level() -> Level {
    static LEVEL: OnceLock<Level> = OnceLock::new();
    *LEVEL.get_or_init(|| {
        let cap = match std::env::var("ANCF_KERNEL_SIMD").as_deref() {
            Ok("scalar") => Level::Scalar,
            Ok("avx2") => Level::Avx2,
            _ => Level::Avx512,
        };
        detected().min(cap)
    })
}

/// The block of b's (the lanes of a pass) of the body at `level` for NF functions.
pub(crate) fn block_width<const NF: usize>(level: Level) -> usize {
    match level {
        Level::Avx512 if NF.is_multiple_of(8) => 8,
        _ if NF.is_multiple_of(4) => 4,
        _ => 1,
    }
}

/// The inputs of the planes loop for one element (see the module docs).
pub(crate) struct PlaneInputs<'a> {
    /// Points.
    pub nq: usize,
    /// The stride of q in `sc` (nq or more).
    pub qs: usize,
    /// `sc[(a ROWS + r) qs + q]`: the per-(q, a) scalars.
    pub sc: &'a [f64],
    /// `bm[6 q..]`: `B_00, B_11, B_22, 2 B_01, 2 B_02, 2 B_12` (weighted).
    pub bm: &'a [f64],
    /// `lanes[((c nq + q) 6 + j) W + l]` for the block c of `W =` [`block_width`] b's:
    /// `g_b[j]` (j < 3) and `u_b[j - 3] = (L g_b)[j - 3]` of `b = c W + l`.
    pub lanes: &'a [f64],
    /// Whether the `A`/`B` term is present.
    pub has_b: bool,
}

/// Fill `planes[((3 i + k) NF + a) NF + b]` for every a and every b of the blocks of
/// [`block_width`] that reach `b >= a`, at `level` (which the CPU must run: [`level`] or one
/// below).
pub(crate) fn planes<const NF: usize>(level: Level, inp: &PlaneInputs, planes: &mut [f64]) {
    let nq = inp.nq;
    assert!(
        inp.qs >= nq
            && inp.sc.len() >= ROWS * inp.qs * NF
            && inp.bm.len() >= 6 * nq
            && inp.lanes.len() >= 6 * nq * NF
            && planes.len() >= 9 * NF * NF,
        "planes: buffers too short for {nq} points and {NF} functions"
    );
    assert!(
        level <= detected(),
        "planes: level {level:?} above the CPU's"
    );
    let p = Ptrs {
        nq,
        qs: inp.qs,
        sc: inp.sc.as_ptr(),
        bm: inp.bm.as_ptr(),
        lanes: inp.lanes.as_ptr(),
        out: planes.as_mut_ptr(),
    };
    // SAFETY: the buffers hold what the loops index (asserted above), the lanes are in blocks
    // of `block_width` (the arms below) and the CPU runs `level`.
    unsafe {
        match (level, block_width::<NF>(level)) {
            #[cfg(target_arch = "x86_64")]
            (Level::Avx512, 8) => x86::planes_avx512::<NF>(&p, inp.has_b),
            #[cfg(target_arch = "x86_64")]
            (Level::Avx512 | Level::Avx2, 4) => x86::planes_avx2::<NF>(&p, inp.has_b),
            (_, 4) => dispatch_b::<Scalar, NF, 4, true>(&p, inp.has_b),
            _ => dispatch_b::<Scalar, NF, 1, true>(&p, inp.has_b),
        }
    }
}

/// Raw views of [`PlaneInputs`] and the output.
pub(super) struct Ptrs {
    pub(super) nq: usize,
    /// The stride of q in `sc` (nq or more).
    pub(super) qs: usize,
    pub(super) sc: *const f64,
    pub(super) bm: *const f64,
    pub(super) lanes: *const f64,
    pub(super) out: *mut f64,
}

/// One SIMD register type: the operations the loop uses (all fused where named so).
pub(super) trait Lanes {
    type V: Copy;
    /// f64 lanes per register.
    const N: usize;
    unsafe fn zero() -> Self::V;
    unsafe fn splat(p: *const f64) -> Self::V;
    unsafe fn load(p: *const f64) -> Self::V;
    unsafe fn store(p: *mut f64, v: Self::V);
    /// `a b + c`, one rounding.
    unsafe fn fma(a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// `c - a b`, one rounding.
    unsafe fn fnma(a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V;
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V;
    unsafe fn sub(a: Self::V, b: Self::V) -> Self::V;
}

/// The portable body: one f64 per "register".
pub(super) struct Scalar;

impl Lanes for Scalar {
    type V = f64;
    const N: usize = 1;
    #[inline(always)]
    unsafe fn zero() -> f64 {
        0.0
    }
    #[inline(always)]
    unsafe fn splat(p: *const f64) -> f64 {
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn load(p: *const f64) -> f64 {
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn store(p: *mut f64, v: f64) {
        unsafe { *p = v }
    }
    #[inline(always)]
    unsafe fn fma(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
    #[inline(always)]
    unsafe fn fnma(a: f64, b: f64, c: f64) -> f64 {
        (-a).mul_add(b, c)
    }
    #[inline(always)]
    unsafe fn mul(a: f64, b: f64) -> f64 {
        a * b
    }
    #[inline(always)]
    unsafe fn add(a: f64, b: f64) -> f64 {
        a + b
    }
    #[inline(always)]
    unsafe fn sub(a: f64, b: f64) -> f64 {
        a - b
    }
}

/// The loop with `has_b` as a constant, `R` registers of lanes per plane (blocks of
/// `W = R N` b's); `ONE_PASS`: all 10 accumulators at once, else the symmetric ones (diagonal,
/// sums) in a first pass and the differences and the `Sg` term in a second.
#[inline(always)]
pub(super) unsafe fn dispatch_b<L: Lanes, const NF: usize, const R: usize, const ONE_PASS: bool>(
    p: &Ptrs,
    has_b: bool,
) {
    unsafe {
        match has_b {
            true => blocks::<L, NF, R, true, ONE_PASS>(p),
            false => blocks::<L, NF, R, false, ONE_PASS>(p),
        }
    }
}

#[inline(always)]
unsafe fn blocks<L: Lanes, const NF: usize, const R: usize, const HAS_B: bool, const ONE: bool>(
    p: &Ptrs,
) {
    let w = R * L::N;
    // the block of b's outermost: its lanes (6 nq W values) stay in cache while the a's pass
    for bc in 0..NF / w {
        for a in 0..((bc + 1) * w).min(NF) {
            unsafe {
                if ONE {
                    block::<L, NF, R, HAS_B, true, true>(p, a, bc);
                } else {
                    block::<L, NF, R, HAS_B, true, false>(p, a, bc);
                    block::<L, NF, R, HAS_B, false, true>(p, a, bc);
                }
            }
        }
    }
}

/// The pairs i < k of the sums and differences.
const PAIRS: [(usize, usize); 3] = [(0, 1), (0, 2), (1, 2)];
static HALF: f64 = 0.5;

/// One (a, block of `R N` b's from `b0`): the sum over the points, innermost, of the pass's
/// accumulators (`SYM`: diagonal and sums; `ANTI`: differences and the `Sg` term), then the
/// planes. An `ANTI` pass without `SYM` finds the diagonal and the sums in the planes (written
/// by the `SYM` pass before it) and finishes them.
#[inline(always)]
unsafe fn block<
    L: Lanes,
    const NF: usize,
    const R: usize,
    const HAS_B: bool,
    const SYM: bool,
    const ANTI: bool,
>(
    p: &Ptrs,
    a: usize,
    bc: usize,
) {
    let (n, nq) = (L::N, p.nq);
    let (w, b0) = (R * L::N, bc * R * L::N);
    // SAFETY (the whole body): q < nq, a < NF, b0 + R N <= NF and the rows/planes are inside
    // the lengths `planes` asserted; the CPU runs L's instructions (the caller's contract).
    unsafe {
        let z = L::zero();
        let (mut d, mut s, mut t, mut gs) = ([[z; R]; 3], [[z; R]; 3], [[z; R]; 3], [z; R]);
        for q in 0..p.nq {
            let sc = p.sc.add(a * ROWS * p.qs + q);
            let row = |r: usize| L::splat(sc.add(r * p.qs));
            let (lq, bq) = (p.lanes.add((bc * nq + q) * 6 * w), p.bm.add(6 * q));
            let (pv, mv) = ([row(0), row(1), row(2)], [row(3), row(4), row(5)]);
            let (al, sg) = ([row(6), row(7), row(8)], [row(9), row(10), row(11)]);
            let bb: [L::V; 6] = std::array::from_fn(|m| L::splat(bq.add(m)));
            for r in 0..R {
                let o = r * n;
                let g = [0, 1, 2].map(|j| L::load(lq.add(j * w + o)));
                let u = [3, 4, 5].map(|j| L::load(lq.add(j * w + o)));
                if SYM {
                    let ga = if HAS_B {
                        L::fma(al[0], g[0], L::fma(al[1], g[1], L::mul(al[2], g[2])))
                    } else {
                        z
                    };
                    for i in 0..3 {
                        let v = L::fma(pv[i], u[i], d[i][r]);
                        d[i][r] = if HAS_B { L::fma(bb[i], ga, v) } else { v };
                    }
                    for (c, &(i, k)) in PAIRS.iter().enumerate() {
                        let v = L::fma(pv[k], u[i], L::fma(pv[i], u[k], s[c][r]));
                        s[c][r] = if HAS_B { L::fma(bb[3 + c], ga, v) } else { v };
                    }
                }
                if ANTI {
                    for (c, &(i, k)) in PAIRS.iter().enumerate() {
                        t[c][r] = L::fnma(mv[k], u[i], L::fma(mv[i], u[k], t[c][r]));
                    }
                    gs[r] = L::fma(sg[0], g[0], L::fma(sg[1], g[1], L::fma(sg[2], g[2], gs[r])));
                }
            }
        }
        let out = |i: usize, k: usize, o: usize| p.out.add(((3 * i + k) * NF + a) * NF + b0 + o);
        let half = L::splat(&HALF);
        for r in 0..R {
            let o = r * n;
            if !ANTI {
                for i in 0..3 {
                    L::store(out(i, i, o), d[i][r]);
                }
                for (c, &(i, k)) in PAIRS.iter().enumerate() {
                    L::store(out(i, k, o), s[c][r]);
                }
                continue;
            }
            for i in 0..3 {
                let di = if SYM { d[i][r] } else { L::load(out(i, i, o)) };
                L::store(out(i, i, o), L::add(di, gs[r]));
            }
            for (c, &(i, k)) in PAIRS.iter().enumerate() {
                let sum = if SYM { s[c][r] } else { L::load(out(i, k, o)) };
                L::store(out(i, k, o), L::mul(half, L::add(sum, t[c][r])));
                L::store(out(k, i, o), L::mul(half, L::sub(sum, t[c][r])));
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub(super) mod x86 {
    //! The AVX-512 and AVX2 register types and the two compiled bodies.
    use super::{dispatch_b, Lanes, Ptrs};
    use std::arch::x86_64::*;

    /// zmm: 8 lanes.
    pub(in super::super) struct Zmm;
    /// ymm: 4 lanes.
    pub(in super::super) struct Ymm;

    macro_rules! lanes {
        ($t:ty, $v:ty, $n:expr, $zero:ident, $splat:ident, $load:ident, $store:ident, $fma:ident,
         $fnma:ident, $mul:ident, $add:ident, $sub:ident) => {
            impl Lanes for $t {
                type V = $v;
                const N: usize = $n;
                #[inline(always)]
                unsafe fn zero() -> $v {
                    unsafe { $zero() }
                }
                #[inline(always)]
                unsafe fn splat(p: *const f64) -> $v {
                    unsafe { $splat(*p) }
                }
                #[inline(always)]
                unsafe fn load(p: *const f64) -> $v {
                    unsafe { $load(p) }
                }
                #[inline(always)]
                unsafe fn store(p: *mut f64, v: $v) {
                    unsafe { $store(p, v) }
                }
                #[inline(always)]
                unsafe fn fma(a: $v, b: $v, c: $v) -> $v {
                    unsafe { $fma(a, b, c) }
                }
                #[inline(always)]
                unsafe fn fnma(a: $v, b: $v, c: $v) -> $v {
                    unsafe { $fnma(a, b, c) }
                }
                #[inline(always)]
                unsafe fn mul(a: $v, b: $v) -> $v {
                    unsafe { $mul(a, b) }
                }
                #[inline(always)]
                unsafe fn add(a: $v, b: $v) -> $v {
                    unsafe { $add(a, b) }
                }
                #[inline(always)]
                unsafe fn sub(a: $v, b: $v) -> $v {
                    unsafe { $sub(a, b) }
                }
            }
        };
    }
    lanes!(
        Zmm,
        __m512d,
        8,
        _mm512_setzero_pd,
        _mm512_set1_pd,
        _mm512_loadu_pd,
        _mm512_storeu_pd,
        _mm512_fmadd_pd,
        _mm512_fnmadd_pd,
        _mm512_mul_pd,
        _mm512_add_pd,
        _mm512_sub_pd
    );
    lanes!(
        Ymm,
        __m256d,
        4,
        _mm256_setzero_pd,
        _mm256_set1_pd,
        _mm256_loadu_pd,
        _mm256_storeu_pd,
        _mm256_fmadd_pd,
        _mm256_fnmadd_pd,
        _mm256_mul_pd,
        _mm256_add_pd,
        _mm256_sub_pd
    );

    /// The AVX-512 body: blocks of 8 b's, one zmm per plane, all 10 accumulators in one pass.
    #[target_feature(enable = "avx512f,avx512vl,avx512dq,fma")]
    #[inline(never)]
    pub(in super::super) unsafe fn planes_avx512<const NF: usize>(p: &Ptrs, has_b: bool) {
        unsafe { dispatch_b::<Zmm, NF, 1, true>(p, has_b) }
    }

    /// The AVX2 body: blocks of 4 b's, one ymm per plane, the planes in two passes (6 and 4
    /// accumulators with the broadcasts fit the 16 registers; all 10 at once spill, and so do
    /// blocks of 8 in two registers per plane, 1.5x slower).
    #[target_feature(enable = "avx2,fma")]
    #[inline(never)]
    pub(in super::super) unsafe fn planes_avx2<const NF: usize>(p: &Ptrs, has_b: bool) {
        unsafe { dispatch_b::<Ymm, NF, 1, false>(p, has_b) }
    }
}
