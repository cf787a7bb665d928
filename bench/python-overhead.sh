#!/usr/bin/env bash
# A 60 s full-fidelity simulation through Python (emaphm.simulate, every channel kept as numpy
# arrays) against the same through the library in C++ (bench/python_baseline_bench.cc), in
# process, alternated ROUNDS times; prints the minimum of each and the overhead.
# Usage: bash bench/python-overhead.sh [BUILD_DIR] [ROUNDS]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$repo/build}
rounds=${2:-5}
cd "$repo"
lib=() py=()
for ((i = 0; i < rounds; ++i)); do
  lib+=("$("$build/bench/python_baseline_bench" --benchmark_repetitions=3 \
    --benchmark_format=json 2> /dev/null | /usr/bin/python3 -c '
import json, sys
print(min(b["real_time"] for b in json.load(sys.stdin)["benchmarks"] if b["run_type"] == "iteration"))')")
  py+=("$(PYTHONPATH=$build/python /usr/bin/python3 -c '
import time, emaphm
best = float("inf")
for _ in range(3):
    t = time.perf_counter()
    r = emaphm.simulate("examples/scenarios/landing-gear.yaml", {"duration": 60})
    assert r.summary["termination"] == "finished" and len(r) == 60001
    best = min(best, time.perf_counter() - t)
print(best * 1e3)')")
done
/usr/bin/python3 - "${lib[*]}" "${py[*]}" <<'PY'
import sys
lib = [float(x) for x in sys.argv[1].split()]
py = [float(x) for x in sys.argv[2].split()]
print("library (C++), ms per 60 s run:", " ".join(f"{x:.1f}" for x in lib))
print("Python,        ms per 60 s run:", " ".join(f"{x:.1f}" for x in py))
print(f"minimum: library {min(lib):.1f} ms, Python {min(py):.1f} ms, "
      f"overhead {100 * (min(py) / min(lib) - 1):+.1f} %")
PY
