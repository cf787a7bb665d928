#!/usr/bin/env bash
# Campaign scaling side by side in one hyperfine run (BENCHMARKS.md, "Fault-insertion
# campaigns"): one process with 1 and 2 threads, and mpirun with 1 and 2 ranks of one thread,
# on the same spec (full fidelity, 5 s simulated, diagnosed).
#   [LEVELS=4] bash bench/campaign-mpi.sh [BUILD_DIR] [RUNS]   (3 modes x LEVELS + 4 healthy runs)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$repo/build}
runs=${2:-5}
exe=$build/apps/emaphm/emaphm
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/c.yaml" <<YAML
name: scaling
model: $repo/examples/models/ema-generic.yaml
diagnosis: $repo/examples/diagnosis/landing-gear.yaml
scenario: $repo/examples/diagnosis/scenarios/healthy.yaml
failure_modes: [motor.winding_short, motor.bearing_wear, lvdt.bias]
levels: ${LEVELS:-4}
onset: {time: 2.5}
duration: 5
seed: 1
dispersion: {test.motor.resistance: 0.03}
healthy: {runs: 4}
fidelity: full
diagnosis_outputs:
  winding_short: {failure_modes: [motor.winding_short]}
  bearing_wear: {failure_modes: [motor.bearing_wear]}
  position_sensor: {failure_modes: [lvdt.bias]}
YAML
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
hyperfine -N -w 1 -r "$runs" \
  -n "1 process, 1 thread" "$exe campaign run $tmp/c.yaml -o $tmp/a.sqlite --threads 1" \
  -n "1 process, 2 threads" "$exe campaign run $tmp/c.yaml -o $tmp/b.sqlite --threads 2" \
  -n "mpirun -n 1" "mpirun -n 1 $exe campaign run $tmp/c.yaml -o $tmp/c.sqlite" \
  -n "mpirun -n 2" "mpirun -n 2 $exe campaign run $tmp/c.yaml -o $tmp/d.sqlite"
