#!/usr/bin/env bash
# Wall time of `wishbone report designs/fsae-front.yaml -o DIR` in a release build, with software
# Vulkan pinned as CI has it: the median and best of N runs (default 5), in seconds, the CPU time
# of the last run, the load it ran under and the folder's size. Exits 1 when the median is over the
# 0.6 s budget or the folder over 2 MB and 75 kB a load case (issues 13 and 23). Run: benches/report.sh   or   N=10 benches/report.sh
# With BEFORE=path/to/an/older/wishbone, each run of this build follows one of that binary, and the
# older one's median is printed too: this machine's speed drifts within minutes, and runs taken in
# turn see the same drift.
set -euo pipefail
cd "$(dirname "$0")/.."
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
cargo build --release --quiet
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
n="${N:-5}"
times=()
before=()
load_before=$(cut -d' ' -f1 /proc/loadavg)
for _ in $(seq "$n"); do
  if [ -n "${BEFORE:-}" ]; then
    start=$(date +%s%N)
    status=0
    "$BEFORE" report designs/fsae-front.yaml -o "$out/before" --quiet 2>"$out/stderr" || status=$?
    [ "$status" -le 1 ] || { cat "$out/stderr" >&2; echo "benches/report.sh: $BEFORE report failed (exit $status)" >&2; exit "$status"; }
    before+=($(( ($(date +%s%N) - start) / 1000000 )))
  fi
  start=$(date +%s%N)
  status=0
  TIMEFORMAT='%U %S'
  { time target/release/wishbone report designs/fsae-front.yaml -o "$out/report" --quiet 2>"$out/stderr" || status=$?; } 2>"$out/cpu"
  [ "$status" -le 1 ] || cat "$out/stderr" >&2
  end=$(date +%s%N)
  [ "$status" -le 1 ] || { echo "benches/report.sh: wishbone report failed (exit $status)" >&2; exit "$status"; }
  times+=($(( (end - start) / 1000000 )))
done
source benches/timing.sh
read -r median best <<< "$(median_best "${times[@]}")"
cpu=$(awk '{ printf "%.2f", $1 + $2 }' "$out/cpu")
bytes=$(find "$out/report" -type f -printf '%s\n' | awk '{ s += $1 } END { print s }')
page=$(stat -c %s "$out/report/index.html")
cases=$(find "$out/report/views" -name 'loads-*.png' | wc -l)
budget=$(( 2000000 + 75000 * cases ))
printf 'wishbone report designs/fsae-front.yaml: median %d.%03d s, best %d.%03d s over %d runs, %s s CPU (%s cores, load %s; budget 0.6 s)\n' \
  $((median / 1000)) $((median % 1000)) $((best / 1000)) $((best % 1000)) "$n" "$cpu" "$(nproc)" "$load_before"
printf 'report folder: %d bytes (index.html %d bytes; budget %d bytes: 2 MB and 75 kB for each of %d load cases)\n' "$bytes" "$page" "$budget" "$cases"
if [ -n "${BEFORE:-}" ]; then
  read -r b_median b_best <<< "$(median_best "${before[@]}")"
  printf 'interleaved with %s: its median %d.%03d s, best %d.%03d s\n' "$BEFORE" \
    $((b_median / 1000)) $((b_median % 1000)) $((b_best / 1000)) $((b_best % 1000))
fi
[ "$median" -le 600 ] && [ "$bytes" -le "$budget" ]
