#!/usr/bin/env bash
# The day-long figures of issue 15 (docs/benchmarks.md), run by hand (not in CI: minutes, and
# 2.3 GB or 9.2 GB of session): simulates a day, then times each user-facing command on it and
# prints its wall time and peak RSS, beside the floor (reading the file once: cat). Expects a
# built release tree (cmake --workflow --preset release).
#   tests/bench/day.sh [BUILD_DIR] [--800] [--dir DIR] [--seconds S] [--gui]
#     default: 200 Hz $VNYMR ASCII; --800: 800 Hz binary (TimeStartup, AngularRate, Accel,
#     MagPres, async ASCII off); --gui: also the workstation (offscreen), shown and analysed.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build/release
rate800=0
dir=/tmp/imuwb-day
seconds=86400
gui=0
while [ $# -gt 0 ]; do
  case "$1" in
    --800) rate800=1 ;;
    --dir) dir="$2"; shift ;;
    --seconds) seconds="$2"; shift ;;
    --gui) gui=1 ;;
    -*) echo "unknown option $1" >&2; exit 2 ;;
    *) build="$1" ;;
  esac
  shift
done
imuwb="$build/app/imuwb"
[ -x "$imuwb" ] || { echo "$imuwb: not built (cmake --build $build)" >&2; exit 2; }
mkdir -p "$dir"
if [ "$rate800" = 1 ]; then
  file="$dir/day800-$seconds.imuwb"
  sim=(--type OFF --binary 1,1,01,0521)
else
  file="$dir/day200-$seconds.imuwb"
  sim=(--rate 200)
fi
measure() {  # label, command...: wall time and the child's peak RSS (getrusage)
  python3 - "$@" <<'PY'
import resource, subprocess, sys, time
label, cmd = sys.argv[1], sys.argv[2:]
t = time.monotonic()
r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
wall = time.monotonic() - t
if r.returncode != 0:
    sys.exit(f"{label}: exit {r.returncode}: {r.stderr.strip()[-2000:]}")
kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
print(f"{label}: {wall:.2f} s, peak RSS {kb / 1024:.0f} MiB")
PY
}
echo "machine: $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB, $(uname -r)"
if [ ! -f "$file" ]; then
  measure "simulate ${seconds} s" "$imuwb" simulate --duration "$seconds" "${sim[@]}" --out "$file"
fi
echo "file: $file, $(stat -L -c %s "$file") bytes"
measure "floor: cat" cat "$file"
# The column cache beside the file (docs/session-format.md): each command once decoding the
# file (no cache: removed first, then written), once reading what the first wrote.
cache="$file.imuwbcache"
rm -f "$cache"
measure "imuwb info (decoded, cache written)" "$imuwb" info "$file"
measure "imuwb info (from the cache)" "$imuwb" info "$file"
if [ "$(stat -L -c %s "$file")" -ge $(( ${IMUWB_COLUMN_CACHE_MIN_MB:-128} << 20 )) ]; then
  note=$("$imuwb" info "$file" | grep "^column cache: " || true)
  [ "$note" = "column cache: read from $cache" ] || { echo "the cache was not read: '$note'" >&2; exit 1; }
fi
rm -f "$cache"
measure "imuwb analyze (decoded, cache written)" "$imuwb" analyze "$file"
measure "imuwb analyze (from the cache)" "$imuwb" analyze "$file"
IMUWB_COLUMN_CACHE=off measure "imuwb analyze (no cache)" "$imuwb" analyze "$file"
if [ "$gui" = 1 ]; then
  # The workstation's own clock (--timings): the file shown, then analysed; it quits.
  rm -f "$cache"
  for run in "decoded, cache written beside the analysis" "from the cache"; do
    out=$(QT_QPA_PLATFORM=offscreen "$build/app/imu-workbench" --no-sim --timings "$file" 2>&1) ||
      { echo "$out" >&2; exit 1; }
    echo "$out" | grep -E "^(shown|analysed) after" | sed "s/^/imu-workbench ($run): /"
    echo "$out" | grep -q "^analysed after" || { echo "$out" >&2; exit 1; }
  done
fi
