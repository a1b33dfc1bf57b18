#!/usr/bin/env bash
# Sets up a fresh Debian machine (Rust toolchain already there) and runs every test:
# formatting, clippy, and the workspace's unit, integration and end-to-end tests on
# Mesa lavapipe with the Khronos validation layer, windows under Xvfb.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/env.sh

cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
# The binary the end-to-end tests run, built as they build it (`-p mannequin`: a workspace-wide
# build resolves other features and would compile much of it twice).
cargo build --locked -p mannequin --bin mannequin
# The end-to-end tests run the built binary; windows need a display, Xvfb gives one. It must not
# reset when its last client leaves (the default): a viewer starting during the reset cannot connect.
xvfb-run --auto-servernum --server-args="-screen 0 1920x1080x24 -noreset" \
    cargo test --workspace --locked --no-fail-fast -- --test-threads=2
