#!/usr/bin/env bash
# The merge job of a study submitted by submit.sh: OUT/shard1..N into OUT/all (logs, results.db,
# table, figures), written beside it under a temporary name and then moved into place.
# Arguments: OUT N BIN [--no-figures]
set -euo pipefail
out="$1" n="$2" bin="$3"
shift 3
dirs=()
for ((i = 1; i <= n; ++i)); do
  [ -e "$out/slurm/done/$i" ] || { echo "merge.sbatch: shard $i/$n has not finished ($out/slurm/done/$i)" >&2; exit 1; }
  dirs+=("$out/shard$i")
done
tmp="$out/all.tmp.${SLURM_JOB_ID:-$$}"
rm -rf "$tmp"
"$bin" --merge "${dirs[@]}" --out "$tmp" "$@" || {
  rc=$?
  rm -rf "$tmp"
  exit "$rc"
}
cp "$out/slurm/command.txt" "$tmp/command.txt"
if [ -e "$out/all" ]; then mv "$out/all" "$tmp.old"; fi
mv "$tmp" "$out/all"
rm -rf "$tmp.old"
echo "merged $n shards into $out/all"
