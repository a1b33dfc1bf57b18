"""OpenSim 4.6's InverseKinematicsTool on its own gait example, timed: the peer for `mannequin ik`.

Runs the tool with the fixtures' set-up (subject01_Setup_IK.xml: the scaled gait2354 model, the
walk's markers and weights, frames 0.4-1.6 s) in a scratch folder, and prints one JSON object:
frames, wall and CPU seconds, milliseconds per frame, and the marker errors the tool reports
(mean of the per-frame RMS, the largest maximum and its marker).
Usage: python ik_peer_opensim.py FIXTURES_MARKERS_DIR
       python ik_peer_opensim.py --compare RESULTS_DIR
The second form reads the rounds tools/ik-peers.sh wrote (ours-N.json from
crates/ik/benches/subject01.rs, peer-N.json from the first form) and prints the comparison.
"""
import glob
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
    if sys.argv[1] == "--compare":
        compare(sys.argv[2])
        return
    source = sys.argv[1]
    scratch = tempfile.mkdtemp(prefix="ik-peer-")
    try:
        for name in FILES:
            shutil.copy(os.path.join(source, name), scratch)
        os.chdir(scratch)
        osim.Logger.setLevelString("error")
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


def compare(results):
    """Both tools' figures per round, the ratios, and the median round's ratio."""
    rounds = []
    for ours_path in sorted(glob.glob(os.path.join(results, "ours-*.json"))):
        with open(ours_path) as ours, open(ours_path.replace("ours-", "peer-")) as peer:
            # The JSON object is the last line (the tools may log above it).
            rounds.append(tuple(json.loads(f.read().splitlines()[-1]) for f in (ours, peer)))
    print("| round | tool | frames | CPU ms/frame | wall ms/frame | marker RMS (mean of frames) | max |")
    print("|---|---|---|---|---|---|---|")
    cpu_ratios, wall_ratios = [], []
    for n, (ours, peer) in enumerate(rounds, 1):
        for run in (ours, peer):
            print("| %d | %s | %d | %.4f | %.4f | %.1f mm | %.1f mm |" % (
                n, run["tool"], run["frames"], run["cpu_ms_per_frame"], run["ms_per_frame"],
                1000 * run["rms_m_mean"], 1000 * run["max_m"]))
        cpu_ratios.append(peer["cpu_ms_per_frame"] / ours["cpu_ms_per_frame"])
        wall_ratios.append(peer["ms_per_frame"] / ours["ms_per_frame"])
    median = lambda values: sorted(values)[len(values) // 2]
    print()
    print("OpenSim / ours, CPU: %s (median %.0f×); wall: %s (median %.0f×)" % (
        ", ".join("%.0f×" % r for r in cpu_ratios), median(cpu_ratios),
        ", ".join("%.0f×" % r for r in wall_ratios), median(wall_ratios)))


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
