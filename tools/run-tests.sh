#!/usr/bin/env bash
# The test command (README, .ci/run): installs what it needs, then builds and runs every suite in
# three builds — x86_64 Release, x86_64 with AddressSanitizer + UndefinedBehaviorSanitizer, and
# aarch64 cross-compiled with the tests under qemu-aarch64 — and a short fuzz stage. Every build
# replays the fuzz corpora (tests/fuzz) as tests. The fuzz stage runs every libFuzzer target for
# about a minute in all (tools/fuzz/run-fuzzers.sh --total 60; a crash fails the run; skipped with
# a message where libFuzzer is not installed); its build is the `fuzz` build preset, which builds
# only the fuzzer executables (target pickline-fuzzers) and the libraries they link, instrumented
# (-O1 -g1). Every build compiles the test sources at -O1 in unity batches (tests/CMakeLists.txt)
# and the sanitize build the code under test at -O2 -g1, which keeps the four stages inside CI's
# budget on two cores (README "The two commands" has the measured times).
#   tools/run-tests.sh [host] [sanitize] [aarch64] [fuzz]     (default: all four)
set -euo pipefail
cd "$(dirname "$0")/.."

builds=("$@")
[ ${#builds[@]} -eq 0 ] && builds=(host sanitize aarch64 fuzz)

need_arm=0
for b in "${builds[@]}"; do
  case "$b" in
    host|sanitize|fuzz) ;;
    aarch64) need_arm=1 ;;
    *) echo "run-tests: unknown build '$b' (host, sanitize, aarch64, fuzz)" >&2; exit 2 ;;
  esac
done
if [ $need_arm = 1 ]; then tools/setup/install-deps.sh host aarch64; else tools/setup/install-deps.sh host; fi

jobs=$(nproc)
passed=0 failed=0
declare -A seconds
for b in "${builds[@]}"; do
  if [ "$b" = fuzz ]; then
    start=$(date +%s)
    echo "== fuzz: every fuzz target, 60 s in all"
    rc=0
    tools/fuzz/run-fuzzers.sh --total 60 --jobs "$jobs" || rc=$?
    if [ $rc -eq 77 ]; then
      echo "run-tests: fuzz stage SKIPPED: libFuzzer (libclang-rt-14-dev) is not installed"
    elif [ $rc -ne 0 ]; then
      echo "run-tests: fuzz stage FAILED (a finding, or the fuzz build failed)" >&2; failed=$((failed + 1))
    else
      passed=$((passed + 1))
    fi
    seconds[$b]=$(( $(date +%s) - start ))
    continue
  fi
  case "$b" in
    host) preset=host-release ;;
    sanitize) preset=sanitize ;;
    aarch64) preset=aarch64 ;;
  esac
  start=$(date +%s)
  echo "== $b: configure and build ($preset)"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  if [ "$b" = aarch64 ]; then
    file build/aarch64/firmware/app/pickline 2>/dev/null | grep -q "ARM aarch64" \
      || { echo "run-tests: build/aarch64/firmware/app/pickline is not an aarch64 executable" >&2; exit 1; }
  fi
  echo "== $b: tests"
  log=build/$preset/ctest.log
  if ctest --preset "$preset" -j "$jobs" 2>&1 | tee "$log"; then :; fi
  line=$(grep -E "tests passed, [0-9]+ tests failed out of [0-9]+" "$log" | tail -1 || true)
  total=$(sed -E 's/.* out of ([0-9]+).*/\1/' <<<"$line")
  bad=$(sed -E 's/.*passed, ([0-9]+) tests failed.*/\1/' <<<"$line")
  if [ -z "$line" ]; then
    echo "run-tests: $b ran no test" >&2; failed=$((failed + 1))
  else
    passed=$((passed + total - bad)); failed=$((failed + bad))
  fi
  seconds[$b]=$(( $(date +%s) - start ))
done

echo
for b in "${builds[@]}"; do echo "$b: ${seconds[$b]} s"; done
echo "total: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
