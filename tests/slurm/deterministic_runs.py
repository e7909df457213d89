#!/usr/bin/python3
"""Prints the runs of a results.db that repeat in deterministic mode, one line per run:
"<experiment>/<planner>/<run_index><TAB><column>=<value>;...<TAB><progress samples>", sorted.
Left out: row ids (they follow import order) and what the wall clock or the allocator measures."""
import sqlite3
import sys

WALL = {"time", "memory", "wall_time_s", "peak_rss_mb", "process_peak_rss_mb", "planning_time_so_far_s"}
WALL_PREFIXES = ("planning_time_", "replan_time_", "cycle_time_", "stage_", "perception_")
IDS = {"id", "experimentid", "plannerid"}


def deterministic(column):
    return column not in WALL and column not in IDS and not column.startswith(WALL_PREFIXES)


def main(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    columns = [r[1] for r in db.execute("PRAGMA table_info(runs)")]
    keep = sorted(c for c in columns if deterministic(c))
    pcolumns = [r[1] for r in db.execute("PRAGMA table_info(progress)")]
    pkeep = [c for c in pcolumns if c != "runid" and deterministic(c)]
    rows = db.execute(
        "SELECT runs.id, experiments.name, plannerConfigs.name, "
        + ", ".join(f"runs.{c}" for c in keep)
        + " FROM runs JOIN experiments ON runs.experimentid = experiments.id"
        " JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id"
    ).fetchall()
    lines = []
    for run_id, experiment, planner, *values in rows:
        props = ";".join(f"{c}={v!r}" for c, v in zip(keep, values))
        progress = db.execute(
            "SELECT " + ", ".join(pkeep) + " FROM progress WHERE runid = ? ORDER BY time", (run_id,)
        ).fetchall()
        samples = ";".join(",".join(repr(v) for v in p) for p in progress)
        run_index = values[keep.index("run_index")]
        lines.append(f"{experiment}/{planner}/{run_index}\t{props}\t{samples}")
    for line in sorted(lines):
        print(line)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: deterministic_runs.py results.db")
    main(sys.argv[1])
