#!/bin/sh
# Issue 13's targets, each measured on fresh draws from the operating envelope and printed
# against its target (docs/diagnosis.md §11 "The scorecard").
#   examples/diagnosis/envelope-scorecard.sh [BUILD_DIR] [OUT_DIR] [SEED_BASE] [HEALTHY_RUNS]
#                                            [FAULT_RUNS] [JOBS]
# SEED_BASE (default 1000000) picks the draws: healthy units use seeds SEED_BASE ..., draw d of
# the nine fault draws SEED_BASE + 10000 d ...; choose a base no one has looked at to measure
# generalisation (the seeds used in development are listed in docs/diagnosis.md §11).
# HEALTHY_RUNS healthy units of 60 s (default 600 = 10 h), FAULT_RUNS per fault draw (default
# 100), each fault from 20 s; JOBS evaluations at a time (default 2). The bundled config and
# calibration are used, unchanged; the dispersion is that of `diagnose evaluate` in §9.
# Paths with spaces are not supported. Writes OUT_DIR/<draw>.json (the evaluation reports), OUT_DIR/scorecard.json and prints the
# table (envelope-scorecard.py). About 0.7 s of CPU per unit.
set -eu
build=${1:-build}
out=${2:-envelope-scorecard}
base=${3:-1000000}
healthy=${4:-600}
runs=${5:-100}
jobs=${6:-2}
here=$(dirname "$0")
e=${EMAPHM:-$build/apps/emaphm/emaphm}  # EMAPHM=path overrides the binary
mkdir -p "$out"
run() {  # run NAME SCENARIO RUNS FIRST_SEED [--draw ...]
  name=$1 scenario=$2 n=$3 seed=$4
  shift 4
  "$e" diagnose evaluate "$here/landing-gear.yaml" --scenario "$scenario" \
    --envelope "$here/envelope.yaml" --runs "$n" --first-seed "$seed" --set duration=60 \
    --disperse test.motor.resistance=0.05 --disperse test.bearing.coulomb=0.1 \
    --disperse test.bearing.viscous=0.2 --disperse test.screw.efficiency_forward=0.005 \
    --disperse test.motor.inertia=0.02 "$@" -o "$out/$name.json" > /dev/null 2> "$out/$name.log" ||
    return 1
  echo "$name: $out/$name.json" >&2
}
# One line per draw: name, scenario, runs, first seed, extra arguments.
# The healthy units in chunks of 100 (healthy-0.json, ...), so that the streams stay balanced.
{
  c=0
  while [ $((100 * c)) -lt "$healthy" ]; do
    n=$((healthy - 100 * c))
    [ "$n" -gt 100 ] && n=100
    echo "healthy-$c $here/scenarios/healthy.yaml $n $((base + 100 * c))"
    c=$((c + 1))
  done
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
# JOBS streams, draw i in stream i mod JOBS, each stream sequential; a failed draw fails the script.
rm -f "$out/failed"
i=0
while [ "$i" -lt "$jobs" ]; do
  awk -v j="$jobs" -v i="$i" '(NR - 1) % j == i' "$out/draws.txt" | while read -r line; do
    # shellcheck disable=SC2086
    run $line || { echo "${line%% *}" >> "$out/failed"; cat "$out/${line%% *}.log" >&2; }
  done &
  i=$((i + 1))
done
wait
if [ -s "$out/failed" ]; then
  echo "envelope-scorecard: failed draws: $(tr '\n' ' ' < "$out/failed")" >&2
  exit 1
fi
python3 "$here/envelope-scorecard.py" "$out" --json "$out/scorecard.json"
