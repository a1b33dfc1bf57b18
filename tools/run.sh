#!/usr/bin/env bash
# Sets up a fresh Debian machine (Rust toolchain already there) and runs the main job:
# the walking stereo model with the seed's walk built in. Extra arguments go to `mannequin view`.
set -euo pipefail
cd "$(dirname "$0")/.."
MANNEQUIN_VALIDATION=${MANNEQUIN_VALIDATION:-0}
source tools/env.sh
exec cargo run --release --locked -p mannequin -- animate "$@"
