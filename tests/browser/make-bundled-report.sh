#!/usr/bin/env bash
# Writes the outputs of the bundled examples and one report of them all:
#   tests/browser/make-bundled-report.sh EMAPHM OUT_DIR
# OUT_DIR/report.html covers: the design analysis of examples/models/ema-generic.yaml; the
# diagnosis winding-short scenario simulated (HDF5 + summary), diagnosed (output + summary) and
# evaluated; a prognostics evaluation on synthetic-law trajectories; the Cranfield rig
# validation; the rig twin's check and overlays (examples/twin/cranfield-rig-tuned.yaml). Used by the browser test (ctest fixture) and by
# scripts/report-screenshots.sh for docs/report-*.png.
set -euo pipefail
e=$(realpath "$1")
out=$2
repo=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
cd "$out"
out=$PWD
ex=$repo/examples
"$e" design analyze "$ex/models/ema-generic.yaml" -f json -o design.json
"$e" simulate "$ex/diagnosis/scenarios/winding-short.yaml" -q -o winding-short.h5 \
  --summary-json winding-short.summary.json
"$e" diagnose run "$ex/diagnosis/landing-gear.yaml" winding-short.h5 -o winding-short.diag.h5 \
  --summary-json winding-short.diag.json > /dev/null
"$e" diagnose evaluate "$ex/diagnosis/landing-gear.yaml" winding-short.h5 -o evaluation.json \
  > /dev/null
"$e" prognose evaluate "$ex/prognostics/bearing-wear.yaml" --synthetic --runs 20 \
  --json prognostics-evaluation.json > /dev/null
"$e" validate cranfield --train "$repo/../shared/data/cranfield-linear-actuator" --far 0.05 \
  --json cranfield.json > /dev/null
# The twin from the checkout root, so that the paths in its outputs do not name the checkout.
(cd "$repo" && "$e" twin check examples/twin/cranfield-rig-tuned.yaml \
  --data ../shared/data/cranfield-linear-actuator --json "$out/twin-check.json" > /dev/null)
(cd "$repo" && "$e" twin figures examples/twin/cranfield-rig-tuned.yaml \
  --data ../shared/data/cranfield-linear-actuator --json "$out/twin-overlay.json" > /dev/null)
"$e" report design.json winding-short.h5 winding-short.summary.json winding-short.diag.h5 \
  winding-short.diag.json evaluation.json prognostics-evaluation.json cranfield.json \
  twin-check.json twin-overlay.json -o report.html \
  --title "ema-phm bundled examples" -q
