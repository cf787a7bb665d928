# Helpers of the new-user tests: run a command, keep its output and exit code, check both.
fails=0
run() {  # run CMD...: stdout+stderr to $out, exit code to $rc
  out=$("$@" 2>&1)
  rc=$?
}
expect_rc() {  # expect_rc WANT WHAT
  if [ "$rc" != "$1" ]; then
    echo "FAIL: $2: exit code $rc, expected $1"
    echo "$out" | head -20 | sed 's/^/    /'
    fails=$((fails + 1))
  fi
}
expect_out() {  # expect_out TEXT WHAT  (fixed string, in the last command's output)
  if ! printf '%s\n' "$out" | grep -qF -- "$1"; then
    echo "FAIL: $2: output lacks '$1'"
    echo "$out" | head -20 | sed 's/^/    /'
    fails=$((fails + 1))
  fi
}
expect_no_out() {  # expect_no_out TEXT WHAT
  if printf '%s\n' "$out" | grep -qF -- "$1"; then
    echo "FAIL: $2: output has '$1'"
    echo "$out" | head -20 | sed 's/^/    /'
    fails=$((fails + 1))
  fi
}
finish() {
  if [ "$fails" -gt 0 ]; then
    echo "$fails check(s) failed"
    exit 1
  fi
  echo "all checks passed"
}
