"""DTW speed and distance: ours (dtw-bench) against dtaidistance's C implementation, same files.

Run by tools/peers-dtw.sh; each round times ours, then the peer, on the same series. Exits 1 if
any distance differs by more than 1e-9 relative.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import time
import timeit

import numpy as np
import dtaidistance
from dtaidistance import dtw_ndim

TOLERANCE = 1e-9


def load(data, name, shapes):
    shape = shapes[name]
    values = np.fromfile(data / shape["file"], dtype="<f8")
    return np.ascontiguousarray(values.reshape(shape["frames"], shape["dims"]), dtype=np.double)


def peer_time(s1, s2, window, samples):
    """Distance, then (min, median) ms per call by the wall clock and by this thread's CPU time."""
    call = lambda: dtw_ndim.distance(s1, s2, window=window, use_c=True)
    distance = call()
    single = timeit.timeit(call, number=1)
    batch = max(1, int(np.ceil(0.020 / single)))
    wall, cpu = [], []
    for _ in range(samples):
        wall.append(timeit.timeit(call, number=batch) * 1e3 / batch)
        cpu.append(timeit.timeit(call, number=batch, timer=time.thread_time) * 1e3 / batch)
    wall.sort()
    cpu.sort()
    return distance, (wall[0], wall[len(wall) // 2]), (cpu[0], cpu[len(cpu) // 2])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bench", required=True)
    parser.add_argument("--data", required=True, type=pathlib.Path)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--samples", type=int, default=30)
    args = parser.parse_args()
    shapes = json.loads((args.data / "series.json").read_text())
    series = {name: load(args.data, name, shapes) for name in shapes}
    print(f"dtaidistance {dtaidistance.__version__} (C: dtw_ndim.distance(..., use_c=True)), numpy {np.__version__}")
    failures = 0
    rows = []
    for round_ in range(1, args.rounds + 1):
        out = subprocess.run([args.bench, "time", str(args.data), "--samples", str(args.samples)],
                             check=True, capture_output=True, text=True).stdout
        for line in out.splitlines():
            ours = json.loads(line)
            s1, s2 = series[ours["first"]], series[ours["second"]]
            theirs, wall, cpu = peer_time(s1, s2, ours["window"], args.samples)
            relative = abs(ours["distance"] - theirs) / abs(theirs)
            if relative > TOLERANCE:
                failures += 1
            rows.append((round_, ours, theirs, relative, wall, cpu))
    print()
    print("Milliseconds per call, median (min); ratio = dtaidistance / ours, of the medians.")
    print()
    print("| round | series | window | ours, wall | dtaidistance, wall | ratio | ours, CPU | "
          "dtaidistance, CPU | ratio | distance | relative difference |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for round_, ours, theirs, relative, wall, cpu in rows:
        window = "none" if ours["window"] is None else ours["window"]
        pair = f'{ours["first"]} × {ours["second"]} ({len(series[ours["first"]])}×{len(series[ours["second"]])})'
        print(f'| {round_} | {pair} | {window} '
              f'| {ours["ms_median"]:.2f} ({ours["ms_min"]:.2f}) | {wall[1]:.2f} ({wall[0]:.2f}) '
              f'| {wall[1] / ours["ms_median"]:.1f}× '
              f'| {ours["cpu_ms_median"]:.2f} ({ours["cpu_ms_min"]:.2f}) | {cpu[1]:.2f} ({cpu[0]:.2f}) '
              f'| {cpu[1] / ours["cpu_ms_median"]:.1f}× | {theirs:.9g} | {relative:.1e} |')
    if failures:
        print(f"{failures} distance(s) differ from dtaidistance by more than {TOLERANCE:g} relative",
              file=sys.stderr)
        sys.exit(1)
    print(f"\nAll distances agree with dtaidistance within {TOLERANCE:g} relative.")


if __name__ == "__main__":
    main()
