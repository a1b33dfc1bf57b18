#!/usr/bin/env bash
# Wall time of a whole `mannequin compare` of two golf swings (load, retarget, events,
# alignment, metrics, comparison.json, report.html with its charts and the heat-map render),
# release build, lavapipe; RUNS runs (default 10), with and without the validation layer.
# Usage: tools/compare-bench.sh [TRAINEE.bvh EXPERT.bvh]
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/env.sh
fixtures=${MANNEQUIN_FIXTURES:-../shared/fixtures}
trainee=${1:-$fixtures/mocap/cmu-64_04-golf-swing.bvh}
expert=${2:-$fixtures/mocap/cmu-64_01-golf-swing-daz-skeleton.bvh}
runs=${RUNS:-10}
cargo build --release --locked -p mannequin --quiet
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for validation in 0 1; do
    times=()
    for _ in $(seq "$runs"); do
        start=$(date +%s.%N)
        MANNEQUIN_VALIDATION=$validation target/release/mannequin compare "$trainee" "$expert" \
            --out "$out/cmp" --overwrite >/dev/null 2>&1
        end=$(date +%s.%N)
        times+=("$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')")
    done
    printf '%s\n' "${times[@]}" | sort -n | awk -v v="$validation" -v n="$runs" '
        { t[NR] = $1 } END { printf "validation=%s runs=%d min %.3f s median %.3f s max %.3f s\n",
          v, n, t[1], t[int((n + 1) / 2)], t[n] }'
done
