#!/bin/bash
# The README tour, run top to bottom as written: the commands are read from the ```sh block of
# README.md's "## Tour" section (so the two cannot drift apart), run in order in a fresh
# directory, and each must exit 0. Only the substitutions below (the README says so beside each
# command) shorten long runs; each must match exactly one command, so a changed README fails
# here rather than silently running something else. A few outputs are then checked: the
# healthy run of step 1 must give no detection, the winding short must be detected.
# Usage: tour_test.sh EMAPHM_BINARY SOURCE_DIR
set -u
E_BIN=$(realpath "$1")
SRC=$(realpath "$2")
. "$(dirname "$0")/lib.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/emaphm-tour.XXXXXX")
trap 'rm -rf "$work"' EXIT
# The tour runs from a repository root: examples/ and build/apps/emaphm/emaphm there, the data
# in ../shared.
mkdir -p "$work/repo/build/apps/emaphm"
ln -s "$SRC/examples" "$work/repo/examples"
ln -s "$E_BIN" "$work/repo/build/apps/emaphm/emaphm"
[ -d "$SRC/../shared" ] && ln -s "$(realpath "$SRC/../shared")" "$work/shared"
cd "$work/repo" || exit 1

# "old|new": fixed-string substitutions that shorten the tour for the test suite.
subs=(
  "--set duration=3600|--set duration=60"
  "--runs 100 --set duration=60|--runs 2 --set duration=20"
  "-o campaign.sqlite   #|-o campaign.sqlite --max-runs 3  #"
  "--synthetic --runs 200|--synthetic --runs 10"
  "--runs 4 --threads 2 --json rtf.json|--runs 1 --threads 2 --json rtf.json"
)

# The commands: the ```sh block after "## Tour", continuation lines joined, comments and blank
# lines dropped.
mapfile -t cmds < <(awk '
  /^## Tour/ { in_tour = 1; next }
  in_tour && /^## / { exit }
  in_tour && /^```sh/ { in_block = 1; next }
  in_block && /^```/ { exit }
  in_block {
    line = $0
    if (line ~ /^[ \t]*#/ || line ~ /^[ \t]*$/) next
    if (cont != "") { sub(/^[ \t]+/, "", line); line = cont " " line }
    if (line ~ /\\[ \t]*(#.*)?$/) { sub(/\\[ \t]*(#.*)?$/, "", line); cont = line; next }
    cont = ""
    print line
  }' "$SRC/README.md")
[ "${#cmds[@]}" -ge 10 ] || { echo "FAIL: found only ${#cmds[@]} tour commands in README.md"; exit 1; }

for s in "${subs[@]}"; do
  old=${s%%|*}
  new=${s#*|}
  n=0
  for i in "${!cmds[@]}"; do
    if [[ "${cmds[$i]}" == *"$old"* ]]; then
      cmds[$i]=${cmds[$i]//"$old"/"$new"}
      n=$((n + 1))
    fi
  done
  [ "$n" = 1 ] || { echo "FAIL: substitution '$old' matched $n tour commands (expected 1)"; fails=$((fails + 1)); }
done

for c in "${cmds[@]}"; do
  echo "+ $c"
  start=$(date +%s.%N)
  eval "$c" > "$work/step.log" 2>&1  # in this shell: the tour's E=... assignment holds
  rc=$?
  out=$(cat "$work/step.log")
  printf '%s\n' "$out" | tail -n 4 | sed 's/^/    /'
  printf '    (%.1f s)\n' "$(echo "$(date +%s.%N) - $start" | bc)"
  if [ "$rc" != 0 ]; then
    echo "FAIL: exit code $rc: $c"
    printf '%s\n' "$out" | head -20 | sed 's/^/    /'
    fails=$((fails + 1))
    continue
  fi
  # Checks on particular steps.
  case "$c" in
    *"diagnose run"*" run.h5 "*)
      expect_out "no detections" "the tour's healthy run (step 1) must give no detection" ;;
    *"diagnose run"*" ws.h5 "*)
      expect_out "winding_short" "the winding short must be detected" ;;
  esac
done
finish
