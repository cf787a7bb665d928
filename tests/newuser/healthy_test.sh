#!/bin/bash
# Every healthy bundled test-bed scenario (no faults: section), diagnosed with the bundled
# config and calibration, gives no detection, whatever its start position (0.02-0.08 m); none
# of them is a calibration run (examples/diagnosis/calibration/ are). Scenarios of another
# configuration (single-actuator, motor-alone) lack the test bed's channels and are skipped.
# Usage: healthy_test.sh EMAPHM_BINARY SOURCE_DIR
set -u
E=$(realpath "$1")
SRC=$(realpath "$2")
. "$(dirname "$0")/lib.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/emaphm-healthy.XXXXXX")
trap 'rm -rf "$work"' EXIT
DC=$SRC/examples/diagnosis/landing-gear.yaml
n=0
for s in "$SRC"/examples/scenarios/*.yaml "$SRC"/examples/diagnosis/scenarios/*.yaml; do
  grep -q '^faults:' "$s" && continue
  grep -Eq '^configuration: *test-bed' "$s" || { echo "skip $(basename "$s") (not a test-bed scenario)"; continue; }
  name=$(basename "$s" .yaml)
  run "$E" simulate "$s" -q -o "$work/$name.h5"
  expect_rc 0 "simulate $name"
  run "$E" diagnose run "$DC" "$work/$name.h5" -o "$work/$name-diag.h5"
  expect_rc 0 "diagnose $name"
  expect_out "no detections" "healthy scenario $name"
  echo "$name: $(printf '%s\n' "$out" | sed -n 2p)"
  n=$((n + 1))
done
[ "$n" -ge 4 ] || { echo "FAIL: only $n healthy scenarios found"; fails=$((fails + 1)); }
finish
