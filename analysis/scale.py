#!/usr/bin/python3
"""Scale study: planning time per iteration and peak memory against scene size, per planner.

usage: scale.py STUDY_DIR... --out DIR

Each STUDY_DIR is an ompl_scope_benchmark output folder (its results.db). Scenes are grouped into
families by the part of their name before the first '_' (maze, maze_medium, maze_large -> maze);
within a family, sizes are the task-box volumes the oracle run recorded. Writes DIR/scale.md,
DIR/scale.csv and DIR/scale.png (planning mean and p95, and peak RSS, against task-box volume).
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402


def family(scene):
    return scene.split("_")[0]


def first(d, *names):
    """The value of the first of names that d has (the harness's column names, then older ones)."""
    for n in names:
        if d.get(n) is not None:
            return d[n]
    return None


def collect(dirs):
    """(scene, planner) -> aggregated row, over every run of every study folder."""
    rows = {}
    volume = {}
    for d in dirs:
        con = common.connect(os.path.join(d, "results.db"))
        for name, e in common.experiments(con).items():
            v = first(e, "task_box_volume_m3", "task_box_volume")
            if v:
                volume[name] = float(v)
        for r in common.runs(con):
            rows.setdefault((r["scene"], r["planner"]), []).append(r)
    out = []
    for (scene, planner), rs in rows.items():
        def vals(*keys):
            return [float(first(r, *keys)) for r in rs if first(r, *keys) is not None]
        mean, _ = common.mean_std(vals("planning_time_mean_ms", "planning_ms_mean"))
        p95, _ = common.mean_std(vals("planning_time_p95_ms", "planning_ms_p95"))
        rss = max(vals("peak_rss_mb", "peak_rss"), default=None)
        proc = max(vals("process_peak_rss_mb"), default=None)
        rtf = [float(first(r, "exploration_time_s", "exploration_time")) / float(first(r, "wall_time_s", "sim_wall_time"))
               for r in rs if first(r, "exploration_time_s", "exploration_time") and first(r, "wall_time_s", "sim_wall_time")]
        out.append(dict(family=family(scene), scene=scene, planner=planner, runs=len(rs),
                        completed=sum(1 for r in rs if first(r, "exploration_completed", "completed")),
                        volume=volume.get(scene), planning_ms_mean=mean, planning_ms_p95=p95,
                        peak_rss_mb=rss, process_peak_rss_mb=proc, realtime=min(rtf) if rtf else None))
    # Growth within a family: each scene's planning mean over the family's smallest scene's.
    for r in out:
        same = [o for o in out if o["family"] == r["family"] and o["planner"] == r["planner"]
                and o["volume"] is not None and o["planning_ms_mean"]]
        base = min(same, key=lambda o: o["volume"], default=None)
        r["growth"] = (r["planning_ms_mean"] / base["planning_ms_mean"]
                       if base and r["planning_ms_mean"] is not None else None)
    planners = common.order_planners(sorted({r["planner"] for r in out}))
    out.sort(key=lambda r: (r["family"], r["volume"] or 0, planners.index(r["planner"])))
    return out


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def write_table(rows, outdir):
    keys = ["family", "scene", "volume", "planner", "runs", "completed", "planning_ms_mean",
            "planning_ms_p95", "growth", "peak_rss_mb", "process_peak_rss_mb", "realtime"]
    tmp = os.path.join(outdir, "scale.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, os.path.join(outdir, "scale.csv"))
    lines = ["| scene | task box (m³) | planner | completed | planning mean (ms) | planning p95 (ms) "
             "| mean / smallest of family | peak RSS (MB) | with the outputs (MB) | real-time factor (min) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append(f"| {r['scene']} | {fmt(r['volume'], '.0f')} | {r['planner']} | "
                     f"{r['completed']}/{r['runs']} | {fmt(r['planning_ms_mean'], '.2f')} | "
                     f"{fmt(r['planning_ms_p95'], '.2f')} | {fmt(r['growth'], '.2f')}x | "
                     f"{fmt(r['peak_rss_mb'], '.0f')} | {fmt(r['process_peak_rss_mb'], '.0f')} | "
                     f"{fmt(r['realtime'], '.1f')}x |")
    tmp = os.path.join(outdir, "scale.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(outdir, "scale.md"))


def write_figure(rows, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fams = sorted({r["family"] for r in rows})
    planners = common.order_planners(sorted({r["planner"] for r in rows if r["planner"] != "oracle"}))
    fig, axes = plt.subplots(2, len(fams), figsize=(5 * len(fams), 7), squeeze=False)
    for j, fam in enumerate(fams):
        for p in planners:
            rs = sorted([r for r in rows if r["family"] == fam and r["planner"] == p and r["volume"]],
                        key=lambda r: r["volume"])
            if not rs:
                continue
            v = [r["volume"] for r in rs]
            line, = axes[0][j].plot(v, [r["planning_ms_mean"] for r in rs], "o-", label=p)
            axes[0][j].plot(v, [r["planning_ms_p95"] for r in rs], "--", color=line.get_color())
            axes[1][j].plot(v, [r["peak_rss_mb"] for r in rs], "o-", color=line.get_color(), label=p)
        axes[0][j].set_yscale("log")
        axes[0][j].set_title(f"{fam}: planning time per iteration (mean —, p95 - -)")
        axes[0][j].set_ylabel("ms")
        axes[1][j].set_title(f"{fam}: peak RSS")
        axes[1][j].set_ylabel("MB")
        axes[1][j].axhline(500, color="grey", lw=0.8, ls=":")
        for ax in (axes[0][j], axes[1][j]):
            ax.set_xlabel("task-box volume (m³)")
            ax.grid(alpha=0.3)
        axes[0][j].legend(fontsize=8)
    fig.tight_layout()
    tmp = os.path.join(outdir, "scale.tmp.png")
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, os.path.join(outdir, "scale.png"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("studies", nargs="+", help="ompl_scope_benchmark output folders")
    ap.add_argument("--out", required=True, help="folder for scale.md, scale.csv, scale.png")
    ap.add_argument("--no-figure", action="store_true", help="table only")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = collect(a.studies)
    if not rows:
        raise SystemExit("no runs in " + ", ".join(a.studies))
    write_table(rows, a.out)
    if not a.no_figure:
        write_figure(rows, a.out)
    print(open(os.path.join(a.out, "scale.md")).read(), end="")


if __name__ == "__main__":
    main()
