#!/usr/bin/env bash
# Installs the Debian 12 packages ompl_scope needs (idempotent; run as root).
#   bash setup.sh           what the library, the harness and a study need
#   bash setup.sh --tests   that, and what the test suite needs besides
# Boost serialization/filesystem/system and ODE are listed because OMPL's CMake config links them
# without depending on them. libjs-three gives every replay.html its three.js (r111, inlined when
# the page is written); zlib1g-dev compresses the page's data.
# For the tests: slurm-wlm and munge (tests/slurm runs its own daemons from a temporary folder;
# the packages' system services are not used); the R packages, chromium and Node run Planner
# Arena's test (tests/plannerarena: ompl-plannerarena's dependencies but r-cran-pool, not in
# Debian 12, for which the test stands in, and r-cran-v8, which the app's shinyjs does not need);
# chromium and Node also run the replay's browser test; clang-format checks the code's format.
set -euo pipefail
PKGS="build-essential cmake pkg-config libompl-dev ompl-demos libfcl-dev libccd-dev libeigen3-dev
liboctomap-dev libdynamicedt3d-dev libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-graph-dev libode-dev
python3-matplotlib python3-numpy sqlite3 zlib1g-dev libjs-three"
TEST_PKGS="clang-format git slurm-wlm munge
r-base-core r-cran-shiny r-cran-shinyjs r-cran-dplyr r-cran-dbplyr r-cran-tidyr r-cran-ggplot2 r-cran-hmisc
r-cran-rsqlite r-cran-markdown chromium nodejs"
case "${1:-}" in
  --tests) PKGS="$PKGS $TEST_PKGS" ;;
  "") ;;
  *) echo "setup.sh: unknown option '$1' (expected --tests or nothing)" >&2; exit 2 ;;
esac
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
# npm for the browser tests: Debian's package, unless the Node installed brings its own npm
# (NodeSource's nodejs does).
if [ "${1:-}" = --tests ] && ! command -v npm >/dev/null 2>&1; then
  missing="$missing npm"
fi
if [ -n "$missing" ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup.sh: installing:$missing" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing >&2
fi
