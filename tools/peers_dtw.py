"""DTW speed and distance: ours (dtw-bench) against dtaidistance's C implementation, same files.

Run by tools/peers-dtw.sh; each round times ours, then the peer, on the same series. Exits 1 if
any distance differs by more than 1e-9 relative.
"""
import argparse
import json
import pathlib
import subprocess
import sys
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
    call = lambda: dtw_ndim.distance(s1, s2, window=window, use_c=True)
    distance = call()
    single = timeit.timeit(call, number=1)
    batch = max(1, int(np.ceil(0.020 / single)))
    per_call = sorted(t * 1e3 / batch for t in timeit.repeat(call, number=batch, repeat=samples))
    return distance, per_call[0], per_call[len(per_call) // 2]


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
            theirs, peer_min, peer_median = peer_time(s1, s2, ours["window"], args.samples)
            relative = abs(ours["distance"] - theirs) / abs(theirs)
            if relative > TOLERANCE:
                failures += 1
            rows.append((round_, ours, theirs, relative, peer_min, peer_median))
    print()
    print("| round | series | window | ours ms (median, min) | dtaidistance ms (median, min) | "
          "ratio (median) | distance | relative difference |")
    print("|---|---|---|---|---|---|---|---|")
    for round_, ours, theirs, relative, peer_min, peer_median in rows:
        window = "none" if ours["window"] is None else ours["window"]
        pair = f'{ours["first"]} × {ours["second"]} ({len(series[ours["first"]])}×{len(series[ours["second"]])})'
        ratio = peer_median / ours["ms_median"]
        print(f'| {round_} | {pair} | {window} | {ours["ms_median"]:.3f}, {ours["ms_min"]:.3f} | '
              f'{peer_median:.3f}, {peer_min:.3f} | {ratio:.2f}× | {theirs:.9g} | {relative:.1e} |')
    if failures:
        print(f"{failures} distance(s) differ from dtaidistance by more than {TOLERANCE:g} relative",
              file=sys.stderr)
        sys.exit(1)
    print(f"\nAll distances agree with dtaidistance within {TOLERANCE:g} relative.")


if __name__ == "__main__":
    main()
