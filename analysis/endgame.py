#!/usr/bin/python3
"""When each planner reaches a share of its final coverage: where exploration time goes late.

Usage: endgame.py STUDY [STUDY ...]   (benchmark study folders: STUDY/runs/<scene>/<planner>/<run>/)

For every run, from its coverage.csv: the simulated times at which coverage first reaches 50, 90,
95 and 99 % of the run's final coverage, and the run's end. Prints one Markdown table with the
means over the runs of each scene and planner, and the end game (end minus the 95 % time): the
time spent collecting the last 5 %, which is where a planner that leaves remnants behind pays.
"""
import csv
import os
import sys

SHARES = (0.5, 0.9, 0.95, 0.99)


def share_times(path):
    try:
        with open(path, newline="") as f:
            rows = [(float(r["t"]), float(r["coverage_m3"])) for r in csv.DictReader(f)]
    except (OSError, KeyError, ValueError) as e:
        raise SystemExit(f"{path}: cannot read t, coverage_m3 ({e})")
    if not rows:
        raise SystemExit(f"{path}: no samples")
    final = rows[-1][1]
    out = []
    for s in SHARES:
        out.append(next(t for t, c in rows if c >= s * final))
    return out + [rows[-1][0]]


def collect(studies):
    acc = {}
    for study in studies:
        root = os.path.join(study, "runs")
        if not os.path.isdir(root):
            raise SystemExit(f"{study}: no runs/ folder")
        for scene in sorted(os.listdir(root)):
            for planner in sorted(os.listdir(os.path.join(root, scene))):
                pdir = os.path.join(root, scene, planner)
                for run in sorted(os.listdir(pdir)):
                    cov = os.path.join(pdir, run, "coverage.csv")
                    if os.path.exists(cov):
                        acc.setdefault((scene, planner), []).append(share_times(cov))
    return acc


def main(argv):
    if len(argv) < 2:
        raise SystemExit(__doc__)
    acc = collect(argv[1:])
    print("| scene | planner | runs | 50 % (s) | 90 % (s) | 95 % (s) | 99 % (s) | end (s) | end game: end - 95 % (s) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for (scene, planner), runs in sorted(acc.items()):
        mean = [sum(r[i] for r in runs) / len(runs) for i in range(len(SHARES) + 1)]
        cells = " | ".join(f"{m:.1f}" for m in mean)
        print(f"| {scene} | {planner} | {len(runs)} | {cells} | {mean[-1] - mean[2]:.1f} |")


if __name__ == "__main__":
    main(sys.argv)
