#!/usr/bin/python3
"""SCOPE's exploration time against the best baseline's, split into the path and the flight.

Usage: gap.py STUDY [STUDY ...]   (benchmark study folders: STUDY/runs/<scene>/<planner>/<run>/)

Over the completed runs of each scene and planner (summary.json `completed`): mean exploration time
T, mean path L and the mean speed v = sum L / sum T, so that T = L / v holds for the means. With
the best baseline b (least mean T, not SCOPE, not the oracle), SCOPE's gap splits exactly into

    T_scope - T_b = (L_scope - L_b) / v_scope   (the path: SCOPE's decisions fly further)
                  + L_b (1 / v_scope - 1 / v_b)  (the flight: the same path flown at SCOPE's speed)

From goals.csv and trajectory.csv, the returns: built goals whose path (`path_m`) is longer than
RETURN_M and which lie within NEAR_M of where the vehicle had already flown before the goal was
set: the flight back to something left behind. Per planner, the mean number of returns per run
and the mean metres flown to them (the built paths' lengths). Prints one Markdown table per study.
"""
import bisect
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import order_planners, read_csv  # noqa: E402

RETURN_M = 10.0
NEAR_M = 3.0


def returns(run):
    """(count, metres) of the run's returns."""
    traj = read_csv(f"{run}/trajectory.csv", ["t", "x", "y", "z"])
    goals = read_csv(f"{run}/goals.csv", ["t", "x", "y", "z"])
    tt = [r["t"] for r in traj]
    count, metres, last = 0, 0.0, None
    for i, g in enumerate(goals):
        try:
            built, length = int(g["built"]), float(g["path_m"])
        except (KeyError, TypeError, ValueError):
            raise SystemExit(f"{run}/goals.csv: row {i + 2}: built or path_m missing or not a number")
        p = (g["x"], g["y"], g["z"])
        if last is not None and math.dist(p, last) <= 0.3:
            continue  # the same goal answered again
        last = p
        if not built or length <= RETURN_M:
            continue
        k = bisect.bisect_left(tt, g["t"])
        if any(math.dist(p, (r["x"], r["y"], r["z"])) < NEAR_M for r in traj[:k]):
            count += 1
            metres += length
    return count, metres


def scene_rows(scene_dir):
    rows = {}
    for planner in sorted(os.listdir(scene_dir)):
        pdir = os.path.join(scene_dir, planner)
        T, L, R, M = [], [], [], []
        for run in sorted(os.listdir(pdir)):
            rdir = os.path.join(pdir, run)
            path = os.path.join(rdir, "summary.json")
            if not os.path.exists(path):
                continue
            try:
                with open(path) as f:
                    s = json.load(f)
                done, t, length = s["completed"], float(s["exploration_time_s"]), float(s["path_length_m"])
            except (OSError, ValueError, KeyError) as e:
                raise SystemExit(f"{path}: {e}")
            if not done:
                continue
            T.append(t)
            L.append(length)
            c, m = returns(rdir)
            R.append(c)
            M.append(m)
        if T:
            n = len(T)
            rows[planner] = {"n": n, "T": sum(T) / n, "L": sum(L) / n, "v": sum(L) / sum(T),
                             "returns": sum(R) / n, "return_m": sum(M) / n}
    return rows


def study_table(study):
    runs = os.path.join(study, "runs")
    if not os.path.isdir(runs):
        raise SystemExit(f"{study}: no runs/ folder (expected an ompl_scope_benchmark study)")
    out = [f"| scene | planner | completed runs | T (s) | path (m) | speed (m/s) | returns per run | "
           f"metres to them | SCOPE - best: path part (s) | flight part (s) |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for scene in sorted(os.listdir(runs)):
        rows = scene_rows(os.path.join(runs, scene))
        base = [p for p in rows if p not in ("scope", "oracle") and not p.startswith("scope_")]
        best = min(base, key=lambda p: rows[p]["T"]) if base else None
        for p in order_planners(list(rows)):
            r = rows[p]
            split = "| - | - |"
            if p == "scope" and best is not None:
                b = rows[best]
                path_part = (r["L"] - b["L"]) / r["v"]
                flight_part = b["L"] * (1.0 / r["v"] - 1.0 / b["v"])
                split = f"| {path_part:+.1f} | {flight_part:+.1f} (best: {best}) |"
            out.append(f"| {scene} | {p} | {r['n']} | {r['T']:.1f} | {r['L']:.1f} | {r['v']:.2f} | "
                       f"{r['returns']:.1f} | {r['return_m']:.0f} {split}")
    return "\n".join(out)


def main(argv):
    if not argv:
        raise SystemExit(__doc__)
    for study in argv:
        print(study_table(study))


if __name__ == "__main__":
    main(sys.argv[1:])
