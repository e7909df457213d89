#!/usr/bin/python3
"""Where a run's flight time goes: time per speed band and the stops, each classified by why.

Usage: stops.py RUN_DIR [RUN_DIR ...]   (run folders of ompl_scope_explore or the benchmark's runs/)

A stop is a fall of the horizontal speed from above FAST to below SLOW. It is an arrival when the
vehicle is within 0.5 m of the goal active at that moment (goals.csv), a reversal when the motion
after the stop points back (cosine of the headings before and after < -0.3), else a turn.
"""
import bisect
import csv
import math
import sys

FAST, SLOW = 1.5, 0.5


def read_csv(path, fields):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise SystemExit(f"{path}: cannot read ({e.strerror})")
    for i, r in enumerate(rows):
        for k in fields:
            try:
                r[k] = float(r[k])
            except (KeyError, TypeError, ValueError):
                raise SystemExit(f"{path}: row {i + 2}: field '{k}' missing or not a number")
    return rows


def profile(run):
    traj = read_csv(f"{run}/trajectory.csv", ["t", "x", "y", "z", "vx", "vy"])
    goals = read_csv(f"{run}/goals.csv", ["t", "x", "y", "z"])
    if len(traj) < 2:
        raise SystemExit(f"{run}/trajectory.csv: fewer than 2 samples")
    dt = traj[1]["t"] - traj[0]["t"]
    speed = [math.hypot(r["vx"], r["vy"]) for r in traj]
    gt = [g["t"] for g in goals]
    kinds = {"arrival": 0, "reversal": 0, "turn": 0}
    fast_at = None
    for i, v in enumerate(speed):
        if v > FAST:
            fast_at = i
        elif v < SLOW and fast_at is not None:
            k = bisect.bisect_right(gt, traj[i]["t"]) - 1
            g = goals[k] if k >= 0 else None
            p = (traj[i]["x"], traj[i]["y"], traj[i]["z"])
            arrived = g is not None and math.dist(p, (g["x"], g["y"], g["z"])) < 0.5
            j = i
            while j < len(speed) and speed[j] < 1.0:
                j += 1
            before = (traj[fast_at]["vx"], traj[fast_at]["vy"])
            after = (traj[j]["vx"], traj[j]["vy"]) if j < len(traj) else (0.0, 0.0)
            cos = (before[0] * after[0] + before[1] * after[1]) / (math.hypot(*before) * math.hypot(*after) + 1e-9)
            kinds["arrival" if arrived else "reversal" if cos < -0.3 else "turn"] += 1
            fast_at = None
    return {
        "time": traj[-1]["t"],
        "below_slow": dt * sum(v < SLOW for v in speed),
        "between": dt * sum(SLOW <= v < FAST for v in speed),
        "above_fast": dt * sum(v >= FAST for v in speed),
        "goals": len(goals),
        **kinds,
    }


def main(argv):
    if len(argv) < 2:
        raise SystemExit(__doc__)
    profiles = [(run, profile(run.rstrip("/"))) for run in argv[1:]]  # every input read before any output
    print(f"| run | time (s) | < {SLOW} m/s (s) | {SLOW}-{FAST} m/s (s) | >= {FAST} m/s (s) | goals | stops | "
          "arrivals | reversals | turns |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for run, p in profiles:
        stops = p["arrival"] + p["reversal"] + p["turn"]
        print(f"| {run} | {p['time']:.1f} | {p['below_slow']:.1f} | {p['between']:.1f} | {p['above_fast']:.1f} | "
              f"{p['goals']} | {stops} | {p['arrival']} | {p['reversal']} | {p['turn']} |")


if __name__ == "__main__":
    main(sys.argv)
