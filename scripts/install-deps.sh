#!/usr/bin/env bash
# Installs every Debian package that ema-phm's build, tests and benchmarks need.
# Idempotent; run as root on Debian 12 (bookworm). Nothing else is downloaded.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev          # linear algebra (Eigen 3.4)
  libyaml-dev            # scenario / model / config files (libs/core's YAML reader)
  libyaml-cpp-dev libfyaml-dev   # bench/yaml_bench.cc only: the parsers libyaml was chosen against
  libfmt-dev             # formatting
  libcli11-dev           # command-line parsing
  nlohmann-json3-dev     # JSON summaries
  libhdf5-dev            # HDF5 output and input
  libceres-dev           # nonlinear least squares (diagnosis)
  libsundials-dev        # CVODE stiff/adaptive integrator
  libsqlite3-dev         # fault-insertion campaign result stores (libs/workflow)
  libopenmpi-dev openmpi-bin   # campaigns across MPI ranks and machines (libs/cluster, mpirun)
  libgtest-dev libgmock-dev   # unit tests
  libbenchmark-dev       # Google Benchmark
  libgraphviz-dev        # `emaphm design graph -o model.svg`: SVG layout through libgvc
  hyperfine              # whole-command benchmarks
  cppcheck               # the generated on-board monitor is checked by it (libs/codegen)
  valgrind               # callgrind instruction counts of the generated monitor (BENCHMARKS.md)
  gcc-arm-linux-gnueabihf libc6-dev-armhf-cross qemu-user  # the monitor on 32-bit ARM (qemu-arm)
  python3-dev python3-numpy python3-pybind11   # the Python module (python/, docs/python.md)
  python3-pytest python3-pandas                # its tests; to_pandas() and DataFrame input
  chromium               # headless browser for the HTML report's tests (tests/browser)
)
# Node.js runs npm (below), the SVG export of `emaphm report --figures` and the browser test.
# Installed only when absent: a machine may carry a newer nodejs (with its own npm) than Debian's.
command -v node > /dev/null || PACKAGES+=(nodejs)
command -v npm > /dev/null || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present" >&2
fi

# The report's JavaScript (vega, vega-lite, vega-embed; playwright-core for the browser test),
# exactly the versions pinned by tools/report-js/package-lock.json, from the npm registry. The
# build embeds the bundles, so nothing is fetched at build or run time.
repo=$(cd "$(dirname "$0")/.." && pwd)
js=$repo/tools/report-js
want=$(sha256sum < "$js/package-lock.json")
if [ "$(cat "$js/node_modules/.emaphm-lock.sha256" 2>/dev/null)" != "$want" ]; then
  echo "install-deps: npm ci in tools/report-js" >&2
  npm ci --prefix "$js" --no-audit --no-fund --loglevel=error
  echo "$want" > "$js/node_modules/.emaphm-lock.sha256"
else
  echo "install-deps: tools/report-js/node_modules matches package-lock.json" >&2
fi
