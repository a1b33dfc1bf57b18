"""OpenSim 4.6's InverseKinematicsTool on its own gait example, timed: the peer for `mannequin ik`.

Runs the tool with the fixtures' set-up (subject01_Setup_IK.xml: the scaled gait2354 model, the
walk's markers and weights, frames 0.4-1.6 s) in a scratch folder, and prints one JSON object:
frames, wall and CPU seconds, milliseconds per frame, and the marker errors the tool reports
(mean of the per-frame RMS, the largest maximum and its marker).
Usage: python ik_peer_opensim.py FIXTURES_MARKERS_DIR
"""
import json
import os
import re
import shutil
import sys
import tempfile
import time

import opensim as osim

FILES = ["subject01_Setup_IK.xml", "subject01_simbody.osim", "subject01_walk1.trc"]


def main():
    source = sys.argv[1]
    scratch = tempfile.mkdtemp(prefix="ik-peer-")
    try:
        for name in FILES:
            shutil.copy(os.path.join(source, name), scratch)
        os.chdir(scratch)
        osim.Logger.setLevelString("warn")
        tool = osim.InverseKinematicsTool("subject01_Setup_IK.xml")
        tool.set_report_errors(True)
        tool.setResultsDir(".")
        wall, cpu = time.perf_counter(), time.process_time()
        if not tool.run():
            sys.exit("OpenSim's InverseKinematicsTool failed")
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        rms, worst = errors("subject01_ik_marker_errors.sto")
        print(json.dumps({
            "tool": "OpenSim %s InverseKinematicsTool" % osim.GetVersion(),
            "frames": len(rms),
            "wall_s": wall,
            "cpu_s": cpu,
            "ms_per_frame": 1000 * wall / len(rms),
            "cpu_ms_per_frame": 1000 * cpu / len(rms),
            "rms_m_mean": sum(rms) / len(rms),
            "max_m": worst,
        }))
    finally:
        os.chdir("/")
        shutil.rmtree(scratch, ignore_errors=True)


def errors(path):
    """Per-frame RMS and the largest max from the tool's marker-error table."""
    with open(path) as table:
        lines = table.read().splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip() == "endheader") + 1
    columns = re.split(r"\s+", lines[start].strip())
    rms_at, max_at = columns.index("marker_error_RMS"), columns.index("marker_error_max")
    rms, worst = [], 0.0
    for line in lines[start + 1:]:
        values = [float(v) for v in re.split(r"\s+", line.strip())]
        rms.append(values[rms_at])
        worst = max(worst, values[max_at])
    return rms, worst


if __name__ == "__main__":
    main()
