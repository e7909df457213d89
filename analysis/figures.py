#!/usr/bin/python3
"""figures.py DB OUTDIR [--runs DIR]: the paper's figures from an ompl_scope results.db.

Writes into OUTDIR:
  coverage_<scene>.png     coverage over simulated time, mean and 95 % band per planner (Fig. 4)
  planning_time.png        planning time per iteration, log-scale boxplot per scene (Fig. 6)
  trajectory_<scene>.png   top-down trajectory of run 0 of each planner, coloured by speed, over
                           its final map (Fig. 5)
  stages.png               mean time per planning iteration by stage (SCOPE first; Table III)
  ablation.png             exploration time and compute of scope_* variants vs scope (Table II),
                           only when such runs are in the DB
Per-iteration planning times, trajectories and maps come from the run folders beside the DB
(<dir of DB>/runs/<scene>/<planner>/<run>/), or from --runs DIR.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import connect, order_planners, runs  # noqa: E402

COLORS = {"scope": "tab:red", "fuel": "tab:blue", "faep": "tab:green", "falcon": "tab:purple",
          "racer": "tab:brown", "nearest_frontier": "tab:orange", "oracle": "black"}


def color(p, i):
    return COLORS.get(p, plt.cm.tab10(i % 10))


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    plt.close(fig)
    os.replace(path + ".tmp.png", path)
    print("wrote", path)


def coverage_figures(con, allruns, outdir):
    prog = {}
    for r in con.execute("SELECT runid, time, coverage_m3 FROM progress ORDER BY runid, time"):
        if r["coverage_m3"] is not None:
            prog.setdefault(r["runid"], []).append((r["time"], r["coverage_m3"]))
    for scene in sorted({r["scene"] for r in allruns}):
        srs = [r for r in allruns if r["scene"] == scene and r["runid"] in prog]
        if not srs:
            continue
        tmax = max(prog[r["runid"]][-1][0] for r in srs)
        grid = np.linspace(0, tmax, 300)
        fig, ax = plt.subplots(figsize=(7, 4.2))
        for i, p in enumerate(order_planners({r["planner"] for r in srs})):
            curves = []
            for r in srs:
                if r["planner"] != p:
                    continue
                t, c = zip(*prog[r["runid"]])
                curves.append(np.interp(grid, t, c))  # a finished run holds its final coverage
            a = np.array(curves)
            m = a.mean(axis=0)
            half = 1.96 * a.std(axis=0, ddof=1) / math.sqrt(len(a)) if len(a) > 1 else np.zeros_like(m)
            ax.plot(grid, m, color=color(p, i), label=f"{p} (n={len(a)})",
                    linestyle="--" if p == "oracle" else "-")
            ax.fill_between(grid, m - half, m + half, color=color(p, i), alpha=0.2, linewidth=0)
        ax.set_xlabel("simulated time (s)")
        ax.set_ylabel("coverage (m³)")
        ax.set_title(f"{scene}: coverage over time (mean, 95 % band)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, os.path.join(outdir, f"coverage_{scene}.png"))


def read_planning_ms(d):
    path = os.path.join(d, "planning_ms.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return [float(row["planning_ms"]) for row in csv.DictReader(f) if row["planning_ms"]]


def planning_boxplot(allruns, rundir, outdir):
    scenes = sorted({r["scene"] for r in allruns})
    fig, axes = plt.subplots(1, len(scenes), figsize=(max(5, 4.5 * len(scenes)), 4.2), squeeze=False)
    any_data = False
    for ax, scene in zip(axes[0], scenes):
        planners = [p for p in order_planners({r["planner"] for r in allruns if r["scene"] == scene})]
        data, labels = [], []
        for p in planners:
            vals = []
            for r in allruns:
                if r["scene"] == scene and r["planner"] == p:
                    v = read_planning_ms(os.path.join(rundir, scene, p, str(r.get("run_index") or 0)))
                    vals += v if v is not None else [r["planning_time_mean_ms"]]
            vals = [max(v, 1e-3) for v in vals if v is not None]
            if vals:
                data.append(vals)
                labels.append(p)
        if data:
            any_data = True
            ax.boxplot(data, showfliers=True, flierprops=dict(markersize=2, alpha=0.4))
            ax.set_xticks(range(1, len(labels) + 1), labels, rotation=30, ha="right")
        ax.set_yscale("log")
        ax.set_title(scene)
        ax.set_ylabel("planning time per iteration (ms)")
        ax.grid(alpha=0.3, axis="y")
    if any_data:
        save(fig, os.path.join(outdir, "planning_time.png"))
    else:
        plt.close(fig)


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts, pos = [], 0
    while len(parts) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        parts.append(data[pos:end])
        pos = end
    w, h = int(parts[1]), int(parts[2])
    return np.frombuffer(data[pos + 1:pos + 1 + w * h], dtype=np.uint8).reshape(h, w)


def trajectory_figures(allruns, rundir, outdir):
    for scene in sorted({r["scene"] for r in allruns}):
        planners = order_planners({r["planner"] for r in allruns if r["scene"] == scene})
        dirs = [(p, os.path.join(rundir, scene, p, "0")) for p in planners]
        dirs = [(p, d) for p, d in dirs if os.path.exists(os.path.join(d, "trajectory.csv"))
                and os.path.exists(os.path.join(d, "map_topdown.pgm"))]
        if not dirs:
            continue
        n = len(dirs)
        cols = min(n, 3)
        rows = (n + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 4.4 * rows), squeeze=False)
        sc = None
        for ax, (p, d) in zip(axes.flat, dirs):
            img = read_pgm(os.path.join(d, "map_topdown.pgm"))
            meta_path = os.path.join(d, "map_meta.json")
            if os.path.exists(meta_path):
                with open(meta_path) as f:
                    meta = json.load(f)
                ox, oy = meta["origin"][0], meta["origin"][1]
                res = meta["resolution"]
            else:
                ox, oy, res = 0.0, 0.0, 1.0
            ext = [ox, ox + img.shape[1] * res, oy, oy + img.shape[0] * res]
            ax.imshow(img, cmap="gray", vmin=0, vmax=255, extent=ext, interpolation="nearest")
            with open(os.path.join(d, "trajectory.csv")) as f:
                rows_ = list(csv.DictReader(f))
            x = np.array([float(r["x"]) for r in rows_])
            y = np.array([float(r["y"]) for r in rows_])
            v = np.array([math.sqrt(float(r["vx"]) ** 2 + float(r["vy"]) ** 2 + float(r["vz"]) ** 2) for r in rows_])
            sc = ax.scatter(x, y, c=v, cmap="jet", s=3, vmin=0, vmax=max(2.0, float(v.max()) if len(v) else 2.0))
            if len(x):
                ax.plot(x[0], y[0], "g^", markersize=9, label="start")
            ax.set_title(p)
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
        for ax in list(axes.flat)[n:]:
            ax.axis("off")
        if sc is not None:
            fig.colorbar(sc, ax=axes.ravel().tolist(), label="speed (m/s)", shrink=0.8)
        fig.suptitle(f"{scene}: trajectory of run 0 over its final map")
        fig.savefig(os.path.join(outdir, f"trajectory_{scene}.png.tmp.png"), dpi=110)
        plt.close(fig)
        os.replace(os.path.join(outdir, f"trajectory_{scene}.png.tmp.png"), os.path.join(outdir, f"trajectory_{scene}.png"))
        print("wrote", os.path.join(outdir, f"trajectory_{scene}.png"))


def stage_figure(allruns, outdir):
    planners = order_planners({r["planner"] for r in allruns})
    planners = sorted(planners, key=lambda p: (p != "scope", planners.index(p)))
    stages = sorted({k for r in allruns for k in r if k.startswith("stage_") and k.endswith("_mean_ms")
                     and r[k] is not None})
    if not stages:
        return
    fig, ax = plt.subplots(figsize=(max(6, 1.1 * len(planners) + 3), 4.5))
    bottom = np.zeros(len(planners))
    for i, s in enumerate(stages):
        vals = []
        for p in planners:
            xs = [r[s] for r in allruns if r["planner"] == p]
            xs = [x if x is not None else 0.0 for x in xs]
            vals.append(sum(xs) / len(xs) if xs else 0.0)
        vals = np.array(vals)
        if not vals.any():
            continue
        ax.bar(planners, vals, bottom=bottom, label=s[len("stage_"):-len("_mean_ms")], color=plt.cm.tab20(i % 20))
        bottom += vals
    ax.set_ylabel("mean time per planning iteration (ms)")
    ax.set_title("planning time by stage (all scenes)")
    ax.tick_params(axis="x", rotation=30)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3, axis="y")
    save(fig, os.path.join(outdir, "stages.png"))


def ablation_figure(allruns, outdir):
    variants = [p for p in order_planners({r["planner"] for r in allruns}) if p == "scope" or p.startswith("scope_")]
    if len(variants) < 2 or "scope" not in variants:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, key, label in ((axes[0], "exploration_time_s", "exploration time (s)"),
                           (axes[1], "planning_time_mean_ms", "planning time per iteration (ms)")):
        means, stds = [], []
        for p in variants:
            xs = [r[key] for r in allruns if r["planner"] == p and r[key] is not None]
            means.append(np.mean(xs) if xs else 0)
            stds.append(np.std(xs, ddof=1) if len(xs) > 1 else 0)
        ax.bar(variants, means, yerr=stds, capsize=3, color=["tab:red"] + ["tab:gray"] * (len(variants) - 1))
        ax.set_ylabel(label)
        ax.tick_params(axis="x", rotation=30)
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle("SCOPE ablations (all scenes)")
    save(fig, os.path.join(outdir, "ablation.png"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("db")
    ap.add_argument("outdir")
    ap.add_argument("--runs", default=None)
    a = ap.parse_args()
    rundir = a.runs or os.path.join(os.path.dirname(os.path.abspath(a.db)), "runs")
    os.makedirs(a.outdir, exist_ok=True)
    con = connect(a.db)
    allruns = runs(con)
    if not allruns:
        raise SystemExit(f"{a.db}: no runs")
    coverage_figures(con, allruns, a.outdir)
    planning_boxplot(allruns, rundir, a.outdir)
    trajectory_figures(allruns, rundir, a.outdir)
    stage_figure([r for r in allruns if r["planner"] != "oracle"], a.outdir)
    ablation_figure(allruns, a.outdir)


if __name__ == "__main__":
    main()
