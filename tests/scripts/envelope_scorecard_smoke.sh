#!/bin/bash
# envelope-scorecard.sh end to end on a tiny draw (2 healthy units, 1 unit per fault draw): it
# runs every draw, and the summary has a row for each of them and valid JSON.
#   envelope_scorecard_smoke.sh EMAPHM SOURCE_DIR
set -euo pipefail
emaphm=$1 src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
EMAPHM=$emaphm sh "$src/examples/diagnosis/envelope-scorecard.sh" unused "$out/sc" 5000000 2 1 2 \
  > "$out/table.md" 2> "$out/err.txt" || { cat "$out/err.txt"; exit 1; }
python3 - "$out/sc/scorecard.json" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1]))["rows"]
draws = {r["draw"] for r in rows}
want = {"healthy", "winding-short", "bearing-wear", "position-bias-pos", "position-bias-neg",
        "demagnetization", "current-sensor-bias", "backlash", "jam-partial", "jam-stalled"}
missing = want - draws
assert not missing, f"no row for {sorted(missing)}"
h = [r for r in rows if r["draw"] == "healthy"][0]
assert "in 0.03 h" in h["detail"], h  # 2 units of 60 s
print(f"{len(rows)} rows for {len(draws)} draws")
PY
grep -q "^| winding-short | detection |" "$out/table.md"
