#!/usr/bin/env bash
# Builds the libFuzzer targets (preset FUZZ_PRESET: "fuzz" by default, the fuzzers alone; CI uses
# "asan", whose clang-14 tree already holds them beside the sanitized test suite) and runs each
# for FUZZ_SECONDS (default 30) on a corpus made of its committed seeds plus the files in
# ../shared/data.
# A crash, leak, hang (-timeout), out-of-memory (-rss_limit_mb) or sanitizer report fails the
# script and leaves the reproducer in build/<preset>/. There is no exception (see ASAN_OPTIONS below).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${FUZZ_SECONDS:-30}"
# A fixed seed by default: the same commit fuzzes the same mutation sequence on every run, so a CI
# result can be reproduced (a slower machine runs a prefix of it). FUZZ_SEED=0 lets libFuzzer
# pick one; long exploratory runs should use other seeds.
seed="${FUZZ_SEED:-1}"
preset="${FUZZ_PRESET:-fuzz}"
build="build/$preset"
cmake --preset "$preset" >/dev/null
targets=$(cd tests/fuzz && ls fuzz_*.cpp 2>/dev/null | sed 's/\.cpp$//')
[ -n "$targets" ] || { echo "no fuzz targets"; exit 1; }
cmake --build --preset "$preset" --target $targets
shared="$(cd .. && pwd)/shared/data"
if [ ! -d "$shared" ] && [ "${CI:-}" = true ]; then
  echo "run-fuzzers: $shared is missing (required under CI for the seed corpus)"; exit 1
fi
export LSAN_OPTIONS="suppressions=$(pwd)/tests/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# No out-of-memory is excused. A hostile MAT-file header can make matio ask malloc for what it
# declares (tests/fuzz/corpus/matlab_read/regression-struct-field-dims-8gib.mat: 8 GiB for a struct
# field of 2^30 doubles, while it lists the variables, before our reader sees the dimensions).
# On a real machine such a malloc fails and matio refuses the file; here, C allocations above
# 256 MiB (an input is at most 64 KiB: no honest decode needs that) fail the same way (ASan:
# max_allocation_size_mb, allocator_may_return_null), so matio's refusal is tested instead of
# excused. C++ `new` above the limit still stops the target (ASan reports it), so a huge
# allocation of ours is still a failure, as is any timeout or other out-of-memory in any target.
# A smaller quarantine keeps freed memory from counting against -rss_limit_mb.
export ASAN_OPTIONS="allocator_may_return_null=1:max_allocation_size_mb=256:quarantine_size_mb=64${ASAN_OPTIONS:+:$ASAN_OPTIONS}"

# The targets run FUZZ_JOBS at a time (default: one per core); each one is single-threaded, so two
# on two cores give each its full time in half the wall time.
jobs="${FUZZ_JOBS:-$(nproc)}"
run_one() {  # target name: runs it, leaves its exit status in corpus/<name>.rc
  local t=$1 name=${1#fuzz_} rc
  set +e
  (cd "$build" && "./tests/fuzz/$t" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
      -malloc_limit_mb=512 -timeout=20 -seed="$seed" -print_final_stats=1 "corpus/$name" \
      > "corpus/$name.log" 2>&1)
  rc=$?
  set -e
  echo "$rc" > "$build/corpus/$name.rc"
}

for t in $targets; do
  name=${t#fuzz_}
  work="$build/corpus/$name"
  rm -rf "$work" "$work.rc" && mkdir -p "$work"
  [ -d "tests/fuzz/corpus/$name" ] && cp -r "tests/fuzz/corpus/$name/." "$work/"
  if [ -d "$shared" ]; then
    # Seeds from the shared recordings: the first 16 KiB of each file, in 4 KiB pieces so that
    # libFuzzer can mutate them (the replay tests in CTest feed the whole files).
    find "$shared" -type f | while read -r f; do
      head -c 16384 "$f" | split -b 4096 -a 2 -d - "$work/$(basename "$f")." 2>/dev/null || true
    done
  fi
done
echo "fuzzing $(wc -w <<<"$targets") targets for ${seconds}s each, $jobs at a time"
running=0
for t in $targets; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  run_one "$t" &
  running=$((running + 1))
done
wait || true

failures=0
for t in $targets; do
  name=${t#fuzz_}
  work="$build/corpus/$name"
  rc=$(cat "$work.rc" 2>/dev/null || echo "no exit status")
  echo "--- $t: ${seconds}s, exit $rc, corpus now $(ls "$work" | wc -l) files"
  tail -n 12 "$work.log"
  case $rc in
    0) ;;
    71)
      echo "FAILED: $t ran out of memory (exit 71); reproducer in $build/"
      failures=$((failures + 1)) ;;
    70)
      echo "FAILED: $t hit a timeout (exit 70); reproducer in $build/"
      failures=$((failures + 1)) ;;
    *)
      echo "FAILED: $t found a crash, leak or sanitizer error (exit $rc); reproducer in $build/"
      failures=$((failures + 1)) ;;
  esac
done
echo "fuzzing done: $failures failing target(s)"
[ "$failures" -eq 0 ]
