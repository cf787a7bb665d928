#!/bin/sh
# Demagnetisation versus winding short, and the shorted phase (docs/diagnosis.md §11,
# "Demagnetisation and the shorted phase"), on held-out envelope draws.
#   examples/diagnosis/phase-evaluate.sh [EMAPHM] [CONFIG] [OUT_DIR] [FIRST_DEMAG] [FIRST_SHORT] [RUNS] [all|demag|short]
# Demagnetisation 5-20 % flux, RUNS units from seed FIRST_DEMAG; winding short 15-40 % in three
# streams, one per phase (the preset's phase is not drawn): about RUNS / 3 units each from
# FIRST_SHORT on. 60 s, the fault from 20 s, duty cycle from envelope.yaml, dispersed units as in
# envelope-evaluate.sh, the calibration named by CONFIG. CONFIG may be an older config without the
# isolation section (to measure main's binary on the same seeds).
set -eu
e=${1:-build/apps/emaphm/emaphm}
here=$(dirname "$0")
cfg=${2:-$here/landing-gear.yaml}
out=${3:-phase-eval}
demag=${4:-950100}
short=${5:-910200}
runs=${6:-50}
what=${7:-all}
mkdir -p "$out"
disperse="--disperse test.motor.resistance=0.05 --disperse test.bearing.coulomb=0.1
  --disperse test.bearing.viscous=0.2 --disperse test.screw.efficiency_forward=0.005
  --disperse test.motor.inertia=0.02"
run() {  # run NAME SCENARIO RUNS FIRST_SEED [args ...]
  name=$1 scenario=$2 n=$3 seed=$4
  shift 4
  # shellcheck disable=SC2086
  "$e" diagnose evaluate "$cfg" --scenario "$scenario" --envelope "$here/envelope.yaml" \
    --runs "$n" --first-seed "$seed" --set duration=60 $disperse "$@" -o "$out/$name.json" >/dev/null
  echo "$name: $out/$name.json"
}
third=$(( (runs + 2) / 3 ))
if [ "$what" != short ]; then
  run demagnetization "$here/envelope/demagnetization.yaml" "$runs" "$demag" \
    --draw faults.0.severity=0.05:0.2
fi
[ "$what" = demag ] && exit 0
s=$short
for p in a b c; do
  n=$third
  [ "$p" = c ] && n=$((runs - 2 * third))
  run "winding-short-$p" "$here/envelope/winding-short.yaml" "$n" "$s" \
    --draw faults.0.severity=0.15:0.4 --set faults.0.phase=$p
  s=$((s + third))
done
