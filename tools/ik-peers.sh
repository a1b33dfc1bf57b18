#!/usr/bin/env bash
# IK speed against OpenSim 4.6, both measured in one run on the fixtures' gait example:
# subject01_walk1.trc over the frames of subject01_Setup_IK.xml (0.4-1.6 s), single-threaded.
#
#   tools/ik-peers.sh [ROUNDS]   (default 3; MANNEQUIN_FIXTURES: the shared fixtures, default ../shared/fixtures)
#
# Each round times ours (crates/ik/benches/subject01.rs: the body fitted from subject01_static.trc
# as `mannequin body from-markers` fits it, gait2354, `ik::solve_trial` repeated, thread CPU and
# wall) and then OpenSim's InverseKinematicsTool with the fixtures' set-up (its scaled model, its
# weights; tools/ik_peer_opensim.py, process CPU and wall). Prints the table: ms per frame, the
# ratios (the median round), marker RMS and max of both.
# Sets up a Python venv with opensim 4.6 from pip (target/peers/ik-venv, reused). Not part of CI:
# it downloads the peer.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
fixtures=${MANNEQUIN_FIXTURES:-../shared/fixtures}
venv=target/peers/ik-venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet 'opensim==4.6'
fi
cargo bench --locked -p ik --bench subject01 --no-run
results=$(mktemp -d)
trap 'rm -rf "$results"' EXIT
for round in $(seq "$rounds"); do
    cargo bench --locked -p ik --bench subject01 -- "$fixtures/markers" 30 >"$results/ours-$round.json"
    "$venv/bin/python" tools/ik_peer_opensim.py "$fixtures/markers" >"$results/peer-$round.json"
done
"$venv/bin/python" tools/ik_peer_opensim.py --compare "$results"
