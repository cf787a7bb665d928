#!/bin/bash
# The mistakes of issue 18, each checked for the message, exit code and files a new user should
# get. Usage: mistakes_test.sh EMAPHM_BINARY SOURCE_DIR
set -u
E=$(realpath "$1")
SRC=$(realpath "$2")
. "$(dirname "$0")/lib.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/emaphm-mistakes.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
LG=$SRC/examples/scenarios/landing-gear.yaml
DC=$SRC/examples/diagnosis/landing-gear.yaml

# --- mistyped commands and options: named, with the closest valid one, exit 2 ----------------
run "$E" simulat
expect_rc 2 "mistyped command"
expect_out "unknown command 'simulat'" "mistyped command"
expect_out "did you mean 'simulate'?" "mistyped command"
run "$E" design analyse "$SRC/examples/models/ema-generic.yaml"
expect_rc 2 "mistyped nested command"
expect_out "unknown command 'analyse' for 'emaphm design'" "mistyped nested command"
expect_out "did you mean 'analyze'?" "mistyped nested command"
run "$E" simulate "$LG" -o run.h5 --summary-jsn run.json
expect_rc 2 "mistyped option"
expect_out "unknown option '--summary-jsn'" "mistyped option"
expect_out "did you mean '--summary-json'?" "mistyped option"
[ ! -e run.h5 ] || { echo "FAIL: mistyped option: run.h5 written"; fails=$((fails + 1)); }

# --- --set: the argument is named, with a suggestion from the parameter table ----------------
run "$E" simulate "$LG" -o run.h5 --set test.motor.resistence=1.3
expect_rc 2 "--set unknown parameter"
expect_out "--set test.motor.resistence=1.3" "--set unknown parameter"
expect_out "did you mean 'test.motor.resistance'?" "--set unknown parameter"
run "$E" simulate "$LG" -o run.h5 --set duration=-5
expect_rc 2 "--set bad value"
expect_out "--set duration=-5" "--set bad value"
expect_no_out "landing-gear.yaml:1:1" "--set bad value"

# --- wrong kinds of file: say what was given and what was expected ---------------------------
run "$E" simulate "$SRC/examples/scenarios" -o run.h5
expect_rc 2 "directory as scenario"
expect_out "is a directory" "directory as scenario"
"$E" simulate "$LG" -o small.h5 --set duration=2 >/dev/null 2>&1
run "$E" simulate small.h5 -o run.h5
expect_rc 2 "HDF5 file as scenario"
expect_out "HDF5" "HDF5 file as scenario"
expect_out "expected a scenario (YAML)" "HDF5 file as scenario"
run "$E" diagnose run "$DC" "$LG" -o d.h5
expect_rc 2 "YAML file as data"
expect_out "YAML" "YAML file as data"
expect_out "expected a time-series file (HDF5 or CSV)" "YAML file as data"

# --- missing channels: all of them, under the config key that exists -------------------------
"$E" simulate "$LG" -o sensors.csv --set duration=2 --channels 'test.sensor.*' >/dev/null 2>&1
run "$E" diagnose run "$DC" sensors.csv -o d.h5
expect_rc 2 "missing channels"
expect_out "channel_map" "missing channels"
expect_no_out "'channels' section" "missing channels"
expect_out "bed.sensor.load_cell, test.drive.current_command" "missing channels (all listed)"

# --- a copied config: say where the calibration was looked for and why ----------------------
cp "$DC" copied.yaml
run "$E" diagnose run copied.yaml small.h5 -o d.h5
expect_rc 2 "copied config"
expect_out "looked for $work/landing-gear.calibration.json" "copied config"
expect_out "relative to the config file's directory" "copied config"

# --- diagnose run X -o X refuses, the input is untouched --------------------------------------
before=$(md5sum small.h5)
run "$E" diagnose run "$DC" small.h5 -o small.h5
expect_rc 2 "diagnose -o input"
expect_out "refusing to overwrite the input" "diagnose -o input"
[ "$(md5sum small.h5)" = "$before" ] || { echo "FAIL: diagnose -o input: input changed"; fails=$((fails + 1)); }

# --- calibrating on a faulty run is refused ---------------------------------------------------
"$E" simulate "$SRC/examples/diagnosis/scenarios/winding-short.yaml" -o ws.h5 --set duration=8 >/dev/null 2>&1
run "$E" diagnose calibrate "$DC" ws.h5 -o cal.json
expect_rc 2 "calibrate on a faulty run"
expect_out "not a healthy run" "calibrate on a faulty run"
expect_out "fault.test.motor.phase_a.turns_fraction.gain" "calibrate on a faulty run"
[ ! -e cal.json ] || { echo "FAIL: calibrate on a faulty run: cal.json written"; fails=$((fails + 1)); }

# --- an unwritable -o names the target and the OS reason --------------------------------------
run "$E" design analyze "$SRC/examples/models/ema-generic.yaml" -f json -o "$work/no-such-dir/d.json"
expect_rc 1 "unwritable -o"
expect_out "cannot write '$work/no-such-dir/d.json': No such file or directory" "unwritable -o"
expect_no_out ".d.json.tmp" "unwritable -o"

# --- Ctrl-C (SIGINT) and SIGTERM leave no hidden temporary file -------------------------------
for sig in INT TERM; do
  mkdir -p "sig-$sig"
  # A background job of a script starts with SIGINT ignored (and emaphm keeps an ignored
  # signal ignored, as nohup expects): give it the default disposition, as a terminal would.
  env --default-signal=INT,TERM "$E" simulate "$LG" -o "sig-$sig/long.h5" --set duration=3600 \
    >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 100); do  # wait until the temporary output exists (at most 10 s)
    ls -A "sig-$sig" | grep -q '^\.long\.h5\.tmp' && break
    sleep 0.1
  done
  ls -A "sig-$sig" | grep -q '^\.long\.h5\.tmp' || echo "note: SIG$sig: no temporary file seen before the signal"
  kill -s "$sig" "$pid"
  wait "$pid"
  status=$?
  left=$(ls -A "sig-$sig")
  if [ -n "$left" ]; then
    echo "FAIL: SIG$sig during simulate -o left: $left"
    fails=$((fails + 1))
  fi
  [ "$status" -gt 128 ] || { echo "FAIL: SIG$sig: exit status $status, expected death by signal"; fails=$((fails + 1)); }
done

# --- --help: one file for diagnose run, one --format wording, defaults shown, no internal names --
run "$E" diagnose run --help
expect_no_out "data TEXT:FILE ..." "diagnose run --help (takes exactly one file)"
fmt_diag=$(printf '%s\n' "$out" | grep -- '--format')
run "$E" simulate --help
fmt_sim=$(printf '%s\n' "$out" | grep -- '--format')
[ "$(echo "${fmt_sim#*TEXT}" | tr A-Z a-z)" = "$(echo "${fmt_diag#*TEXT}" | tr A-Z a-z)" ] || { echo "FAIL: --format help differs: '$fmt_sim' vs '$fmt_diag'"; fails=$((fails + 1)); }
run "$E" diagnose evaluate --help
expect_out "--runs INT:INT in [1 - 1000000]=1" "evaluate --runs default shown"
expect_out "--first-seed UINT=1" "evaluate --first-seed default shown"
run "$E" design graph --help
expect_out '{functional,propagation,both}=both' "design graph --view default shown"
run "$E" validate cranfield --help
expect_no_out "CycleFeatureNames" "validate --help names no internal function"

# --- diagnose evaluate: a human summary, not 180 lines of JSON --------------------------------
run "$E" diagnose evaluate "$DC" ws.h5 -o ev.json
expect_rc 0 "diagnose evaluate"
expect_out "winding_short" "diagnose evaluate summary"
expect_out "isolation:" "diagnose evaluate summary"
expect_out "wrote ev.json" "diagnose evaluate summary"
[ "$(printf '%s\n' "$out" | wc -l)" -le 15 ] || { echo "FAIL: diagnose evaluate printed $(printf '%s\n' "$out" | wc -l) lines"; fails=$((fails + 1)); }

# --- inspect and convert: look inside an output without extra tools ---------------------------
run "$E" inspect small.h5
expect_rc 0 "inspect"
expect_out "2001 samples" "inspect: sample count"
expect_out "1000 Hz" "inspect: rate"
expect_out "emaphm.version:" "inspect: metadata"
expect_out "scenario.name: landing-gear" "inspect: metadata"
ram=$(printf '%s\n' "$out" | grep ' test.sensor.ram_position ')
[ -n "$ram" ] && [ "$(echo "$ram" | awk '{print $2}')" = m ] || { echo "FAIL: inspect: ram position row '$ram'"; fails=$((fails + 1)); }
for key in emaphm.version scenario.name scenario.file; do  # docs/formats.md names the real keys
  grep -qF "\`$key\`" "$SRC/docs/formats.md" || { echo "FAIL: docs/formats.md lacks $key"; fails=$((fails + 1)); }
  expect_out "$key:" "inspect shows $key"
done
run "$E" convert small.h5 -o sensors2.csv --channels 'test.sensor.*'
expect_rc 0 "convert h5 -> csv"
run "$E" convert sensors2.csv -o back.h5
expect_rc 0 "convert csv -> h5"
run "$E" inspect back.h5
[ "$(printf '%s\n' "$out" | grep ' test.sensor.ram_position ')" = "$ram" ] || { echo "FAIL: convert round trip changed the ram position statistics"; fails=$((fails + 1)); }

# --- design graph renders SVG in-process -------------------------------------------------------
run "$E" design graph "$SRC/examples/models/ema-generic.yaml" -o model.svg
expect_rc 0 "design graph -o model.svg"
head -c 300 model.svg | grep -q '<svg' || { echo "FAIL: model.svg is not SVG"; fails=$((fails + 1)); }

# --- design analyze tables: ids in full, the two detection figures explained ------------------
run "$E" design analyze "$SRC/examples/models/ema-generic.yaml"
expect_rc 0 "design analyze"
expect_out " motor.temperature_sensor_fault " "criticality grid shows whole mode ids"
expect_out "ballscrew.ball_return_failure>ballscrew.jam " "reliability shows whole fault paths"
expect_out "DIAGNOSABILITY above counts every test" "trade detect vs diagnosability explained"

# --- simulate says what it wrote, with its size ------------------------------------------------
run "$E" simulate "$LG" -o sized.h5 --set duration=1
expect_out "kB) to sized.h5" "simulate prints the bytes written"

finish
