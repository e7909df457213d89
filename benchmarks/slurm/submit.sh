#!/usr/bin/env bash
# Submits an ompl_scope_benchmark study to Slurm: its shards as one job array (array task i runs
# "--shard i/N --resume" into OUT/shard<i>) and a merge job that starts once every task succeeded
# (OUT/all: logs, results.db, table, figures). Submitting the same command again re-runs only the
# shards that did not finish; their finished runs are kept. See benchmarks/README.md ("Slurm").
set -euo pipefail

usage() {
  cat >&2 <<'USAGE'
usage: benchmarks/slurm/submit.sh --shards N --out DIR [--cpus-per-task C] [--sbatch ARG]...
           [--bin PATH] STUDY-ARGUMENTS...
  STUDY-ARGUMENTS: those of ompl_scope_benchmark (--problems, --planners, --runs, --jobs,
  --oracle-cache, --no-figures, ...) except --shard, --resume and --merge, which this sets.
  --cpus-per-task C  cores per array task (default 2); the runs of a task share them
  --sbatch ARG       an sbatch option for every job (repeatable), e.g. --sbatch --time=02:00:00
  --bin PATH         ompl_scope_benchmark (default: build/bin/ of this checkout, or
                     $OMPL_SCOPE_BENCHMARK); it must be reachable from the compute nodes
USAGE
}
die() {
  echo "submit.sh: $*" >&2
  exit 2
}

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
command_line="benchmarks/slurm/submit.sh$(printf ' %q' "$@")"
shards="" out="" cpus=2 figures=()
bin="${OMPL_SCOPE_BENCHMARK:-$here/../../build/bin/ompl_scope_benchmark}"
sbatch_args=() study=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards | --out | --cpus-per-task | --sbatch | --bin)
      [ $# -ge 2 ] || die "$1: missing value"
      case "$1" in
        --shards) shards="$2" ;;
        --out) out="$2" ;;
        --cpus-per-task) cpus="$2" ;;
        --sbatch) sbatch_args+=("$2") ;;
        --bin) bin="$2" ;;
      esac
      shift 2
      ;;
    --no-figures) figures=(--no-figures) && shift ;;
    --shard | --resume | --merge) die "$1: set by the submit command, not a study argument" ;;
    -h | --help) usage && exit 0 ;;
    *) study+=("$1") && shift ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { usage; die "--shards: expected a number >= 1, got '$shards'"; }
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "--cpus-per-task: expected a number >= 1, got '$cpus'"
[ -n "$out" ] || { usage; die "--out: required"; }
[ ${#study[@]} -gt 0 ] || { usage; die "no study arguments (--problems ... --planners ... --runs N)"; }
[ -x "$bin" ] || die "--bin: $bin is not an executable (build ompl_scope_benchmark first)"
command -v sbatch > /dev/null || die "sbatch not found: run this on a Slurm submit host"
bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"
# A missing problem file would fail every task: say so here.
in_problems=0
for a in "${study[@]}"; do
  case "$a" in
    --problems) in_problems=1 ;;
    --*) in_problems=0 ;;
    *) [ "$in_problems" = 0 ] || [ -f "$a" ] || die "--problems: $a: no such file" ;;
  esac
done
mkdir -p "$out/slurm/logs" "$out/slurm/done"
out="$(cd "$out" && pwd)"

# The study of this folder: once submitted, a re-submission must be the same study, or --resume
# would mix runs of two studies.
args_file="$out/slurm/study.args" jobs_file="$out/slurm/jobs"
printf '%s\n' "shards=$shards" "${study[@]}" > "$args_file.new"
if [ -s "$jobs_file" ] && [ -e "$args_file" ] && ! cmp -s "$args_file" "$args_file.new"; then
  rm -f "$args_file.new"
  die "$args_file: $out holds another study (other arguments or shard count); use another --out"
fi
mv "$args_file.new" "$args_file"
# How the study was made, for the merged folder (as ompl_scope_benchmark writes command.txt).
echo "$command_line" > "$out/slurm/command.txt"

# Jobs of an earlier submission: array tasks still queued or running would race with new ones; a
# merge job still waiting is replaced by the new one.
if [ -s "$jobs_file" ]; then
  live="$(squeue -h -o '%F' 2> /dev/null | sort -u || true)"
  while read -r kind id _; do
    grep -qx "$id" <<< "$live" || continue
    if [ "$kind" = merge ]; then
      scancel "$id" && echo "submit.sh: cancelled the earlier merge job $id" >&2
    else
      die "array job $id of an earlier submission is still queued or running: wait for it or scancel $id"
    fi
  done < "$jobs_file"
fi

todo=()
for ((i = 1; i <= shards; ++i)); do
  [ -e "$out/slurm/done/$i" ] || todo+=("$i")
done
common=(--parsable --chdir="$PWD" "${sbatch_args[@]}")
dependency=()
if [ ${#todo[@]} -gt 0 ]; then
  array="$(IFS=,; echo "${todo[*]}")"
  id="$(sbatch "${common[@]}" --job-name=ompl_scope_shard --array="$array" --cpus-per-task="$cpus" \
    --output="$out/slurm/logs/shard-%A_%a.out" "$here/shard.sbatch" "$out" "$shards" "$bin" "${study[@]}")"
  id="${id%%;*}"
  echo "array $id $array" >> "$jobs_file"
  echo "submitted array job $id: shards $array of $shards (OUT/shard<i>, logs in $out/slurm/logs)"
  dependency=(--dependency="afterok:$id" --kill-on-invalid-dep=yes)
else
  echo "all $shards shards have finished: submitting the merge only"
fi
id="$(sbatch "${common[@]}" "${dependency[@]}" --job-name=ompl_scope_merge --cpus-per-task=1 \
  --output="$out/slurm/logs/merge-%j.out" "$here/merge.sbatch" "$out" "$shards" "$bin" "${figures[@]}")"
id="${id%%;*}"
echo "merge $id" >> "$jobs_file"
echo "submitted merge job $id: writes $out/all (results.db, table.md, figures)"
