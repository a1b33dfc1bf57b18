#!/usr/bin/env bash
# Sets up a fresh Debian machine (Rust toolchain already there) and runs the main job: the
# seed's walking figure in stereo in the viewer. Extra arguments go to `mannequin view`
# (e.g. --emitter /dev/serial/by-id/… --emitter-protocol bytes, or --stereo sbs).
# Without a display it says so and renders one walk cycle to PNG files instead.
set -euo pipefail
cd "$(dirname "$0")/.."
MANNEQUIN_VALIDATION=${MANNEQUIN_VALIDATION:-0}
source tools/env.sh
cargo build --release --locked -p mannequin
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
    exec ./target/release/mannequin view "$@"
fi
out=walk-frames n=1
while [ -e "$out" ]; do n=$((n + 1)); out="walk-frames-$n"; done
echo "No display (DISPLAY is unset): rendering one cycle of the walk as anaglyph PNGs into $out/ instead." >&2
exec ./target/release/mannequin render --stereo anaglyph --frames 0..160 --out "$out"
