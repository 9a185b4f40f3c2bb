#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz", clang-14) and runs each for FUZZ_SECONDS
# (default 30) on a corpus made of its committed seeds plus the files in ../shared/data.
# A crash, leak, hang (-timeout), out-of-memory (-rss_limit_mb) or sanitizer report fails the
# script and leaves the reproducer in build/fuzz/ (one documented exception, matched by its
# signature: matio's untouched reservation in fuzz_matlab_read, known_matio_reservation below).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${FUZZ_SECONDS:-30}"
cmake --preset fuzz >/dev/null
targets=$(cd tests/fuzz && ls fuzz_*.cpp 2>/dev/null | sed 's/\.cpp$//')
[ -n "$targets" ] || { echo "no fuzz targets"; exit 1; }
cmake --build --preset fuzz --target $targets
shared="$(cd .. && pwd)/shared/data"
if [ ! -d "$shared" ] && [ "${CI:-}" = true ]; then
  echo "run-fuzzers: $shared is missing (required under CI for the seed corpus)"; exit 1
fi
export LSAN_OPTIONS="suppressions=$(pwd)/tests/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# The one known out-of-memory, inside matio (tests/matlab/test_hostile.cpp pins it on the committed
# reproducer tests/fuzz/corpus/matlab_read/regression-struct-field-dims-8gib.mat): a compressed v5
# struct field that declares 2^30 doubles makes matio reserve 8 GiB while it lists the variables,
# before our reader can look at the dimensions (the reader then refuses the variable unread). Under
# ASan the reservation's shadow can push resident memory over -rss_limit_mb. It is that case only
# when libFuzzer's report says out-of-memory and the largest live allocation it lists was made
# inside matio's variable listing (Mat_VarReadNextInfo); any other out-of-memory, any timeout,
# and any other target fail.
known_matio_reservation() {
  local log=$1
  grep -q 'ERROR: libFuzzer: out-of-memory' "$log" || return 1
  # The first allocation stack after the report: from its "byte(s)" line to the next blank line.
  sed -n '/ERROR: libFuzzer: out-of-memory/,$p' "$log" \
    | awk '/byte\(s\)/ && !seen {seen=1; on=1; next} on && /^[[:space:]]*$/ {exit} on {print}' \
    | grep -qE ' in (Mat_VarReadNextInfo|Mat_VarReadNextInfo5|ReadNextStructField)[ (]'
}

failures=0
for t in $targets; do
  name=${t#fuzz_}
  work="build/fuzz/corpus/$name"
  rm -rf "$work" && mkdir -p "$work"
  [ -d "tests/fuzz/corpus/$name" ] && cp -r "tests/fuzz/corpus/$name/." "$work/"
  if [ -d "$shared" ]; then
    # Seeds from the shared recordings: the first 16 KiB of each file, in 4 KiB pieces so that
    # libFuzzer can mutate them (the replay tests in CTest feed the whole files).
    find "$shared" -type f | while read -r f; do
      head -c 16384 "$f" | split -b 4096 -a 2 -d - "$work/$(basename "$f")." 2>/dev/null || true
    done
  fi
  echo "--- $t: ${seconds}s on $(ls "$work" | wc -l) seeds"
  # matio reserves what a hostile header declares (up to 8 GiB, never touched) before our reader
  # sees the dimensions: a single malloc above -rss_limit_mb would stop this target on its
  # first seed, so only resident memory is limited for it.
  extra=""
  [ "$name" = matlab_read ] && extra="-malloc_limit_mb=65536"
  set +e
  (cd build/fuzz && "./tests/fuzz/$t" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
      $extra -timeout=20 -print_final_stats=1 "corpus/$name" > "corpus/$name.log" 2>&1)
  rc=$?
  set -e
  tail -n 12 "build/fuzz/corpus/$name.log"
  case $rc in
    0) ;;
    71)
      if [ "$name" = matlab_read ] && known_matio_reservation "build/fuzz/corpus/$name.log"; then
        echo "WARNING: $t: matio's reservation for a hostile struct header (the committed"
        echo "  reproducer's signature: out-of-memory, largest live allocation made by matio while"
        echo "  listing variables); reproducer in build/fuzz/"
      else
        echo "FAILED: $t ran out of memory (exit 71); reproducer in build/fuzz/"
        failures=$((failures + 1))
      fi ;;
    70)
      echo "FAILED: $t hit a timeout (exit 70); reproducer in build/fuzz/"
      failures=$((failures + 1)) ;;
    *)
      echo "FAILED: $t found a crash, leak or sanitizer error (exit $rc); reproducer in build/fuzz/"
      failures=$((failures + 1)) ;;
  esac
done
echo "fuzzing done: $failures failing target(s)"
[ "$failures" -eq 0 ]
