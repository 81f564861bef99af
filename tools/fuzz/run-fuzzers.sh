#!/usr/bin/env bash
# Builds the `fuzz` preset and runs every fuzz target of tests/fuzz for a bounded time, each from
# its committed seed corpus. New interesting inputs go to build/fuzz/fuzz-work/<name>/ (kept
# between runs, never committed); a crash, timeout or out-of-memory input is copied into
# tests/fuzz/corpus/<name>/ as a regression input (the corpus replay tests then run it in every
# build) and the script fails.
#   tools/fuzz/run-fuzzers.sh [--seconds N | --total N] [--jobs N] [--no-build] [name...]
#     --seconds N   each target runs N seconds (default 60)
#     --total N     N seconds in all, shared evenly (at least 3 per target): the CI stage
#     --jobs N      build parallelism (default: nproc)
#     name...       only these targets (default: all built, build/fuzz/fuzz-targets.txt)
# Exit status: 0 no finding, 1 a finding (or a build failure), 77 libFuzzer is not installed
# (the runtime of Debian's clang: libclang-rt-14-dev), so nothing was run.
# Longer runs for the issue's figures: tools/fuzz/run-fuzzers.sh --seconds 600
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds=60 total=0 jobs=$(nproc) build=1
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    --total) total=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    -*) echo "run-fuzzers: unknown option $1" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done

if ! compgen -G "/usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a" >/dev/null; then
  echo "run-fuzzers: SKIPPED: libFuzzer (clang's libclang_rt.fuzzer, Debian package libclang-rt-14-dev) is not installed" >&2
  exit 77
fi

if [ $build = 1 ]; then
  echo "== fuzz: configure and build (preset fuzz)"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$jobs"
fi
list=build/fuzz/fuzz-targets.txt
[ -f "$list" ] || { echo "run-fuzzers: $list missing: build the fuzz preset first" >&2; exit 1; }
[ ${#names[@]} -eq 0 ] && mapfile -t names < <(grep -v '^$' "$list")
[ ${#names[@]} -gt 0 ] || { echo "run-fuzzers: no fuzz target" >&2; exit 1; }
if [ "$total" -gt 0 ]; then
  seconds=$(( total / ${#names[@]} ))
  [ "$seconds" -lt 3 ] && seconds=3
fi

# A sanitizer report aborts, so that libFuzzer writes the input that caused it.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-abort_on_error=1:halt_on_error=1:print_stacktrace=1}
findings=0
summary=()
for name in "${names[@]}"; do
  exe=build/fuzz/tests/fuzz/pickline-fuzz-$name
  seeds=tests/fuzz/corpus/$name
  work=build/fuzz/fuzz-work/$name
  crashes=build/fuzz/fuzz-crashes/$name
  [ -x "$exe" ] || { echo "run-fuzzers: $exe not built" >&2; findings=$((findings + 1)); continue; }
  mkdir -p "$work" "$crashes"
  log=build/fuzz/fuzz-$name.log
  echo "== fuzz: $name, ${seconds} s"
  # New units go to the first folder (the work folder); the seeds are only read.
  # -timeout: one input running 10 s is a finding; -rss_limit_mb bounds the arena sizes tried.
  rc=0
  "$exe" "$work" "$seeds" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$crashes/" >"$log" 2>&1 || rc=$?
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -1)
  rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -1)
  ft=$(grep -oE ' ft: [0-9]+' "$log" | tail -1 | tr -dc '0-9')
  corp=$(grep -oE ' corp: [0-9]+' "$log" | tail -1 | tr -dc '0-9')
  result=ok
  shopt -s nullglob
  found=("$crashes"/crash-* "$crashes"/timeout-* "$crashes"/oom-* "$crashes"/leak-*)
  shopt -u nullglob
  if [ $rc -ne 0 ] || [ ${#found[@]} -gt 0 ]; then
    result="FINDING (exit $rc; log $log)"
    findings=$((findings + 1))
    for f in "${found[@]}"; do
      cp "$f" "$seeds/regression-$(basename "$f")"
      echo "run-fuzzers: $name: kept $seeds/regression-$(basename "$f")" >&2
      mkdir -p "$crashes/kept"
      mv "$f" "$crashes/kept/"  # out of the way of the next run's findings
    done
    grep -E "ERROR|runtime error|check failed|SUMMARY|protocol_decoder:" "$log" | head -5 >&2 || true
  fi
  summary+=("$(printf '%-20s %5s s  %10s execs  %7s exec/s  ft %6s  corpus %5s  %s' \
    "$name" "$seconds" "${execs:-?}" "${rate:-?}" "${ft:-?}" "${corp:-?}" "$result")")
done

echo
echo "fuzz summary ($(uname -m), $(nproc) cores):"
printf '  %s\n' "${summary[@]}"
if [ $findings -gt 0 ]; then
  echo "run-fuzzers: $findings finding(s); regression inputs were added under tests/fuzz/corpus/" >&2
  exit 1
fi
