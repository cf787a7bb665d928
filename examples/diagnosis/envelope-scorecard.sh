#!/bin/sh
# Issue 13's targets, each measured on fresh draws from the operating envelope and printed
# against its target (docs/diagnosis.md §11 "The scorecard").
#   examples/diagnosis/envelope-scorecard.sh [BUILD_DIR] [OUT_DIR] [SEED_BASE] [HEALTHY_RUNS]
#                                            [FAULT_RUNS] [JOBS]
# SEED_BASE (default 1000000) picks the draws: healthy units use seeds SEED_BASE ..., draw d of
# the nine fault draws SEED_BASE + 10000 d ...; choose a base no one has looked at to measure
# generalisation (the seeds used in development are listed in docs/diagnosis.md §11).
# HEALTHY_RUNS healthy units of 60 s (default 600 = 10 h), FAULT_RUNS per fault draw (default
# 100), each fault from 20 s; JOBS threads per evaluation (default 2; the reports are the same
# bytes whatever the number). The bundled config and calibration are used, unchanged; the
# dispersion is that of `diagnose evaluate` in §9. OUT_DIR must be new or hold no .json file
# (the summary pools every healthy report in it). Paths with spaces are not supported.
# Writes OUT_DIR/<draw>.json (the evaluation reports) and OUT_DIR/scorecard.json, and prints
# the table (envelope-scorecard.py). About 1 s of CPU per unit.
set -eu
build=${1:-build}
out=${2:-envelope-scorecard}
base=${3:-1000000}
healthy=${4:-600}
runs=${5:-100}
jobs=${6:-2}
here=$(dirname "$0")
e=${EMAPHM:-$build/apps/emaphm/emaphm}  # EMAPHM=path overrides the binary
if ls "$out"/*.json > /dev/null 2>&1; then
  echo "envelope-scorecard: $out already holds .json files: give a new or empty directory" >&2
  exit 2
fi
mkdir -p "$out"
run() {  # run NAME SCENARIO RUNS FIRST_SEED [--draw ...]
  name=$1 scenario=$2 n=$3 seed=$4
  shift 4
  "$e" diagnose evaluate "$here/landing-gear.yaml" --scenario "$scenario" \
    --envelope "$here/envelope.yaml" --runs "$n" --first-seed "$seed" --set duration=60 \
    --disperse test.motor.resistance=0.05 --disperse test.bearing.coulomb=0.1 \
    --disperse test.bearing.viscous=0.2 --disperse test.screw.efficiency_forward=0.005 \
    --disperse test.motor.inertia=0.02 --threads "$jobs" "$@" -o "$out/$name.json" < /dev/null > /dev/null 2> "$out/$name.log" ||
    return 1
  echo "$name: $out/$name.json" >&2
}
# One line per draw: name, scenario, runs, first seed, extra arguments.
{
  echo "healthy $here/scenarios/healthy.yaml $healthy $base"
  echo "winding-short $here/envelope/winding-short.yaml $runs $((base + 10000)) --draw faults.0.severity=0.15:0.4"
  echo "bearing-wear $here/envelope/bearing-wear.yaml $runs $((base + 20000)) --draw faults.0.severity=0.02:0.06"
  echo "position-bias-pos $here/envelope/position-bias.yaml $runs $((base + 30000)) --draw faults.0.value=0.0005:0.002"
  echo "position-bias-neg $here/envelope/position-bias.yaml $runs $((base + 40000)) --draw faults.0.value=-0.002:-0.0005"
  echo "demagnetization $here/envelope/demagnetization.yaml $runs $((base + 50000)) --draw faults.0.severity=0.05:0.2"
  echo "current-sensor-bias $here/envelope/current-sensor-bias.yaml $runs $((base + 60000)) --draw faults.0.value=0.5:2.0"
  echo "backlash $here/envelope/backlash.yaml $runs $((base + 70000)) --draw faults.0.value=0.0002:0.001"
  echo "jam-partial $here/envelope/jam.yaml $runs $((base + 80000)) --draw faults.0.force=2000:12000"
  echo "jam-stalled $here/envelope/jam.yaml $runs $((base + 90000)) --draw faults.0.force=14000:50000"
} > "$out/draws.txt"
# One draw after the other, each on JOBS threads; a failed draw fails the script.
while read -r line; do
  # shellcheck disable=SC2086
  run $line || {
    cat "$out/${line%% *}.log" >&2
    echo "envelope-scorecard: draw ${line%% *} failed" >&2
    exit 1
  }
done < "$out/draws.txt"
python3 "$here/envelope-scorecard.py" "$out" --json "$out/scorecard.json"
