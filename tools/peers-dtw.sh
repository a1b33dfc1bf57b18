#!/usr/bin/env bash
# DTW speed against the peer dtaidistance (its C implementation), both measured in one run.
#
#   tools/peers-dtw.sh [ROUNDS]      (default 3 rounds; each round times ours, then the peer's)
#
# Sets up a Python venv with dtaidistance 2.5.1 (target/peers/dtw-venv, reused), builds our bench
# binary (tools/dtw-bench, release), writes the two 1,000-frame × 54-dimension series (and a pair of
# unequal lengths) to target/peers/dtw-series/, then alternates: our timings, the peer's timings on
# the same files. tools/peers_dtw.py compares the distances (1e-9 relative) and prints the table.
# Not part of CI: it downloads the peer and takes a few minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
venv=target/peers/dtw-venv
data=target/peers/dtw-series
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet 'dtaidistance==2.5.1' 'numpy<3'
fi
cargo build --release --locked -p dtw-bench
mkdir -p "$data"
./target/release/dtw-bench write "$data"
"$venv/bin/python" tools/peers_dtw.py --bench ./target/release/dtw-bench --data "$data" --rounds "$rounds"
