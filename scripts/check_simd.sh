#!/usr/bin/env bash
# The structured tangent's SIMD bodies are SIMD: disassembles a release binary that links the
# kernels (default: examples/assembly_time, which `cargo test --release` builds anyway) and
# fails unless every instance of
#   ancf_core::kernel::simd::x86::planes_avx512  has >= 36 packed FMAs on zmm registers,
#   ancf_core::kernel::simd::x86::planes_avx2    has >= 36 packed FMAs on ymm registers (no zmm),
# and neither has a scalar FMA (vfmadd...sd). One body holds the loops with and without the
# A/B term: 26 + 18 packed FMAs when both are vectorized, so a scalar loop falls below 36.
# Then the supernodal solves' product loop (examples/solve_time links it):
#   ancf_core::supernodal::add_columns's AVX-512 clone has packed zmm multiplies, its AVX2 clone
#   packed ymm ones (>= 8 each: four columns of multiply-adds, unfused by design);
#   ancf_core::supernodal::sub_dots's AVX-512 and AVX2 clones (the backward solve's dots, four
#   partial sums per column: one ymm register) have packed ymm multiplies and no xmm ones.
# And the fluid's batched stress (kernel/fluid.rs) in the force kernel: at least 4 AVX-512
#   instances of ancf_core::kernel::element_forces divide in zmm (one vdivpd per block of points).
#
#   bash scripts/check_simd.sh [BINARY]
#
# Skips (exit 0, with a message) on a machine that is not x86_64 or has no objdump (binutils).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "$(uname -m)" != x86_64 ]; then
    echo "check_simd: skipped (not x86_64: the portable scalar body is the only one)"
    exit 0
fi
if ! command -v objdump >/dev/null 2>&1; then
    echo "check_simd: skipped (objdump not found: install binutils to check the SIMD kernels)"
    exit 0
fi
bin=${1:-}
if [ -z "$bin" ]; then
    bin=target/release/examples/assembly_time
    cargo build --release --quiet -p ancf-core --example assembly_time
fi

objdump -d --no-show-raw-insn -C "$bin" | awk '
function finish() {
    if (name == "") return
    if (name == "ancf_core::kernel::simd::x86::planes_avx512") {
        n512++
        if (zmm < 36 || sd > 0) { bad = 1; printf "check_simd: FAIL %s instance %d: %d zmm FMAs (want >= 36), %d scalar\n", name, n512, zmm, sd }
        else printf "check_simd: ok   %s instance %d: %d zmm FMAs\n", name, n512, zmm
    } else if (name == "ancf_core::kernel::simd::x86::planes_avx2") {
        n256++
        if (ymm < 36 || zmm > 0 || sd > 0) { bad = 1; printf "check_simd: FAIL %s instance %d: %d ymm FMAs (want >= 36), %d zmm, %d scalar\n", name, n256, ymm, zmm, sd }
        else printf "check_simd: ok   %s instance %d: %d ymm FMAs\n", name, n256, ymm
    }
    name = ""
}
/^[0-9a-f]+ <.*>:$/ {
    finish()
    name = $0; sub(/^[0-9a-f]+ </, "", name); sub(/>:$/, "", name)
    zmm = 0; ymm = 0; sd = 0
    next
}
/vfn?m(add|sub)[0-9]+pd/ { if ($0 ~ /%zmm/) zmm++; else if ($0 ~ /%ymm/) ymm++ }
/vfn?m(add|sub)[0-9]+sd/ { sd++ }
END {
    finish()
    if (n512 == 0) { bad = 1; print "check_simd: FAIL no planes_avx512 in the binary" }
    if (n256 == 0) { bad = 1; print "check_simd: FAIL no planes_avx2 in the binary" }
    exit bad
}'

solves=target/release/examples/solve_time
if [ -z "${1:-}" ]; then
    cargo build --release --quiet -p ancf-core --example solve_time
fi
if [ -x "$solves" ]; then
    objdump -d --no-show-raw-insn -C "$solves" | awk '
    /^[0-9a-f]+ <.*>:$/ { name = $0; sub(/^[0-9a-f]+ </, "", name); sub(/>:$/, "", name); next }
    name ~ /^ancf_core::supernodal::add_columns::add_columns_avx512/ && /vmulp[sd].*%zmm/ { z++ }
    name ~ /^ancf_core::supernodal::add_columns::add_columns_avx2/ && /vmulp[sd].*%ymm/ { y++ }
    name ~ /^ancf_core::supernodal::sub_dots::sub_dots_avx(512|2)/ && /vmulpd.*%ymm/ { d++ }
    name ~ /^ancf_core::supernodal::sub_dots::sub_dots_avx(512|2)/ && /vmulpd.*%xmm/ { dx++ }
    END {
        bad = 0
        if (z < 8) { bad = 1; printf "check_simd: FAIL add_columns AVX-512: %d zmm multiplies (want >= 8)\n", z }
        else printf "check_simd: ok   add_columns AVX-512: %d zmm multiplies\n", z
        if (y < 8) { bad = 1; printf "check_simd: FAIL add_columns AVX2: %d ymm multiplies (want >= 8)\n", y }
        else printf "check_simd: ok   add_columns AVX2: %d ymm multiplies\n", y
        if (d < 16 || dx > 0) { bad = 1; printf "check_simd: FAIL sub_dots AVX-512/AVX2: %d ymm multiplies (want >= 16), %d xmm\n", d, dx }
        else printf "check_simd: ok   sub_dots AVX-512/AVX2: %d ymm multiplies\n", d
        exit bad
    }'
else
    echo "check_simd: skipped the solves (no $solves)"
fi

# the fluid's batched stress: its one division per point is packed (zmm) in the AVX-512 force
# kernels, one instance per element kind at least (4); the instances of other laws are not
# told apart by name (a law that divides per point, e.g. through nalgebra's inverse, does so
# in scalar there, which is not counted against this)
objdump -d --no-show-raw-insn -C "$bin" | awk '
function finish() { if (inf && z > 0) inst++; inf = 0; z = 0 }
/^[0-9a-f]+ <.*>:$/ {
    finish(); name = $0; sub(/^[0-9a-f]+ </, "", name); sub(/>:$/, "", name)
    inf = (name ~ /^ancf_core::kernel::element_forces::element_forces_avx512/); next
}
inf && /vdivpd.*%zmm/ { z++ }
END {
    finish()
    if (inst < 4) { printf "check_simd: FAIL element_forces AVX-512 (fluid stress): %d instances divide in zmm (want >= 4)\n", inst; exit 1 }
    printf "check_simd: ok   element_forces AVX-512 (fluid stress): %d instances divide in zmm\n", inst
}'
