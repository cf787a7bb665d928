#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to the main job: installs the packages, builds
# emaphm (Release) and simulates the bundled default landing-gear test-bed scenario, printing
# its summary, then writes the run's HTML report (offline, figures inlined) and prints its path.
# Then closes the loop on the bundled design model: runs the bundled fault-insertion campaign
# (examples/campaigns/ema-generic.yaml: every simulator-linked failure mode inserted, diagnosed
# and scored, about 1-2 minutes on 2 cores) and prints its summary and the declared-against-
# measured detection table of the FMECA (docs/campaigns.md).
# Output: out/landing-gear.h5, out/landing-gear.summary.json, out/landing-gear.report.html,
# out/campaign.sqlite, out/campaign.summary.json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset dev -B build >/dev/null
cmake --build build --target emaphm -j"$(nproc)"
mkdir -p out
./build/apps/emaphm/emaphm simulate examples/scenarios/landing-gear.yaml -o out/landing-gear.h5 \
  --summary-json out/landing-gear.summary.json "$@"
./build/apps/emaphm/emaphm report out/landing-gear.h5 out/landing-gear.summary.json \
  -o out/landing-gear.report.html --title "ema-phm: default landing-gear test bed" -q
./build/apps/emaphm/emaphm campaign run examples/campaigns/ema-generic.yaml -o out/campaign.sqlite
./build/apps/emaphm/emaphm campaign summary out/campaign.sqlite --json out/campaign.summary.json
./build/apps/emaphm/emaphm design analyze examples/models/ema-generic.yaml -a diagnosability,coverage,trade \
  --measured out/campaign.summary.json
