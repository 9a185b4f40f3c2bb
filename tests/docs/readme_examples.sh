#!/usr/bin/env bash
# The README's shell examples, run as written against the built imuwb and its simulator, so that
# an example that rots fails in CTest.
#
#   tests/docs/readme_examples.sh README.md BIN_DIR
#
# Every ```sh block whose commands all start with `imuwb` is an example and runs here, block by
# block, in a scratch folder, with the build's imuwb first on PATH. Two changes keep it short and
# parallel-safe, nothing else: `--duration N` runs at most 3 s, and /tmp/vn100 becomes a path in
# the scratch folder. A line that ends in `&` starts in the background; as a person typing the
# next line would, the script waits until the simulator says "ready" before going on. The other
# ```sh blocks are the setup and build commands, which CI itself runs (.ci/run).
set -euo pipefail
readme=$1
bin=$(cd "$2" && pwd)
[ -x "$bin/imuwb" ] || { echo "no imuwb in $bin"; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/imuwb-readme.XXXXXX")
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
export PATH="$bin:$PATH"

# Blocks, one file each: $work/block.N
awk -v dir="$work" '/^```sh/{n++; inb=1; f=dir "/block." n; printf "" > f; next}
                    /^```/{inb=0; next} inb{print >> f}' "$readme"
examples=0
lines=0
for f in $(ls "$work"/block.* | sort -t. -k2 -n); do
  body=$(grep -vE '^[[:space:]]*(#|$)' "$f" || true)
  [ -n "$body" ] || continue
  if grep -qvE '^imuwb ' <<<"$body"; then continue; fi  # setup / build commands
  examples=$((examples + 1))
  echo "== example block $(basename "$f") =="
  while IFS= read -r line; do
    cmd=${line%%#*}                      # drop a trailing comment
    cmd=$(sed -E 's/[[:space:]]+$//' <<<"$cmd")
    [ -n "$cmd" ] || continue
    cmd=$(sed -E "s#/tmp/vn100#$work/vn100#g" <<<"$cmd")
    cmd=$(awk '{for (i = 1; i < NF; i++) if ($i == "--duration" && $(i+1) + 0 > 3) $(i+1) = 3; print}' <<<"$cmd")
    lines=$((lines + 1))
    echo "\$ $cmd"
    if [[ $cmd == *'&' ]]; then
      out="$work/bg.$lines.out"
      # exec: the background PID is the command itself, so that cleanup stops it.
      (cd "$work" && eval "exec ${cmd%&} >\"\$out\" 2>&1") &
      pids+=($!)
      for _ in $(seq 100); do grep -q '^ready' "$out" 2>/dev/null && break; sleep 0.1; done
      cat "$out"
      grep -q '^ready' "$out" || { echo "FAILED: the background command did not say ready"; exit 1; }
    else
      (cd "$work" && eval "$cmd") || { echo "FAILED (exit $?): $cmd"; exit 1; }
    fi
  done <"$f"
done
echo "README examples: $examples block(s), $lines command(s), all ran"
[ "$examples" -gt 0 ] || { echo "FAILED: no example block found in $readme"; exit 1; }
