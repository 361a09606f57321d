#!/usr/bin/env bash
# Wall and CPU time of `wishbone loads` on the bundled cases as a whole process (issue 23: ≤ 10 ms),
# for the FSAE corner (a rocker, three cases) and the road corner (a direct damper, three cases):
# the median and best of N runs (default 21), with the median CPU time and the load average.
# Exits 1 when a median is over 10 ms. Run: benches/loads.sh   or   N=51 benches/loads.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
n="${N:-21}"
source benches/timing.sh
worst=0
for d in fsae-front road-front; do
  time_runs "$n" target/release/wishbone loads "designs/$d.yaml" -o "$out/loads.csv"
  printf 'wishbone loads designs/%s.yaml (%d rows): median %d ms wall, best %d ms, median CPU %d ms over %d runs; load %s (goal 10 ms)\n' \
    "$d" $(( $(wc -l < "$out/loads.csv") - 1 )) "$median_ms" "$best_ms" "$cpu_ms" "$n" "$(cut -d' ' -f1-3 /proc/loadavg)"
  [ "$median_ms" -gt "$worst" ] && worst=$median_ms
done
[ "$worst" -le 10 ]
