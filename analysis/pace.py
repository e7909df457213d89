#!/usr/bin/python3
"""The pace of exploration: when each planner reaches a share of its final coverage, and how it flies.

Usage: pace.py STUDY [STUDY ...]   (benchmark study folders: STUDY/runs/<scene>/<planner>/<run>/)

For every run, from its coverage.csv: the simulated times at which coverage first reaches 50, 90,
95 and 99 % of the run's final coverage, and the run's end; the end game (end minus the 95 %
time) is the time spent collecting the last 5 %, where a planner that leaves remnants behind
pays. From its trajectory.csv: the share of the flight above FAST m/s, and the mean rate at which
the horizontal velocity turns (rad/s, over the frames above 0.3 m/s; a path of many small turns
is flown slower, each turn taking braking and accelerating), and the share of the flight spent
turning the heading at YAWING rad/s or more with the mean speed meanwhile (a goal yaw that needs a
long turn holds the flight back: the trajectory stage turns the heading at up to its limit and
stops at a goal whose yaw it cannot reach in time). Prints one Markdown table of the means over
the runs of each scene and planner.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import read_csv  # noqa: E402

SHARES = (0.5, 0.9, 0.95, 0.99)
FAST = 1.8
YAWING = 1.2


def flight(path):
    keys = ("t", "vx", "vy", "vz", "yaw")
    rows = [[r[k] for k in keys] for r in read_csv(path, keys)]
    fast = turn = slow_t = yawing = yawing_speed = 0.0
    for (t0, x0, y0, z0, w0), (t1, x1, y1, z1, w1) in zip(rows, rows[1:]):
        dt = t1 - t0
        speed = math.sqrt(x0 * x0 + y0 * y0 + z0 * z0)
        if speed > FAST:
            fast += dt
        if dt > 0 and abs(math.remainder(w1 - w0, 2 * math.pi)) / dt >= YAWING:
            yawing += dt
            yawing_speed += speed * dt
        if math.hypot(x0, y0) > 0.3 and math.hypot(x1, y1) > 0.3:
            d = math.atan2(y1, x1) - math.atan2(y0, x0)
            turn += abs(math.remainder(d, 2 * math.pi))
            slow_t += dt
    total = rows[-1][0] - rows[0][0] if len(rows) > 1 else 0.0
    return [fast / total if total > 0 else 0.0, turn / slow_t if slow_t > 0 else 0.0,
            yawing / total if total > 0 else 0.0, yawing_speed / yawing if yawing > 0 else 0.0]


def share_times(path):
    rows = [(r["t"], r["coverage_m3"]) for r in read_csv(path, ("t", "coverage_m3"))]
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
                        row = share_times(cov) + flight(os.path.join(pdir, run, "trajectory.csv"))
                        acc.setdefault((scene, planner), []).append(row)
    return acc


def main(argv):
    if len(argv) < 2:
        raise SystemExit(__doc__)
    acc = collect(argv[1:])
    print("| scene | planner | runs | 50 % (s) | 90 % (s) | 95 % (s) | 99 % (s) | end (s) | end game: end - 95 % (s) "
          f"| flight above {FAST} m/s | velocity turn rate (rad/s) | yawing at {YAWING} rad/s or more "
          "| speed meanwhile (m/s) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for (scene, planner), runs in sorted(acc.items()):
        mean = [sum(r[i] for r in runs) / len(runs) for i in range(len(runs[0]))]
        n = len(SHARES) + 1
        cells = " | ".join(f"{m:.1f}" for m in mean[:n])
        print(f"| {scene} | {planner} | {len(runs)} | {cells} | {mean[n - 1] - mean[2]:.1f} | {100 * mean[n]:.0f} % "
              f"| {mean[n + 1]:.2f} | {100 * mean[n + 2]:.0f} % | {mean[n + 3]:.2f} |")


if __name__ == "__main__":
    main(sys.argv)
