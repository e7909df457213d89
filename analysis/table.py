#!/usr/bin/python3
"""table.py DB OUTDIR: the paper's Table I (per scene and method) from an ompl_scope results.db.

Writes OUTDIR/table.md and OUTDIR/table.csv. Columns: exploration time (s), computation per
planning iteration (ms; pooled over all iterations of all runs), flight speed (m/s), path length
(m), coverage (m^3), each mean and std over runs; successes / runs (solved = exploration
completed; a crashed run, OMPL's status Crash, counts as a run and is named); T / T_oracle
(mean of the per-run ratios of the completed runs); T_oracle of the scene.
"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import CRASH, connect, experiments, mean_std, order_planners, runs  # noqa: E402


def pooled_compute(rs):
    """Mean and std of planning ms over every iteration, from per-run mean, std and count."""
    n = sum((r.get("planning_iterations") or 0) for r in rs)
    if n == 0:
        return None, None
    m = sum(r["planning_time_mean_ms"] * r["planning_iterations"] for r in rs if r.get("planning_iterations")) / n
    sq = sum((r["planning_time_std_ms"] ** 2 + r["planning_time_mean_ms"] ** 2) * r["planning_iterations"]
             for r in rs if r.get("planning_iterations")) / n
    return m, math.sqrt(max(0.0, sq - m * m))


def success_cell(r):
    cell = f"{r['success']}/{r['runs']}"
    return cell + (f" ({r['crashed']} crashed)" if r["crashed"] else "")


def fmt(m, s=None, digits=2):
    if m is None:
        return "-"
    return f"{m:.{digits}f}" if s is None else f"{m:.{digits}f} ± {s:.{digits}f}"


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    db, outdir = sys.argv[1], sys.argv[2]
    con = connect(db)
    exps = experiments(con)
    allruns = runs(con)
    rows = []
    for scene in sorted(exps):
        t_oracle = exps[scene].get("oracle_exploration_time_s")
        observable = exps[scene].get("observable_volume_m3")
        srs = [r for r in allruns if r["scene"] == scene]
        for planner in order_planners({r["planner"] for r in srs}):
            rs = [r for r in srs if r["planner"] == planner]
            g = lambda k: [r.get(k) for r in rs]  # noqa: E731
            t = mean_std(g("exploration_time_s"))
            c = pooled_compute(rs)
            v = mean_std(g("flight_speed_mps"))
            p = mean_std(g("path_length_m"))
            cov = mean_std(g("final_coverage_m3"))
            # A run cut off by the time limit has no exploration time to compare: completed only.
            ratio = mean_std([r.get("exploration_time_over_oracle") for r in rs if r.get("solved")])
            succ = sum(1 for r in rs if r.get("solved"))
            crashed = sum(1 for r in rs if r.get("status") == CRASH)
            coll = sum((r.get("collisions") or 0) for r in rs)
            rows.append(dict(scene=scene, method=planner, runs=len(rs), success=succ, crashed=crashed,
                             time_mean=t[0], time_std=t[1], compute_mean=c[0], compute_std=c[1],
                             speed_mean=v[0], speed_std=v[1], path_mean=p[0], path_std=p[1],
                             coverage_mean=cov[0], coverage_std=cov[1], t_over_oracle=ratio[0],
                             t_over_oracle_std=ratio[1], t_oracle=t_oracle, collisions=coll,
                             observable=observable,
                             coverage_of_observable=(100.0 * cov[0] / observable
                                                     if observable and cov[0] is not None else None)))
    os.makedirs(outdir, exist_ok=True)
    keys = list(rows[0].keys()) if rows else []
    with open(os.path.join(outdir, "table.csv.tmp"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r[k] is None else r[k]) for k in keys})
    os.replace(os.path.join(outdir, "table.csv.tmp"), os.path.join(outdir, "table.csv"))
    lines = ["| scene | method | time (s) | compute (ms) | speed (m/s) | path (m) | coverage (m³) "
             "| of observable (%) | success | T / T_oracle |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    last = None
    for r in rows:
        scene = r["scene"] if r["scene"] != last else ""
        if scene and r["t_oracle"]:
            scene += f" (T_oracle {r['t_oracle']:.1f} s)"
        if scene and r["observable"]:
            scene += f" (observable {r['observable']:.1f} m³)"
        last = r["scene"]
        lines.append(f"| {scene} | {r['method']} | {fmt(r['time_mean'], r['time_std'])} | "
                     f"{fmt(r['compute_mean'], r['compute_std'])} | {fmt(r['speed_mean'], r['speed_std'])} | "
                     f"{fmt(r['path_mean'], r['path_std'])} | {fmt(r['coverage_mean'], r['coverage_std'], 1)} | "
                     f"{fmt(r['coverage_of_observable'], None, 1)} | {success_cell(r)} | {fmt(r['t_over_oracle'], r['t_over_oracle_std'])} |")
    notes = ("\nMean ± std over runs; compute = planning time per iteration (wall clock, pooled over "
             "iterations); success = exploration completed (no reachable frontier left) within the "
             "time limit (a crashed run counts as a run); T_oracle = exploration time of the known-map oracle (a heuristic reference, "
             "not a bound: ratios below 1 are possible); observable = what rays from every reachable "
             "viewpoint in the task box can cross or hit (ompl_scope_scene_info, recorded by the oracle "
             "run), the ceiling of the coverage column.\n")
    with open(os.path.join(outdir, "table.md.tmp"), "w") as f:
        f.write("\n".join(lines) + "\n" + notes)
    os.replace(os.path.join(outdir, "table.md.tmp"), os.path.join(outdir, "table.md"))


if __name__ == "__main__":
    main()
