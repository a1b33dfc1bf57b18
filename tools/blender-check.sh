#!/usr/bin/env bash
# Imports exported files into Blender (headless, its own glTF importer) and compares every bone
# at every frame with `mannequin animate`: the seed's walk (the mannequin, grounded as the body
# grounds itself) and, when the shared fixtures are there, CMU's 07_01 walk (the skin, at the
# capture's recorded height; on contact the skin is lifted onto its own surface, not animate's). Installs Debian's blender and numpy once.
# By hand only (a 200 MB install): CI's validator and round-trip tests stand in for it.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v blender >/dev/null || ! python3 -c 'import numpy' 2>/dev/null; then
    sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends \
        blender python3-numpy >/dev/null
fi
cargo build --quiet -p mannequin --bin mannequin
bin=target/debug/mannequin
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
check() { # FILE.glb|.gltf ANIMATE-ARGS…
    local file=$1; shift
    "$bin" animate "$@" 2>/dev/null >"$out/frames.jsonl"
    blender -b --factory-startup --python tools/blender/check_import.py -- "$file" "$out/frames.jsonl" \
        2>&1 | grep '^BLENDER-CHECK' || { echo "blender-check: $file failed" >&2; exit 1; }
}
"$bin" export --look mannequin --out "$out/walk-mannequin.glb" 2>/dev/null
check "$out/walk-mannequin.glb" --frames 20
"$bin" export --look mannequin --out "$out/walk-mannequin.gltf" 2>/dev/null
check "$out/walk-mannequin.gltf" --frames 20
capture="${MANNEQUIN_FIXTURES:-../shared/fixtures}/mocap/cmu-07_01-walk.bvh"
if [ -f "$capture" ]; then
    "$bin" export --motion "$capture" --out "$out/cmu-walk.glb" 2>/dev/null
    check "$out/cmu-walk.glb" --motion "$capture"
else
    echo "FIXTURE MISSING: $capture (set MANNEQUIN_FIXTURES)" >&2
fi
