#!/usr/bin/env bash
# Installs every Debian 12 package ompl_scope needs (idempotent; run as root).
# Boost serialization/filesystem/system and ODE are listed because OMPL's CMake
# config links them without depending on them. slurm-wlm and munge are for tests/slurm, which
# runs its own daemons from a temporary folder (the packages' system services are not used).
# The R packages, chromium and nodejs/npm run Planner Arena's test (tests/plannerarena):
# ompl-plannerarena's dependencies but r-cran-pool (not in Debian 12; the test stands in for it)
# and r-cran-v8 (the app's shinyjs needs no V8).
# libjs-three gives replay.html its three.js (r111, inlined at write time); chromium renders it
# in the replay's browser test.
set -euo pipefail
PKGS="build-essential cmake pkg-config libompl-dev ompl-demos libfcl-dev libccd-dev libeigen3-dev
liboctomap-dev libdynamicedt3d-dev libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-graph-dev libode-dev
python3-matplotlib python3-numpy sqlite3 clang-format git slurm-wlm munge
r-base-core r-cran-shiny r-cran-shinyjs r-cran-dplyr r-cran-dbplyr r-cran-tidyr r-cran-ggplot2 r-cran-hmisc
r-cran-rsqlite r-cran-markdown chromium nodejs zlib1g-dev libjs-three"
# The browser tests install their npm packages into the build folder: Debian's npm, unless the
# installed Node brings its own (NodeSource's nodejs does, and conflicts with Debian's npm).
command -v npm >/dev/null 2>&1 || PKGS="$PKGS npm"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
# npm: Debian's package, unless a nodejs that bundles its own npm is installed.
command -v npm > /dev/null || missing="$missing npm"
if [ -n "$missing" ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup.sh: installing:$missing" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing >&2
fi
