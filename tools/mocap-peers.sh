#!/usr/bin/env bash
# BVH parse benchmark against the bvh_anim crate (0.4), the peer named in docs/BENCHMARKS.md.
# Builds the bench tool (outside the workspace), makes a 50 MB BVH from CMU 07_01's motion
# repeated, and parses it with each parser in fresh child processes.
# Usage: tools/mocap-peers.sh [ROUNDS]   (MANNEQUIN_FIXTURES as for the tests)
set -euo pipefail
cd "$(dirname "$0")/.."
fixtures="${MANNEQUIN_FIXTURES:-$(pwd)/../shared/fixtures}"
source="$fixtures/mocap/cmu-07_01-walk.bvh"
[ -f "$source" ] || { echo "FIXTURE MISSING: $source (set MANNEQUIN_FIXTURES)" >&2; exit 1; }
cargo build --release --quiet --manifest-path tools/mocap-bench/Cargo.toml
bench=tools/mocap-bench/target/release/mocap-bench
file="${TMPDIR:-/tmp}/mocap-bench-50mb.bvh"
"$bench" make "$source" "$file" 50
"$bench" run "$file" "${1:-5}"
