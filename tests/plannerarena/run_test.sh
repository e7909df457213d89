#!/usr/bin/env bash
# Planner Arena, the OMPL benchmark database viewer (Debian's ompl-plannerarena, an R/Shiny app),
# on a study database of ompl_scope_benchmark, driven by headless Chromium (drive.js).
#
#   run_test.sh BUILD_DIR
#
# Builds a small deterministic study (PLANNERARENA_PROBLEMS, default two tiny test problems;
# PLANNERARENA_TIME_LIMIT, default 20 s; PLANNERARENA_STUDY_ARGS, more options) into BUILD_DIR/plannerarena/study, makes the viewer's
# database from its logs plus a copy of them under a second version label (the Regression page
# compares versions and draws nothing for one), starts the app on 127.0.0.1, and opens Overall
# performance (exploration time, final coverage), Progress (coverage) and Regression. Fails on any
# error in the app's log, any plot not drawn, or a progress curve that does not rise.
# Screenshots, report.json and the app's log: BUILD_DIR/plannerarena/artifacts.
#
# Debian 12 cannot install ompl-plannerarena (it depends on r-cran-pool, which Debian 12 lacks):
# its .deb is fetched with apt-get download and unpacked with dpkg -x, and the one use of pool in
# server.R becomes a plain DBI connection. Its other dependencies come from setup.sh.
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:?usage: run_test.sh BUILD_DIR}" && pwd)"
work="$build/plannerarena"
art="$work/artifacts"
problems="${PLANNERARENA_PROBLEMS:-$src/tests/data/bench_tiny.yaml $src/tests/data/maze_small.yaml}"
limit="${PLANNERARENA_TIME_LIMIT:-20}"
extra="${PLANNERARENA_STUDY_ARGS:-}"  # e.g. --no-oracle for scenes whose oracle run is long
study="${PLANNERARENA_STUDY_DIR:-}"  # an existing study's output folder instead of a new study
mkdir -p "$work"
rm -rf "$art" "$work/app" "$work/pkg" "$work/second_version"
[ -n "$study" ] || rm -rf "$work/study"
mkdir -p "$art"
t0=$(date +%s)
step() { echo "[plannerarena] $(($(date +%s) - t0)) s: $*"; }

# 1. The study (deterministic, the harness's default) and the viewer's database.
if [ -z "$study" ]; then
  study="$work/study"
  step "study: $problems, time limit $limit s"
  # shellcheck disable=SC2086
  "$build/bin/ompl_scope_benchmark" --problems $problems --planners nearest_frontier,scope --runs 2 --jobs 2 \
    --time-limit "$limit" --no-figures --oracle-cache "$work/oracle_cache" --out "$study" $extra \
    > "$art/study.out" 2> "$art/study.err" || { cat "$art/study.err"; exit 1; }
fi
mkdir -p "$work/second_version"
for log in "$study"/*.log; do
  sed '1s/^\(ompl_scope version .*\)$/\1_copy/' "$log" > "$work/second_version/$(basename "$log")"
done
# The copy first: the app's Overall performance page shows the last version by default.
/usr/bin/python3 /usr/bin/ompl_benchmark_statistics "$work"/second_version/*.log "$study"/*.log \
  -d "$work/plannerarena.db.tmp" > "$art/import.out" 2>&1
mv "$work/plannerarena.db.tmp" "$work/plannerarena.db"
if grep -qi "warning\|error" "$art/import.out"; then cat "$art/import.out"; exit 1; fi

# 2. The app: the Debian package's files, pool replaced by DBI.
deb=$(ls "$work"/deb/ompl-plannerarena_*.deb 2>/dev/null | head -n 1 || true)
if [ -z "$deb" ]; then
  mkdir -p "$work/deb"
  (cd "$work/deb" && { apt-get download ompl-plannerarena > /dev/null 2>&1 ||
    { apt-get update -qq && apt-get download ompl-plannerarena > /dev/null; }; })
  deb=$(ls "$work"/deb/ompl-plannerarena_*.deb | head -n 1)
fi
step "app from $(basename "$deb")"
dpkg -x "$deb" "$work/pkg"
cp -r "$work/pkg/usr/share/ompl/plannerarena" "$work/app"
sed -i -e 's/^library(pool)$/library(DBI)/' \
  -e 's/con <- dbPool(RSQLite::SQLite(), dbname = database)/con <- DBI::dbConnect(RSQLite::SQLite(), dbname = database)/' \
  "$work/app/server.R"
grep -q 'DBI::dbConnect' "$work/app/server.R" || { echo "server.R: no dbPool line to replace" >&2; exit 1; }
cp "$work/plannerarena.db" "$work/app/www/benchmark.db"
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
Rscript -e "shiny::runApp('$work/app', host = '127.0.0.1', port = $port, launch.browser = FALSE)" \
  > "$art/app.log" 2>&1 &
app=$!
trap 'kill $app 2>/dev/null || true' EXIT
for _ in $(seq 1 240); do
  /usr/bin/python3 -c "import socket; socket.create_connection(('127.0.0.1', $port), 1)" 2>/dev/null && break
  kill -0 $app 2>/dev/null || { cat "$art/app.log"; exit 1; }
  sleep 0.5
done
step "app on 127.0.0.1:$port"

# 3. playwright-core (exact version of package.json) in the build folder, then the browser.
node_dir="$work/node"
if ! cmp -s "$src/tests/plannerarena/package.json" "$node_dir/package.json" ||
   [ ! -d "$node_dir/node_modules/playwright-core" ]; then
  mkdir -p "$node_dir"
  cp "$src/tests/plannerarena/package.json" "$node_dir/package.json"
  (cd "$node_dir" && npm install --no-audit --no-fund --loglevel=error > /dev/null)
fi
step "browser"
rc=0
NODE_PATH="$node_dir/node_modules" node "$src/tests/plannerarena/drive.js" "http://127.0.0.1:$port/" "$art" \
  exploration_time_s,final_coverage_m3 coverage_m3 || rc=$?
kill $app 2>/dev/null || true
wait $app 2>/dev/null || true
trap - EXIT

# 4. The app's log: any error fails, and any warning but two about the app's own code under
# Debian 12's R packages: its ui.R passes useShinyjs() to navbarPage among the tabs (shiny), and
# its server.R selects columns with a plain character vector (tidyselect's deprecation).
echo "[plannerarena] app log:"
sed 's/^/  | /' "$art/app.log"
if grep -iE "error|warning" "$art/app.log" |
   grep -v -e "^Warning: Navigation containers expect a collection of .bslib::nav()" \
     -e "^Warning: Using an external vector in selections was deprecated in tidyselect" | grep -q .; then
  echo "[plannerarena] FAIL: the app's log has errors or warnings" >&2
  rc=1
fi
step "done (exit $rc); screenshots in $art"
exit $rc
