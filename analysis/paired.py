#!/usr/bin/python3
"""Paired comparison of planners (or variants) over the seeds they share.

Usage: paired.py DB[,DB...]:PLANNER DB[,DB...]:PLANNER [...] [--metric exploration_time_s]

Each argument names results.db files of ompl_scope_benchmark (several: studies of other seeds,
e.g. one with --seed 11) and a planner label in them (the same database may appear in several
arguments). The first is the reference. Per scene: each one's mean and
standard deviation of the metric over its runs, then for each other one the mean difference to
the reference over the seeds both ran (run_seed) and its standard error. Deterministic runs of the
same seed differ only by the planner, so the pairing removes the scene-and-seed part of the
spread: a difference is worth reading when it is larger than about two standard errors.
"""
import math
import sys

import common


def load(spec, metric):
    dbs, sep, planner = spec.rpartition(":")
    if not sep or not dbs or not planner:
        raise SystemExit(f"{spec}: expected DB[,DB...]:PLANNER")
    out = {}
    for db in dbs.split(","):
        con = common.connect(db)
        if metric not in common.columns(con, "runs"):
            raise SystemExit(f"{db}: runs have no column '{metric}'")
        n = 0
        for r in common.runs(con):
            if r["planner"] != planner or r.get("status") == common.CRASH:
                continue  # a crashed run has no metric to pair
            if r["run_seed"] is None or r[metric] is None:
                raise SystemExit(f"{db}: run {r['runid']} of {planner}: run_seed or {metric} missing")
            key = (r["scene"], int(r["run_seed"]))
            if key in out:
                raise SystemExit(f"{db}: {planner} on {key[0]} seed {key[1]} is in another database of {spec} too")
            out[key] = float(r[metric])
            n += 1
        if n == 0:
            raise SystemExit(f"{db}: no runs of planner '{planner}'")
    return out


def main(argv):
    args, metric = [], "exploration_time_s"
    it = iter(argv[1:])
    for a in it:
        if a == "--metric":
            metric = next(it, None)
            if metric is None:
                raise SystemExit("--metric needs a column name")
        else:
            args.append(a)
    if len(args) < 2:
        raise SystemExit(__doc__)
    data = [load(a, metric) for a in args]  # every input read before any output
    scenes = sorted({k[0] for d in data for k in d})
    print(f"| scene | run set | runs | {metric} mean ± std | paired difference to the first ± SE (seeds) |")
    print("| --- | --- | --- | --- | --- |")
    for sc in scenes:
        ref = {s: v for (c, s), v in data[0].items() if c == sc}
        for i, (a, d) in enumerate(zip(args, data)):
            xs = {s: v for (c, s), v in d.items() if c == sc}
            if not xs:
                continue
            m, sd = common.mean_std(list(xs.values()))
            diff = "-"
            common_seeds = sorted(set(xs) & set(ref))
            if i > 0 and len(common_seeds) > 1:
                ds = [xs[s] - ref[s] for s in common_seeds]
                dm, dsd = common.mean_std(ds)
                diff = f"{dm:+.1f} ± {dsd / math.sqrt(len(ds)):.1f} ({len(ds)})"
            print(f"| {sc} | {a} | {len(xs)} | {m:.1f} ± {sd:.1f} | {diff} |")


if __name__ == "__main__":
    main(sys.argv)
