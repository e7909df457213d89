#!/usr/bin/env bash
# Runs each libFuzzer target for SECONDS (one after the other, one process each: the machine is
# shared) on a corpus built at run time in a temp dir, and prints one summary line per target.
#   tests/fuzz/run_fuzzers.sh SECONDS [stl pcd octomap problem tsp]
# Environment: FUZZ_BUILD (build dir, default build-fuzz; configured with clang if missing),
# FUZZ_OUT (logs and crash artifacts, default /tmp/ompl_scope_fuzz), OMPL_SCOPE_MAPS (the
# shared maps, default ../shared/maps: seeds are made from them but never copied into the repo).
# Exit status 1 when a target crashed; its input is in FUZZ_OUT/<target>/crash-*.
set -euo pipefail
usage() { echo "usage: $0 SECONDS [stl|pcd|octomap|problem|tsp ...]" >&2; exit 2; }
[[ $# -ge 1 && "$1" =~ ^[0-9]+$ ]] || usage
seconds="$1"; shift
root="$(cd "$(dirname "$0")/../.." && pwd)"
targets=("$@"); [[ ${#targets[@]} -gt 0 ]] || targets=(stl pcd octomap problem tsp)
build="${FUZZ_BUILD:-$root/build-fuzz}"
out="${FUZZ_OUT:-/tmp/ompl_scope_fuzz}"
maps="${OMPL_SCOPE_MAPS:-$root/../shared/maps}"
export OMPL_SCOPE_MAPS="$maps"
# Every report is fatal; OctoMap's and libFuzzer's own leak checks stay on.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"

declare -A max_len=([stl]=65536 [pcd]=65536 [octomap]=16384 [problem]=8192 [tsp]=16384)
for t in "${targets[@]}"; do [[ -n "${max_len[$t]:-}" ]] || usage; done

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DOMPL_SCOPE_FUZZ=ON -DOMPL_SCOPE_BUILD_TESTS=OFF -DOMPL_SCOPE_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build" -j2 --target fuzz_octomap_seed $(printf 'fuzz_%s ' "${targets[@]}") >/dev/null

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3

# Small variants of the shared maps: the first N triangles / points, ASCII and binary.
make_shared_seeds() {
  local t="$1" dir="$2"
  [[ -d "$maps" ]] || return 0
  case "$t" in
    stl)
      for f in "$maps"/*.stl; do
        [[ -f "$f" ]] || continue
        b="$(basename "$f" .stl)"
        "$py" - "$f" "$dir/$b" <<'PY'
import struct, sys
d = open(sys.argv[1], 'rb').read()
n = struct.unpack_from('<I', d, 80)[0]
for k in (1, 4, 32):
    k = min(k, n)
    open(f'{sys.argv[2]}_bin{k}.stl', 'wb').write(d[:80] + struct.pack('<I', k) + d[84:84 + 50 * k])
    with open(f'{sys.argv[2]}_ascii{k}.stl', 'w') as f:
        f.write('solid s\n')
        for i in range(k):
            r = struct.unpack_from('<12f', d, 84 + 50 * i)
            f.write('facet normal %g %g %g\n outer loop\n' % r[:3])
            for j in range(3):
                f.write('  vertex %.9g %.9g %.9g\n' % r[3 + 3 * j:6 + 3 * j])
            f.write(' endloop\nendfacet\n')
        f.write('endsolid s\n')
open(f'{sys.argv[2]}_truncated.stl', 'wb').write(d[:84 + 50 * min(n, 8) + 17])
PY
        [[ $(stat -c %s "$f") -le ${max_len[stl]} ]] && cp "$f" "$dir/" || true
      done ;;
    pcd|octomap)
      for f in "$maps"/*.pcd; do
        [[ -f "$f" ]] || continue
        b="$(basename "$f" .pcd)"
        "$py" - "$f" "$dir/$b" <<'PY'
import struct, sys
lines = open(sys.argv[1]).read().split('\n')
end = next(i for i, l in enumerate(lines) if l.startswith('DATA')) + 1
head, pts = lines[:end], [l for l in lines[end:] if l.strip()]
def header(n, data):
    out = []
    for l in head:
        k = l.split(' ')[0]
        out.append(f'{k} {n}' if k in ('WIDTH', 'POINTS') else f'DATA {data}' if k == 'DATA' else l)
    return '\n'.join(out) + '\n'
for n in (1, 16, 400):
    open(f'{sys.argv[2]}_ascii{n}.pcd', 'w').write(header(n, 'ascii') + '\n'.join(pts[:n]) + '\n')
    with open(f'{sys.argv[2]}_binary{n}.pcd', 'wb') as f:
        f.write(header(n, 'binary').encode())
        for l in pts[:n]:
            f.write(struct.pack('<3f', *map(float, l.split()[:3])))
PY
      done
      if [[ "$t" == octomap ]]; then
        # OctoMap files of real geometry (the shared scenes have none): from the cloud's variants.
        for n in 16 400; do
          for f in "$dir"/*_ascii$n.pcd; do
            "$build/bin/fuzz_octomap_seed" "$f" "$n" 0.2 "${f%.pcd}" >/dev/null 2>&1 || true
          done
        done
        rm -f "$dir"/*.pcd
      fi ;;
    problem)
      for f in "$maps"/*.yaml; do [[ -f "$f" ]] && cp "$f" "$dir/epee_$(basename "$f")"; done ;;
  esac
}

status=0
mkdir -p "$out"
printf '%-8s %8s %12s %8s %8s %s\n' target seconds execs exec/s cov result
for t in "${targets[@]}"; do
  corpus="$work/$t"; mkdir -p "$corpus" "$out/$t"
  cp "$root/tests/fuzz/seeds/$t/"* "$corpus/" 2>/dev/null || true
  cp "$root/tests/fuzz/regressions/$t/"* "$corpus/" 2>/dev/null || true
  rm -f "$corpus/README.md"
  [[ "$t" == problem ]] && for f in "$root"/problems/*.yaml "$root"/problems/*/*.yaml "$root"/tests/data/*.yaml; do
    cp "$f" "$corpus/$(echo "${f#$root/}" | tr / _)"; done
  make_shared_seeds "$t" "$corpus"
  log="$out/$t/fuzz.log"
  rc=0
  # One process (no -jobs/-fork): stops at the first crash, leaving crash-<sha1> in $out/$t.
  (cd "$out/$t" && "$build/bin/fuzz_$t" "$corpus" -max_total_time="$seconds" -rss_limit_mb=2048 \
      -max_len="${max_len[$t]}" -timeout=10 -print_final_stats=1 -artifact_prefix="$out/$t/" \
      >"$log" 2>&1) || rc=$?
  last="$(grep -aE '^#[0-9]+' "$log" | tail -1 || true)"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  cov="$(echo "$last" | sed -n 's/.* cov: \([0-9]*\).*/\1/p')"
  if [[ $rc -eq 0 ]]; then result=clean; else result="CRASH (rc $rc): $(ls "$out/$t"/crash-* "$out/$t"/oom-* "$out/$t"/timeout-* "$out/$t"/leak-* 2>/dev/null | tr "\n" " " || true)"; status=1; fi
  printf '%-8s %8s %12s %8s %8s %s\n' "$t" "$seconds" "${execs:-?}" "${rate:-?}" "${cov:-?}" "$result"
  # Keep the grown corpus beside the log (outside the repo) for a later, longer run.
  rm -rf "$out/$t/corpus" && mv "$corpus" "$out/$t/corpus"
done
exit $status
