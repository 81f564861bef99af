#!/usr/bin/env bash
# aarch64 instruction counts per stage, under qemu-user, as the stand-in for the board until the
# suites are timed there. Builds the aarch64 pickline-bench and the counting plugin
# (tools/bench/qemu/insn_count.c), then for each benchmark runs it with exactly 1 and exactly 3
# iterations and reports (count(3) - count(1)) / 2: the instructions of one iteration, set-up and
# workload generation cancelling out. Counts do not depend on the machine's load.
# Usage: tools/bench/aarch64-counts.sh [REGEX]   (default: the per-stage suites, the vector
# kernels beside their *_scalar references)
set -euo pipefail
cd "$(dirname "$0")/../.."
filter="${1:-^(grid_build|dbscan|dbscan_scalar|dbscan_adaptive|pca_lines|thinning|thinning_scalar|registration|registration_scalar)/}"
tools/setup/install-deps.sh host aarch64 >/dev/null
[ -f build/aarch64/build.ninja ] || cmake --preset aarch64 >/dev/null
cmake --build build/aarch64 --target pickline-bench
mkdir -p build/bench
plugin=build/bench/insn_count.so
cc -shared -fPIC -O2 -Wall -Wextra -o "$plugin" tools/bench/qemu/insn_count.c
bench=build/aarch64/tools/bench/pickline-bench
scenes=build/bench/scenes-aarch64
count() {  # count NAME ITERATIONS
  qemu-aarch64 -L /usr/aarch64-linux-gnu -plugin "$plugin" -d plugin \
    "$bench" --scenes "$scenes" --iterations "$2" --benchmark_filter="^$1(/iterations:[0-9]+)?\$" 2>&1 >/dev/null |
    sed -n 's/^insns: //p' | tail -1
}
names=$(qemu-aarch64 -L /usr/aarch64-linux-gnu "$bench" --scenes "$scenes" --benchmark_list_tests \
          --benchmark_filter="$filter" 2>/dev/null)
out=build/bench/aarch64-counts.md
{
  echo "| benchmark | aarch64 instructions per iteration |"
  echo "| --- | ---: |"
  for n in $names; do
    one=$(count "$n" 1); three=$(count "$n" 3)
    echo "| $n | $(( (three - one) / 2 )) |"
  done
} | tee "$out"
