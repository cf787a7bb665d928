#!/bin/sh
# The operating-envelope evaluation of docs/diagnosis.md §11 (issue 13).
#   examples/diagnosis/envelope-evaluate.sh [BUILD_DIR] [OUT_DIR] [HEALTHY_CHUNKS] [FAULT_RUNS]
# 1. calibrates on the two calibration duty cycles (calibration/duty-a.yaml, duty-b.yaml: fixed
#    files, the same steps as evaluate.sh; the bundled calibration is not touched);
# 2. healthy units on duty cycles drawn from envelope.yaml, 60 s each, dispersed as in §9:
#    development draws (seeds 1000 + 100 c) and held-out draws (seeds 900000 + 100 c), each
#    HEALTHY_CHUNKS chunks of 100 runs (1.67 h per chunk; default 3 + 3 = 10 h);
# 3. FAULT_RUNS held-out units per fault (default 50): winding short 15-40 %, bearing wear
#    2-6 % of capacity, LVDT bias 0.5-2 mm, each from 20 s (one third of the run);
# 4. the further failure modes (docs/diagnosis.md §11, third and sixth rounds), FAULT_RUNS
#    held-out units each: demagnetisation 5-20 % flux, phase-a current-sensor bias 0.5-2 A,
#    backlash 0.2-1 mm, partial jam 2-8 kN (backlash and jam: the `separation` rules, §4).
# Development draws were looked at while the diagnosis was changed; held-out draws were not.
set -eu
build=${1:-build}
out=${2:-envelope-eval}
chunks=${3:-3}
fault_runs=${4:-50}
here=$(dirname "$0")
e="$build/apps/emaphm/emaphm"
cfg="$here/landing-gear.yaml"
mkdir -p "$out"
for d in a b; do "$e" simulate "$here/calibration/duty-$d.yaml" -o "$out/duty-$d.h5" >/dev/null; done
"$e" diagnose calibrate "$cfg" "$out/duty-a.h5" "$out/duty-b.h5" -o "$out/calibration.json" >/dev/null
disperse="--disperse test.motor.resistance=0.05 --disperse test.bearing.coulomb=0.1
  --disperse test.bearing.viscous=0.2 --disperse test.screw.efficiency_forward=0.005
  --disperse test.motor.inertia=0.02"
run() {  # run NAME SCENARIO RUNS FIRST_SEED [--draw ...]
  name=$1 scenario=$2 runs=$3 seed=$4
  shift 4
  # shellcheck disable=SC2086
  "$e" diagnose evaluate "$cfg" --calibration "$out/calibration.json" --scenario "$scenario" \
    --envelope "$here/envelope.yaml" --runs "$runs" --first-seed "$seed" --set duration=60 \
    $disperse "$@" -o "$out/$name.json" >/dev/null
  echo "$name: $out/$name.json"
}
c=0
while [ "$c" -lt "$chunks" ]; do
  run "healthy-dev-$c" "$here/scenarios/healthy.yaml" 100 $((1000 + 100 * c))
  run "healthy-heldout-$c" "$here/scenarios/healthy.yaml" 100 $((900000 + 100 * c))
  c=$((c + 1))
done
run winding-short "$here/envelope/winding-short.yaml" "$fault_runs" 910000 --draw faults.0.severity=0.15:0.4
run bearing-wear "$here/envelope/bearing-wear.yaml" "$fault_runs" 920000 --draw faults.0.severity=0.02:0.06
run position-bias "$here/envelope/position-bias.yaml" "$fault_runs" 930000 --draw faults.0.value=0.0005:0.002
run demagnetization "$here/envelope/demagnetization.yaml" "$fault_runs" 950000 --draw faults.0.severity=0.05:0.2
run current-sensor-bias "$here/envelope/current-sensor-bias.yaml" "$fault_runs" 951000 --draw faults.0.value=0.5:2.0
run backlash "$here/envelope/backlash.yaml" "$fault_runs" 952000 --draw faults.0.value=0.0002:0.001
run jam "$here/envelope/jam.yaml" "$fault_runs" 953000 --draw faults.0.force=2000:8000
