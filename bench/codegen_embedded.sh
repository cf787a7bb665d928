#!/usr/bin/env bash
# Embedded figures of the generated on-board monitor (issue 16, BENCHMARKS.md): code size for
# 32-bit ARM Thumb-2 at -Os, RAM of the state struct, worst-case stack from -fstack-usage and
# -fcallgraph-info, instructions per sample from callgrind on the host.
# Usage: bench/codegen_embedded.sh BUILD_DIR SAMPLES.in
#   SAMPLES.in: replay input (EMAPHM_CODEGEN_DUMP=FILE build/bench/codegen_bench writes one).
# Needs arm-linux-gnueabihf-gcc, qemu-arm and valgrind (scripts/install-deps.sh).
set -euo pipefail
build=$1
input=$2
repo=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/apps/emaphm/emaphm" codegen monitor "$repo/examples/diagnosis/landing-gear.yaml" \
  -o "$tmp/gen" > /dev/null
arm=(arm-linux-gnueabihf-gcc -std=c99 -pedantic -Wall -Wextra -Werror -ffp-contract=off
     -mthumb -march=armv7-a -mfpu=vfpv3-d16 -mfloat-abi=hard -I"$tmp/gen")
(cd "$tmp" && "${arm[@]}" -Os -fstack-usage -fcallgraph-info=su -c gen/monitor.c -o monitor.o)
echo "== ARM Thumb-2 -Os object (text data bss)"
arm-linux-gnueabihf-size "$tmp/monitor.o" | tail -1
echo "== libm routines the monitor calls (glibc armhf, static link, bytes)"
"${arm[@]}" -Os -static -Wl,--gc-sections "$tmp/gen/monitor.c" \
  "$repo/libs/codegen/test/replay_main.c" -lm -o "$tmp/replay_arm"
arm-linux-gnueabihf-nm -S --size-sort "$tmp/replay_arm" |
  grep -E ' [tTwW] (__)?(exp|erfc|sqrt|sin|__ieee754_exp|__exp1|__ieee754_sqrt)(f64)?$' || true
echo "== sizeof(emaphm_monitor_state) on ARM and on the host"
cat > "$tmp/size.c" <<'C'
#include <stdio.h>
#include "monitor.h"
int main(void) { printf("%u\n", (unsigned)sizeof(emaphm_monitor_state)); return 0; }
C
"${arm[@]}" -static "$tmp/size.c" -o "$tmp/size_arm" && qemu-arm "$tmp/size_arm"
cc -std=c99 -I"$tmp/gen" "$tmp/size.c" -o "$tmp/size_host" && "$tmp/size_host"
echo "== stack (-fstack-usage, bytes per function)"
cat "$tmp"/monitor.su
echo "== worst-case stack of emaphm_monitor_step (call graph of -fcallgraph-info; libm excluded)"
python3 - "$tmp/monitor.ci" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
stack, edges = {}, {}
for m in re.finditer(r'node: \{ title: "([^"]+)" label: "([^"]*)"', text):
    s = re.search(r'(\d+) bytes', m.group(2))
    stack[m.group(1)] = int(s.group(1)) if s else 0
for m in re.finditer(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', text):
    edges.setdefault(m.group(1), []).append(m.group(2))
def worst(f, seen=()):
    return stack.get(f, 0) + max([worst(g, seen + (f,)) for g in edges.get(f, []) if g not in seen] or [0])
root = [t for t in stack if t.endswith("emaphm_monitor_step")][0]
print(f"{worst(root)} bytes ({' '.join(sorted(set(g for g in edges.get(root, []))))})")
PY
echo "== instructions per sample (callgrind, host -O2)"
cc -std=c99 -O2 -g -ffp-contract=off -I"$tmp/gen" "$tmp/gen/monitor.c" \
  "$repo/libs/codegen/test/replay_main.c" -lm -o "$tmp/replay_host"
valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$tmp/replay_host" "$input" \
  "$tmp/out.bin" 2> /dev/null
samples=$(( $(stat -c %s "$input") / 96 ))
callgrind_annotate --inclusive=yes "$tmp/cg.out" > "$tmp/cg.txt" 2> /dev/null
ir=$(awk '/emaphm_monitor_step/ {gsub(",", "", $1); print $1; exit}' "$tmp/cg.txt")
echo "$ir instructions in emaphm_monitor_step over $samples samples: $((ir / samples)) per sample"
