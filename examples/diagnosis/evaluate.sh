#!/bin/sh
# Reproduces the diagnosis figures of docs/diagnosis.md sections 8 and 9.
#   examples/diagnosis/evaluate.sh [BUILD_DIR] [OUT_DIR]
# Simulates the bundled scenarios, recalibrates into OUT_DIR (the bundled calibration file is
# not touched; copy OUT_DIR/calibration.json over landing-gear.calibration.json to adopt it),
# evaluates the fault runs, then runs the 10-hour healthy false-alarm campaign. The calibration
# runs are two duty cycles of their own (calibration/duty-a.yaml, duty-b.yaml: other sine
# frequencies, amplitudes, loads and start positions); no evaluation or tour scenario is used.
set -eu
build=${1:-build}
out=${2:-diagnosis-eval}
here=$(dirname "$0")
e="$build/apps/emaphm/emaphm"
mkdir -p "$out"
for d in a b; do "$e" simulate "$here/calibration/duty-$d.yaml" -o "$out/duty-$d.h5" >/dev/null; done
"$e" simulate "$here/scenarios/healthy.yaml" -o "$out/h3.h5" --set seed=3 >/dev/null
for n in winding-short bearing-wear combined; do "$e" simulate "$here/scenarios/$n.yaml" -o "$out/$n.h5" >/dev/null; done
"$e" diagnose calibrate "$here/landing-gear.yaml" "$out/duty-a.h5" "$out/duty-b.h5" -o "$out/calibration.json"
"$e" diagnose evaluate "$here/landing-gear.yaml" --calibration "$out/calibration.json" \
  "$out/h3.h5" "$out/winding-short.h5" "$out/bearing-wear.h5" "$out/combined.h5" -o "$out/eval.json" >/dev/null
echo "fault-run evaluation: $out/eval.json"
for c in 0 1 2 3 4 5; do
  "$e" diagnose evaluate "$here/landing-gear.yaml" --calibration "$out/calibration.json" \
    --scenario "$here/scenarios/healthy.yaml" --runs 100 --first-seed $((1000 + 100 * c)) \
    --set duration=60 --disperse test.motor.resistance=0.05 --disperse test.bearing.coulomb=0.1 \
    --disperse test.bearing.viscous=0.2 --disperse test.screw.efficiency_forward=0.005 \
    --disperse test.motor.inertia=0.02 -o "$out/false-alarms-$c.json" >/dev/null
  echo "false-alarm chunk $c: $out/false-alarms-$c.json"
done
