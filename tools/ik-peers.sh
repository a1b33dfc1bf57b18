#!/usr/bin/env bash
# The IK peer: OpenSim 4.6 running its InverseKinematicsTool on the fixtures' gait example
# (subject01_Setup_IK.xml), timed; prints its figures as one JSON line.
#
#   tools/ik-peers.sh        (MANNEQUIN_FIXTURES: the shared fixtures, default ../shared/fixtures)
#
# Sets up a Python venv with opensim 4.6 from pip (target/peers/ik-venv, reused). Not part of CI:
# it downloads the peer.
set -euo pipefail
cd "$(dirname "$0")/.."
fixtures=${MANNEQUIN_FIXTURES:-../shared/fixtures}
venv=target/peers/ik-venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet 'opensim==4.6'
fi
"$venv/bin/python" tools/ik_peer_opensim.py "$fixtures/markers"
