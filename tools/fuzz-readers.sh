#!/usr/bin/env bash
# The long fuzz runs of the file readers (libFuzzer through cargo-fuzz, nightly; not part of CI,
# whose tests keep a short seeded pass): TARGET is read_bvh, read_trc or read_c3d, RUNS the number
# of inputs (10 million by default). Seeds are cut from ../shared/fixtures into /tmp, never into
# the project. Results go to docs/BENCHMARKS.md by hand.
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:?usage: tools/fuzz-readers.sh read_bvh|read_trc|read_c3d [RUNS]}
runs=${2:-10000000}
fixtures=${MANNEQUIN_FIXTURES:-$PWD/../shared/fixtures}
work=/tmp/$target-fuzz-work
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
case $target in
    read_trc) max_len=8192; python3 tools/fuzz_seeds.py trc "$fixtures" "$work" "$max_len" ;;
    read_c3d) max_len=32768; python3 tools/fuzz_seeds.py c3d "$fixtures" "$work" "$max_len" ;;
    read_bvh) max_len=8192; python3 tools/fuzz_seeds.py bvh "$fixtures" "$work" "$max_len" ;;
    *) echo "unknown target $target" >&2; exit 2 ;;
esac
cd crates/mocap/fuzz
cargo +nightly fuzz run -s none "$target" "$work" -- -runs="$runs" -max_len="$max_len" \
    -rss_limit_mb=1024 -malloc_limit_mb=1024 -timeout=10 -print_final_stats=1
