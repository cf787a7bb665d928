#!/usr/bin/env bash
# Regenerates docs/report-<section>.png: writes the bundled examples' outputs and their report
# (tests/browser/make-bundled-report.sh), opens it in headless Chromium and screenshots the top
# of each section (tests/browser/report_browser.mjs --section-shots).
#   scripts/report-screenshots.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bash tests/browser/make-bundled-report.sh "$build/apps/emaphm/emaphm" "$work"
node tests/browser/report_browser.mjs --report "$work/report.html" --expect-figures 24 \
  --section-shots docs
