#!/usr/bin/env bash
# The paired run of issue 15, item 1 (docs/benchmarks.md), run by hand: the same job in
# allantools and in imuwb, alternated run by run on one file of 1e7 rate samples (printf's
# %.9e, 165 MB): load the text, OADEV at octave taus, the noise identified at each tau and its
# 68.3 % interval. Prints each run's wall time and peak RSS, then the ratio of the medians.
#   tests/bench/paired_allantools.sh ALLANTOOLS_DIR [BUILD_DIR] [--runs N] [--dir DIR]
# ALLANTOOLS_DIR: a checkout of https://github.com/aewallin/allantools (not packaged by
# Debian 12; nothing of it is in this repository). Its Python side needs Debian's
# python3-numpy and python3-scipy, run by /usr/bin/python3.
set -euo pipefail
cd "$(dirname "$0")/../.."
[ $# -ge 1 ] || { echo "usage: $0 ALLANTOOLS_DIR [BUILD_DIR] [--runs N] [--dir DIR]" >&2; exit 2; }
at_dir=$(realpath "$1")
shift
build=build/release
runs=3
dir=/tmp/imuwb-paired
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift ;;
    --dir) dir="$2"; shift ;;
    -*) echo "unknown option $1" >&2; exit 2 ;;
    *) build="$1" ;;
  esac
  shift
done
imuwb="$build/app/imuwb"
[ -x "$imuwb" ] || { echo "$imuwb: not built (cmake --build $build)" >&2; exit 2; }
[ -f "$at_dir/allantools/__init__.py" ] || { echo "$at_dir: no allantools package" >&2; exit 2; }
py=/usr/bin/python3
mkdir -p "$dir"
file="$dir/y1e7.txt"
if [ ! -f "$file" ]; then
  "$py" -c "
import numpy as np, sys
rng = np.random.default_rng(1)
np.savetxt(sys.argv[1], rng.standard_normal(10_000_000) * 1e-3, fmt='%.9e')" "$file"
fi
cat >"$dir/job.py" <<'PY'
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import allantools as at
rate = 100.0
y = np.loadtxt(sys.argv[2])
taus, devs, errs, ns = at.oadev(y, rate=rate, data_type="freq", taus="octave")
phase = at.frequency2phase(y, rate)
for tau, dev in zip(taus, devs):
    try:
        lo, hi = at.confidence_interval_noiseID(phase, dev, af=int(round(tau * rate)),
                                                dev_type="oadev", data_type="phase")
    except Exception:
        lo = hi = float("nan")
    print("%g %.6e %.6e %.6e" % (tau, dev, lo, hi))
PY
"$py" - "$runs" "$dir" "$at_dir" "$file" "$(realpath "$imuwb")" <<'PY'
import os, resource, statistics, subprocess, sys, time
# Every imuwb run decodes the text, as a first run does: the column cache (which a file of 165 MB
# gets) would make the later runs read the cache instead. That figure is printed at the end.
os.environ["IMUWB_COLUMN_CACHE"] = "off"
runs, out, at_dir, file, imuwb = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5]
jobs = {
    "allantools": ["/usr/bin/python3", out + "/job.py", at_dir, file],
    "imuwb": [imuwb, "allan", file, "--rate", "100", "--quantity", "gyro", "--unit", "rad/s"],
}
times = {k: [] for k in jobs}
peaks = {k: [] for k in jobs}
for r in range(runs):
    for name, cmd in jobs.items():  # alternated, run by run
        t0 = time.monotonic()
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        text, _ = p.communicate()
        status = p.returncode
        wall = time.monotonic() - t0
        if status != 0:
            sys.exit(f"{name}: exit {status}")
        with open(f"{out}/{name}.out", "wb") as f:
            f.write(text)
        times[name].append(wall)
        print(f"run {r + 1} {name:10s} {wall:7.2f} s", flush=True)
# Peak RSS: one more run of each alone, read from getrusage of a child that runs only it.
for name, cmd in jobs.items():
    peak = subprocess.run([sys.executable, "-c",
        "import resource,subprocess,sys;subprocess.run(sys.argv[1:],stdout=subprocess.DEVNULL,"
        "stderr=subprocess.DEVNULL,check=True);"
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"] + cmd,
        capture_output=True, text=True, check=True).stdout
    peaks[name] = int(peak) / 1024
for name in jobs:
    print(f"{name:10s} median {statistics.median(times[name]):6.2f} s "
          f"(runs {', '.join(f'{t:.2f}' for t in times[name])}), peak {peaks[name]:.0f} MiB")
ratio = statistics.median(times["imuwb"]) / statistics.median(times["allantools"])
print(f"imuwb / allantools: 1/{1 / ratio:.1f} of allantools' time")
# With the column cache: a first run writes it beside the file, the later ones read it.
del os.environ["IMUWB_COLUMN_CACHE"]
cache = file + ".imuwbcache"
if os.path.exists(cache):
    os.remove(cache)
for label, n in (("imuwb, writing the column cache", 1), ("imuwb, from the column cache", runs)):
    for _ in range(n):
        t0 = time.monotonic()
        subprocess.run(jobs["imuwb"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       check=True)
        print(f"{label}: {time.monotonic() - t0:.2f} s", flush=True)
os.remove(cache)
PY
