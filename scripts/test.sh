#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to the whole test suite: installs the packages,
# builds everything and runs ctest.
#   bash scripts/test.sh           Release build in build/ (warnings are errors)
#   bash scripts/test.sh --asan    AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
preset=dev
dir=build
if [[ "${1:-}" == "--asan" ]]; then
  preset=asan
  dir=build-asan
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
fi
bash scripts/install-deps.sh
# A full build compiles each library's sources in unity batches (EMAPHM_UNITY_BUILD); the
# sanitizer pass also compiles the test executables against one precompiled header
# (EMAPHM_TEST_PCH): docs/architecture.md "Build time". Developers' incremental builds keep
# both off.
pch=OFF
[[ "$preset" == asan ]] && pch=ON
cmake --preset "$preset" -B "$dir" -DEMAPHM_UNITY_BUILD=ON -DEMAPHM_TEST_PCH=$pch >/dev/null
cmake --build "$dir" -j"$(nproc)"
ctest --test-dir "$dir" -j"$(nproc)" --output-on-failure --timeout 900
