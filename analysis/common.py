"""Shared helpers of the analysis scripts: read an ompl_benchmark_statistics database or a run's CSV files."""
import csv
import math
import os
import sqlite3

# ompl::base::PlannerStatus::CRASH, the status OMPL (and the harness) logs for a run that crashed.
CRASH = 7


def connect(db):
    if not os.path.exists(db):
        raise SystemExit(f"{db}: no such database")
    con = sqlite3.connect(db)
    con.row_factory = sqlite3.Row
    return con


def columns(con, table):
    return [r[1] for r in con.execute(f"PRAGMA table_info({table})")]


def planner_label(name):
    return name[len("geometric_"):] if name.startswith("geometric_") else name


def runs(con):
    """Every run as a dict with 'scene', 'planner', 'runid' and the run columns."""
    cols = columns(con, "runs")
    q = ("SELECT experiments.name AS scene, plannerConfigs.name AS pname, runs.* FROM runs "
         "JOIN experiments ON runs.experimentid = experiments.id "
         "JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id ORDER BY scene, pname, runs.id")
    out = []
    for r in con.execute(q):
        d = {c: r[c] for c in cols}
        d["scene"], d["planner"], d["runid"] = r["scene"], planner_label(r["pname"]), r["id"]
        out.append(d)
    return out


def experiments(con):
    cols = columns(con, "experiments")
    return {r["name"]: {c: r[c] for c in cols} for r in con.execute("SELECT * FROM experiments")}


def mean_std(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None, None
    m = sum(xs) / len(xs)
    s = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, s


def order_planners(names):
    """Oracle last, SCOPE after the baselines (as the paper lists them), ablations after SCOPE."""
    pref = ["nearest_frontier", "fuel", "faep", "racer", "falcon", "scope"]

    def key(n):
        if n == "oracle":
            return (3, n)
        if n in pref:
            return (0, pref.index(n), n)
        if n.startswith("scope_"):
            return (1, n)
        return (0, len(pref), n)
    return sorted(names, key=key)


def read_csv(path, fields):
    """Rows of a run's CSV file as dicts, the given fields as floats (a clear error names the file,
    the row and the field)."""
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
