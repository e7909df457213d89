#!/usr/bin/python3
"""criteria.py DB: SCOPE against the lead criteria, per scene of an ompl_scope results.db.

One Markdown row per scene that has SCOPE runs, each check a yes or no with its figures:

- time: SCOPE's mean exploration time at or below every baseline's (the oracle is no baseline);
- speed: SCOPE's mean flight speed the highest of all planners and at least MIN_SPEED m/s;
- compute: SCOPE's planning time per iteration (pooled over every iteration, as table.py) at most
  MAX_MS and at least MIN_REDUCTION below the mean of the global planners GLOBAL's;
- runs: every run of every planner with no ground-truth collision, completed, and at
  COVERAGE_FRACTION or more of the scene's observable volume (the runs that are not are named).

The means are over all runs of a planner, completed or not, as the study's table has them.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import connect, experiments, mean_std, order_planners, runs  # noqa: E402
from table import pooled_compute  # noqa: E402

MIN_SPEED = 1.8
MAX_MS = 3.0
MIN_REDUCTION = 0.90
GLOBAL = ("fuel", "faep", "falcon")
COVERAGE_FRACTION = 0.995


def yes(ok):
    return "yes" if ok else "**no**"


def scene_row(scene, rs, observable):
    by = {p: [r for r in rs if r["planner"] == p] for p in order_planners({r["planner"] for r in rs})}
    by.pop("oracle", None)
    mean = lambda p, k: mean_std([r.get(k) for r in by[p]])[0]  # noqa: E731
    others = [p for p in by if p != "scope"]
    t = mean("scope", "exploration_time_s")
    best = min(others, key=lambda p: mean(p, "exploration_time_s"), default=None)
    t_best = mean(best, "exploration_time_s") if best else None
    v = mean("scope", "flight_speed_mps")
    fastest = max(others, key=lambda p: mean(p, "flight_speed_mps"), default=None)
    v_best = mean(fastest, "flight_speed_mps") if fastest else None
    ms = pooled_compute(by["scope"])[0]
    glob = [pooled_compute(by[p])[0] for p in GLOBAL if p in by]
    ref = sum(glob) / len(glob) if glob else None
    reduction = 1.0 - ms / ref if ref else None
    bad = []
    for p, prs in by.items():
        for r in prs:
            cov = r.get("final_coverage_m3") or 0.0
            if (r.get("collisions") or 0) > 0 or not r.get("exploration_completed") or \
                    (observable and cov < COVERAGE_FRACTION * observable):
                bad.append(f"{p} seed {r.get('run_seed')} ({r.get('terminated_by')}, {cov:.1f} m³, "
                           f"{r.get('collisions') or 0} collisions)")
    return ("| {} | {:.1f} / {} {:.1f} | {} | {:.2f} / {} {:.2f} | {} | {:.2f} | {} | {} | {} | {} |".format(
        scene, t, best, t_best, yes(t <= t_best) if t_best else "-", v, fastest, v_best,
        yes(v >= v_best and v >= MIN_SPEED) if v_best else "-", ms, yes(ms <= MAX_MS),
        f"{100 * reduction:.1f} % of {ref:.2f}" if reduction is not None else "-",
        yes(reduction >= MIN_REDUCTION) if reduction is not None else "-",
        yes(not bad) + (": " + "; ".join(bad) if bad else "")))


def criteria_lines(db):
    """The table's lines (header first); only the header when no scene has SCOPE runs."""
    con = connect(db)
    exps = experiments(con)
    allruns = runs(con)
    out = [f"| scene | T SCOPE / best baseline (s) | time | speed SCOPE / fastest other (m/s) | speed "
           f"(>= {MIN_SPEED} m/s) | SCOPE ms / iteration | compute (<= {MAX_MS} ms) | reduction against "
           f"{', '.join(GLOBAL)} | reduction (>= {100 * MIN_REDUCTION:.0f} %) | every run complete, "
           f">= {100 * COVERAGE_FRACTION:.1f} % observable, 0 collisions |",
           "| --- " * 10 + "|"]
    for scene in sorted(exps):
        rs = [r for r in allruns if r["scene"] == scene]
        if any(r["planner"] == "scope" for r in rs):
            out.append(scene_row(scene, rs, exps[scene].get("observable_volume_m3")))
    return out


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    print("\n".join(criteria_lines(sys.argv[1])))


if __name__ == "__main__":
    main()
