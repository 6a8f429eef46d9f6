#!/usr/bin/env bash
# Byte-identity of the run outputs that a refactor must not change (issue 19 acceptance):
# the main job (the embedded default scene) and the sloshing scenes, each's probes.csv.
#   scripts/probe_identity.sh record DIR [ANCF]   run them with ANCF (default target/release/ancf)
#   scripts/probe_identity.sh compare A B         cmp every probes.csv of A against B; exit 1 on a difference
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
scenes=(sloshing_bricks_plain sloshing_bricks_curvature sloshing_tets_plain sloshing_tets_curvature sloshing_hex8)
case "${1:-}" in
record)
    out="$2"
    bin="${3:-$here/target/release/ancf}"
    mkdir -p "$out"
    "$bin" run -q --out "$out/main" >/dev/null
    for s in "${scenes[@]}"; do
        "$bin" run -q "$here/python/ancf/scenes/$s.toml" --out "$out/$s" >/dev/null
    done
    ;;
compare)
    status=0
    for d in main "${scenes[@]}"; do
        if cmp -s "$2/$d/probes.csv" "$3/$d/probes.csv"; then
            echo "identical  $d/probes.csv"
        else
            echo "DIFFERENT  $d/probes.csv"
            status=1
        fi
    done
    exit $status
    ;;
*)
    echo "usage: $0 record DIR [ANCF] | compare A B" >&2
    exit 2
    ;;
esac
