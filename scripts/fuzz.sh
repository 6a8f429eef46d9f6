#!/usr/bin/env bash
# Runs each cargo-fuzz target of fuzz/ for SECONDS (default 300) under libFuzzer, nice'd, one
# thread, and prints the executions and findings per target (also in fuzz/work/summary.txt).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     # targets: scene_toml scene_json mesh_arrays
#
# Installs cargo-fuzz if it is missing. Uses the nightly toolchain when rustup has one, else the
# stable one with RUSTC_BOOTSTRAP=1 (cargo-fuzz passes unstable flags). FUZZ_SANITIZER picks the
# sanitizer (default "none": the crates are safe Rust bar colouring.rs's SharedMut, and libFuzzer
# runs about twice as fast without ASan; "address" for a run that checks that too).
# The committed seeds (fuzz/corpus/<target>/) are read only; the corpus the run grows goes to
# fuzz/work/<target>/, a crash to fuzz/artifacts/<target>/. A fixed finding's input belongs in
# fuzz/corpus/<target>/ (named for the bug): `cargo test -p ancf-core --test fuzz_corpus`
# replays every file there through the same harness functions (ancf_core::fuzzing).
# The first run builds every dependency instrumented (faer included): more than 35 min on the
# shared 2-core machine, hence no real fuzzing in scripts/test.sh (its corpus replay is the smoke run).
# Exits non-zero when a target found a crash.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

BUDGET=${1:-300}
shift || true
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
    TARGETS=(scene_toml scene_json mesh_arrays)
fi
SANITIZER=${FUZZ_SANITIZER:-none}

if ! cargo fuzz --help >/dev/null 2>&1; then
    echo "== installing cargo-fuzz =="
    cargo install cargo-fuzz --locked
fi

TOOLCHAIN=()
if rustup run nightly rustc --version >/dev/null 2>&1; then
    TOOLCHAIN=(+nightly)
else
    export RUSTC_BOOTSTRAP=1
fi
# the harness builds small models: one thread keeps runs reproducible and the machine usable
export RAYON_NUM_THREADS=1

mkdir -p fuzz/work
SUMMARY=fuzz/work/summary.txt
: >"$SUMMARY"
status=0
for t in "${TARGETS[@]}"; do
    dict=()
    case "$t" in scene_*) dict=(-dict="$ROOT/fuzz/scene.dict") ;; esac
    mkdir -p "fuzz/work/$t" "fuzz/artifacts/$t"
    log="fuzz/work/$t.log"
    echo "== $t: ${BUDGET} s (sanitizer $SANITIZER) =="
    set +e
    nice -n 10 cargo "${TOOLCHAIN[@]}" fuzz run --fuzz-dir fuzz --sanitizer "$SANITIZER" \
        --debug-assertions "$t" "$ROOT/fuzz/work/$t" "$ROOT/fuzz/corpus/$t" -- \
        -max_total_time="$BUDGET" -timeout=20 -rss_limit_mb=2048 -max_len=16384 \
        -print_final_stats=1 "${dict[@]}" >"$log" 2>&1
    rc=$?
    set -e
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    corpus=$(find "fuzz/work/$t" -type f | wc -l)
    crashes=$(find "fuzz/artifacts/$t" -type f | wc -l)
    line="$t: $execs executions in ${BUDGET} s, $corpus corpus entries grown, $crashes artifacts, exit $rc"
    echo "$line" | tee -a "$SUMMARY"
    if [ "$rc" -ne 0 ]; then
        status=1
        grep -m1 -B2 -A20 'panicked\|ERROR: libFuzzer\|SUMMARY' "$log" || tail -30 "$log"
    fi
done
echo "== summary (fuzz/work/summary.txt) =="
cat "$SUMMARY"
exit $status
