#!/usr/bin/python3
"""Where a run's flight time goes: time per speed band and the stops, each classified by why.

Usage: stops.py RUN_DIR [RUN_DIR ...]   (run folders of ompl_scope_explore or the benchmark's runs/)

A stop is a fall of the horizontal speed from above FAST to below SLOW. It is an arrival when the
vehicle is within 0.5 m of the goal active at that moment (goals.csv), a reversal when the motion
after the stop points back (cosine of the headings before and after < -0.3), else a turn.

Detours (goals.csv with path_m): each new goal (more than 0.3 m from the one
before) whose built path is more than DETOUR m longer than the straight line from the vehicle;
"excess" sums those extra metres, "blocked" counts new goals whose path hint was blocked on the
map (hint = -1: the trajectory stage's A* found another way). A detour means the planner chose the goal for a cost that did not see the
way around. "Passed at speed" is the share of the built trajectories that go on beyond their goal
(goals.csv `passes`); the others come to rest at it, counted by cause (goals.csv `stop`): a goal
yaw the pass cannot reach in time (`yaw_late`), or no free tail past the goal (`no_tail`).

"Off the velocity" is the median horizontal angle between the vehicle's velocity and the
straight line to each new goal, over the new goals set while it flew faster than SLOW: how far
the planner turns the flight at each choice (every turn has to be flown).
"""
import bisect
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import read_csv  # noqa: E402

FAST, SLOW = 1.5, 0.5
DETOUR = 3.0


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
    detours = detour_stats(traj, goals, run)
    return {
        "off_velocity": off_velocity(traj, goals),
        "time": traj[-1]["t"],
        "below_slow": dt * sum(v < SLOW for v in speed),
        "between": dt * sum(SLOW <= v < FAST for v in speed),
        "above_fast": dt * sum(v >= FAST for v in speed),
        "goals": len(goals),
        "passed": passed_share(goals),
        "stop_causes": stop_causes(goals),
        **kinds,
        **detours,
    }


def goal_rows(traj, goals):
    """Each goals.csv row as (index, row, new, k): new when it lies more than 0.3 m from the goal
    before it (a re-sent goal is not a new choice), k the trajectory sample at its time."""
    tt = [r["t"] for r in traj]
    last = None
    for i, g in enumerate(goals):
        p = (g["x"], g["y"], g["z"])
        new = last is None or math.dist(p, last) > 0.3
        if new:
            last = p
        yield i, g, new, max(0, min(len(traj) - 1, bisect.bisect_left(tt, g["t"])))


def off_velocity(traj, goals):
    """Median angle (degrees) between the horizontal velocity and the line to each new goal set
    at more than SLOW m/s; None when there is none."""
    angles = []
    for _, g, new, k in goal_rows(traj, goals):
        v = (traj[k]["vx"], traj[k]["vy"])
        d = (g["x"] - traj[k]["x"], g["y"] - traj[k]["y"])
        speed, dist = math.hypot(*v), math.hypot(*d)
        if not new or speed <= SLOW or dist < 1e-6:
            continue
        cos = (v[0] * d[0] + v[1] * d[1]) / (speed * dist)
        angles.append(math.degrees(math.acos(max(-1.0, min(1.0, cos)))))
    return statistics.median(angles) if angles else None


def stop_causes(goals):
    """Built trajectories that stop at their goal, by cause (goals.csv `stop`): (yaw late, no tail)."""
    built = [g for g in goals if g.get("built") == "1"]
    if not built or "stop" not in built[0]:
        return None, None
    return sum(g["stop"] == "yaw_late" for g in built), sum(g["stop"] == "no_tail" for g in built)


def passed_share(goals):
    """Share of the built trajectories that pass their goal at speed (goals.csv `passes`)."""
    built = [g for g in goals if g.get("built") == "1"]
    if not built or "passes" not in built[0]:
        return None
    return sum(g["passes"] == "1" for g in built) / len(built)


def detour_stats(traj, goals, run):
    if goals and ("path_m" not in goals[0] or "hint" not in goals[0]):
        return {"detours": None, "excess": None, "blocked": None}
    out = {"detours": 0, "excess": 0.0, "blocked": 0}
    for i, g, new, k in goal_rows(traj, goals):
        try:
            built, length, hint = int(g["built"]), float(g["path_m"]), int(g["hint"])
        except (TypeError, ValueError):
            raise SystemExit(f"{run}/goals.csv: row {i + 2}: built, path_m or hint not a number")
        if not new or not built:
            continue
        p = (g["x"], g["y"], g["z"])
        straight = math.dist(p, (traj[k]["x"], traj[k]["y"], traj[k]["z"]))
        out["blocked"] += hint == -1
        if length - straight > DETOUR:
            out["detours"] += 1
            out["excess"] += length - straight
    return out


def main(argv):
    if len(argv) < 2:
        raise SystemExit(__doc__)
    profiles = [(run, profile(run.rstrip("/"))) for run in argv[1:]]  # every input read before any output
    print(f"| run | time (s) | < {SLOW} m/s (s) | {SLOW}-{FAST} m/s (s) | >= {FAST} m/s (s) | goals | stops | "
          f"arrivals | reversals | turns | detours > {DETOUR:g} m | excess (m) | blocked hints | passed at speed | "
          f"stopped at: yaw late | no tail | new goal off the velocity (median, deg) |")
    print("| --- " * 17 + "|")
    for run, p in profiles:
        stops = p["arrival"] + p["reversal"] + p["turn"]
        print(f"| {run} | {p['time']:.1f} | {p['below_slow']:.1f} | {p['between']:.1f} | {p['above_fast']:.1f} | "
              f"{p['goals']} | {stops} | {p['arrival']} | {p['reversal']} | {p['turn']} | "
              + ("- | - | - |" if p["detours"] is None else f"{p['detours']} | {p['excess']:.0f} | {p['blocked']} |")
              + (" - |" if p["passed"] is None else f" {100 * p['passed']:.0f} % |")
              + (" - | - |" if p["stop_causes"][0] is None else " {} | {} |".format(*p["stop_causes"]))
              + (" - |" if p["off_velocity"] is None else f" {p['off_velocity']:.0f} |"))


if __name__ == "__main__":
    main(sys.argv)
