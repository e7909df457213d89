#!/usr/bin/python3
"""results.py STUDIES [--out FILE] [--note TEXT]: the project's results document from study folders.

STUDIES holds one folder per study, each made by the command its section names (the benchmark
writes command.txt into every study folder). Known folders, each optional:

  table1/         ompl_scope_benchmark on the paper's scenes, every planner (Table I)
  procedural/     ompl_scope_benchmark on the procedural problems of problems/
  ablations/      ompl_scope_benchmark of SCOPE and its scope_* variants (Table II)
  scale/          the scale study: ompl_scope_benchmark folders inside, each with the scene
                  sizes it ran (analysis/scale.py makes a table and figure per folder; its
                  title.txt, if any, heads it)
  observability/  one ompl_scope_scene_info JSON per scene (<scene>.json)
  soak/           soak.txt: the output of ompl_scope_soak

Any other folder with a table.md (an ompl_scope_benchmark study) gets a section titled by its
title.txt. The document (default benchmarks/RESULTS.md) is stamped with the commit, the CPU and
the date, gets the figures copied beside it (benchmarks/results/<study>/), and ends with the
committed analyses benchmarks/results/*.md, the negative results (negative.md) last. Written
atomically.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import connect, runs  # noqa: E402
from criteria import criteria_lines  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BASELINES = ("fuel", "faep", "racer", "falcon")

SECTIONS = [
    ("table1", "Table I: every planner on the paper's scenes"),
    ("procedural", "Every planner on the procedural problems"),
    ("ablations", "SCOPE's ablations (the paper's Table II)"),
    ("scale", "Scale: planning time and memory against scene size"),
    ("observability", "Observable volume of each scene"),
    ("soak", "Memory over repeated runs in one process"),
]


def fail(msg):
    sys.stderr.write(f"results.py: {msg}\n")
    raise SystemExit(2)


def stamp():
    def git(*a):
        try:
            return subprocess.run(["git", "-C", ROOT, *a], capture_output=True, text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return ""
    commit = git("rev-parse", "--short=12", "HEAD") or "unknown"
    if git("status", "--porcelain", "--untracked-files=no"):
        commit += " (with uncommitted changes)"
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
        cpu += f", {os.cpu_count()} cores"
    except OSError:
        pass
    return commit, cpu, time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())


def command_of(study):
    p = os.path.join(study, "command.txt")
    if os.path.exists(p):
        with open(p) as f:
            return f.read().strip()
    return None


def copy_figures(study, name, outdir):
    figs = os.path.join(study, "figures")
    if not os.path.isdir(figs):
        return []
    dest = os.path.join(outdir, "results", name)
    os.makedirs(dest, exist_ok=True)
    out = []
    for f in sorted(os.listdir(figs)):
        if f.endswith(".png") and not f.startswith("trajectory_"):
            shutil.copyfile(os.path.join(figs, f), os.path.join(dest, f))
            out.append(f"results/{name}/{f}")
    return out


# Run columns by meaning, under the names the harness has used for them.
COLUMNS = {
    "planning_ms_mean": ("planning_time_mean_ms", "planning_ms_mean"),
    "speed": ("flight_speed_mps", "flight_speed"),
    "wall": ("wall_time_s", "time"),
    "exploration": ("exploration_time_s", "exploration_time"),
}


def pick(r, meaning):
    for c in COLUMNS[meaning]:
        if r.get(c) is not None:
            return r[c]
    return None


def compute_summary(study):
    """SCOPE's planning time against the global planners', per scene, and speeds (from results.db)."""
    db = os.path.join(study, "results.db")
    if not os.path.exists(db):
        return []
    con = connect(db)
    by = {}
    for r in runs(con):
        by.setdefault(r["scene"], {}).setdefault(r["planner"], []).append(r)
    lines = ["| scene | SCOPE ms / iteration | mean of " + ", ".join(BASELINES) +
             " (ms) | SCOPE's reduction | speed SCOPE (m/s) | best other speed (m/s) | simulated s per wall s |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    reductions = []
    for exp in sorted(by):
        ps = by[exp]

        def mean(p, key):
            xs = [pick(r, key) for r in ps.get(p, []) if pick(r, key) is not None]
            return sum(xs) / len(xs) if xs else None
        s = mean("scope", "planning_ms_mean")
        base = [mean(p, "planning_ms_mean") for p in BASELINES if mean(p, "planning_ms_mean") is not None]
        if s is None or not base:
            continue
        b = sum(base) / len(base)
        red = 100.0 * (1.0 - s / b)
        reductions.append(red)
        speeds = {p: mean(p, "speed") for p in ps if p != "oracle"}
        other = max((v for p, v in speeds.items() if p != "scope" and v is not None), default=None)
        sims = [pick(r, "exploration") / pick(r, "wall") for rs in ps.values() for r in rs
                if pick(r, "wall") and pick(r, "exploration")]
        lines.append(f"| {exp} | {s:.2f} | {b:.2f} | {red:.1f} % | "
                     f"{speeds.get('scope') or 0:.2f} | {other or 0:.2f} | "
                     f"{(sum(sims) / len(sims)) if sims else 0:.1f} |")
    if reductions:
        lines.append("")
        lines.append(f"SCOPE's planning time is {sum(reductions) / len(reductions):.1f} % below the mean of the "
                     f"global planners' on average over these scenes (the paper: 86.9 %).")
    return lines


def benchmark_section(study, name, outdir):
    out = []
    table = os.path.join(study, "table.md")
    if not os.path.exists(table):
        fail(f"{study}: table.md: missing (expected an ompl_scope_benchmark study)")
    with open(table) as f:
        out.append(f.read().strip())
    summary = compute_summary(study)
    if summary:
        out += ["", *summary]
    db = os.path.join(study, "results.db")
    crit = criteria_lines(db) if os.path.exists(db) else []
    if len(crit) > 2:
        out += ["", "SCOPE against the lead criteria (`analysis/criteria.py`):", "", *crit]
    for fig in copy_figures(study, name, outdir):
        out.append(f"\n![{os.path.basename(fig)}]({fig})")
    return out


def observability_section(study):
    out = ["| scene | task box (m³) | reachable free (m³) | observable (m³) |", "| --- | --- | --- | --- |"]
    for f in sorted(os.listdir(study)):
        if not f.endswith(".json"):
            continue
        path = os.path.join(study, f)
        try:
            with open(path) as fh:
                j = json.load(fh)
        except (OSError, ValueError) as e:
            fail(f"{path}: not JSON ({e})")
        def g(*keys):
            for k in keys:
                if k in j:
                    return f"{j[k]:.1f}" if isinstance(j[k], (int, float)) else str(j[k])
            return "-"
        out.append(f"| {f[:-5]} | {g('task_box_m3', 'task_box_volume_m3')} | "
                   f"{g('reachable_free_m3', 'reachable_m3')} | {g('observable_m3')} |")
    return out


def soak_section(study):
    p = os.path.join(study, "soak.txt")
    if not os.path.exists(p):
        fail(f"{study}: soak.txt: missing")
    with open(p) as f:
        lines = [line.rstrip() for line in f if line.strip()]
    return ["```", *lines[-12:], "```"]


def scale_section(study, outdir):
    """analysis/scale.py over each benchmark study inside study/ (one table and figure per study: a
    study run alone on the machine is not pooled with one run under load)."""
    dirs = sorted(os.path.join(study, d) for d in os.listdir(study)
                  if os.path.exists(os.path.join(study, d, "results.db")))
    if not dirs:
        fail(f"{study}: no benchmark study (a folder with results.db) inside")
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scale.py")
    out = []
    for d in dirs:
        name = os.path.basename(d)
        dest = os.path.join(outdir, "results", "scale", name)
        os.makedirs(dest, exist_ok=True)
        r = subprocess.run([sys.executable, script, d, "--out", dest], capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"{d}: scale.py failed: {r.stderr.strip()}")
        title = name
        if os.path.exists(os.path.join(d, "title.txt")):
            with open(os.path.join(d, "title.txt")) as f:
                title = f.read().strip()
        out += [f"### {title}", ""]
        cmd = command_of(d)
        if cmd:
            out += ["Made by:", "", "```", cmd, "```", ""]
        with open(os.path.join(dest, "scale.md")) as f:
            out.append(f.read().strip())
        if os.path.exists(os.path.join(dest, "scale.png")):
            out.append(f"\n![scale.png](results/scale/{name}/scale.png)")
        out.append("")
    return out


def generic_section(study, outdir):
    """Any other benchmark study: its table, summary and figures under the folder's name."""
    return benchmark_section(study, os.path.basename(study), outdir)


def heading(study, title):
    """A study's section heading (its title.txt, else title) and the command that made it."""
    if os.path.exists(os.path.join(study, "title.txt")):
        with open(os.path.join(study, "title.txt")) as f:
            title = f.read().strip()
    out = [f"## {title}", ""]
    cmd = command_of(study)
    if cmd:
        out += ["Made by:", "", "```", cmd, "```", ""]
    return out


def take_option(args, name, default):
    """The value after name in args (both removed from args), or default when name is absent."""
    if name not in args:
        return default
    i = args.index(name)
    if i + 1 >= len(args):
        fail(f"{name}: missing value")
    value = args[i + 1]
    del args[i:i + 2]
    return value


def main(argv):
    args = list(argv)
    out = take_option(args, "--out", os.path.join(ROOT, "benchmarks", "RESULTS.md"))
    note = take_option(args, "--note", None)
    if len(args) != 1:
        raise SystemExit(__doc__)
    studies = args[0]
    if not os.path.isdir(studies):
        fail(f"{studies}: not a folder")
    outdir = os.path.dirname(os.path.abspath(out))
    commit, cpu, date = stamp()
    # The studies folder by its name only: it lives on the machine that ran them, not in the repository.
    how = f"analysis/results.py {os.path.basename(os.path.abspath(studies))}" + (" --note ..." if note else "")
    doc = ["# Results", "",
           f"Generated by `/usr/bin/python3 {how}` at commit {commit}, on {cpu}, "
           f"{date}. Do not edit: change the studies and run the command again. Simulated times, paths, "
           "coverage and collisions are deterministic (the harness's default mode) and repeat on any "
           "machine; planning times are wall clock on the machine above.", ""]
    if note:
        doc += [f"Conditions: {note}", ""]
    found = 0
    for name, title in SECTIONS:
        study = os.path.join(studies, name)
        if not os.path.isdir(study):
            continue
        found += 1
        doc += heading(study, title)
        if name in ("table1", "procedural", "ablations"):
            doc += benchmark_section(study, name, outdir)
        elif name == "observability":
            doc += observability_section(study)
        elif name == "soak":
            doc += soak_section(study)
        elif name == "scale":
            doc += scale_section(study, outdir)
        doc.append("")
    known = {n for n, _ in SECTIONS}
    for name in sorted(os.listdir(studies)):
        study = os.path.join(studies, name)
        if name in known or not os.path.exists(os.path.join(study, "table.md")):
            continue
        found += 1
        doc += heading(study, name)
        doc += generic_section(study, outdir)
        doc.append("")
    if found == 0:
        fail(f"{studies}: none of the study folders {', '.join(n for n, _ in SECTIONS)}")
    # Committed analyses and the negative results (benchmarks/results/*.md), each under its title.
    notes = os.path.join(ROOT, "benchmarks", "results")
    names = sorted(f for f in os.listdir(notes) if f.endswith(".md")) if os.path.isdir(notes) else []
    # Their links are relative to their own folder: rewritten relative to the document's.
    prefix = os.path.relpath(notes, os.path.dirname(os.path.abspath(out)))
    relink = re.compile(r"\]\((?!https?:|#|/|mailto:)([^)\s]+)\)")
    for f in sorted(names, key=lambda n: n == "negative.md"):  # the negative results last
        with open(os.path.join(notes, f)) as fh:
            text = relink.sub(lambda m: "](" + os.path.normpath(os.path.join(prefix, m.group(1))) + ")",
                              fh.read()).strip().split("\n")
        title = text[0][2:] if text and text[0].startswith("# ") else f[:-3]
        doc += [f"## {title}", "", "\n".join(text[1:] if text[0].startswith("# ") else text).strip(), ""]
    tmp = f"{out}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        f.write("\n".join(doc).rstrip() + "\n")
    os.replace(tmp, out)
    print(f"results.py: wrote {out} ({found} studies)")


if __name__ == "__main__":
    main(sys.argv[1:])
