#!/usr/bin/env bash
# One array task of a study submitted by submit.sh: shard SLURM_ARRAY_TASK_ID of N into
# OUT/shard<i>. Always --resume, so a re-run task keeps the runs it finished before it died.
# A finished shard is marked OUT/slurm/done/<i> (submit.sh does not re-run it).
# Arguments: OUT N BIN STUDY-ARGUMENTS...
set -uo pipefail
out="$1" n="$2" bin="$3"
shift 3
i="${SLURM_ARRAY_TASK_ID:?shard.sbatch runs as a task of a job array}"
rm -f "$out/slurm/done/$i"
echo "shard $i/$n on $(hostname), ${SLURM_CPUS_PER_TASK:-?} cores, job ${SLURM_ARRAY_JOB_ID:-?}_$i"
"$bin" "$@" --shard "$i/$n" --resume --no-figures --out "$out/shard$i"
rc=$?
[ "$rc" -eq 0 ] && touch "$out/slurm/done/$i"
exit "$rc"
