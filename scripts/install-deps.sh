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
  libgtest-dev libgmock-dev   # unit tests
  libbenchmark-dev       # Google Benchmark
  hyperfine              # whole-command benchmarks
)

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
