#!/usr/bin/env bash
# Wall and CPU time of the 110 011-pose sweep of issue 13 as a whole process, to a file:
#   wishbone sweep designs/fsae-front.yaml --travel -30:30:10001 --rack -20:20:11 -o FILE
# the median and best of N runs (default 5), with the median CPU time (user + sys) and
# the machine's load average, which matters on a shared machine. Exits 1 when the median wall time
# is over the 0.3 s goal. Run: benches/sweep.sh   or   N=10 benches/sweep.sh
# INSTR=1 also counts the instructions of an 11 011-pose sweep (--travel -30:30:1001, same racks)
# under valgrind's callgrind: a figure the machine's load does not move, for comparing changes.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
n="${N:-5}"
source benches/timing.sh
time_runs "$n" target/release/wishbone sweep designs/fsae-front.yaml --travel -30:30:10001 --rack -20:20:11 -o "$out/sweep.csv"
rows=$(( $(wc -l < "$out/sweep.csv") - 1 ))
printf '110011-pose sweep (%d rows, %d bytes of CSV): median %d.%03d s wall, best %d.%03d s, median CPU %d.%03d s (%.2f µs a pose) over %d runs; %s cores, load %s (goal 0.3 s)\n' \
  "$rows" "$(stat -c %s "$out/sweep.csv")" $((median_ms / 1000)) $((median_ms % 1000)) $((best_ms / 1000)) $((best_ms % 1000)) \
  $((cpu_ms / 1000)) $((cpu_ms % 1000)) "$(echo "$cpu_ms * 1000 / $rows" | bc -l)" "$n" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)"
if [ -n "${INSTR:-}" ]; then
  instr=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/wishbone sweep designs/fsae-front.yaml \
    --travel -30:30:1001 --rack -20:20:11 -o "$out/small.csv" 2>&1 | awk '/refs:/ {gsub(",", "", $4); print $4}')
  printf '11011-pose sweep under callgrind: %s instructions (%d a pose, start-up and slice set-up included)\n' \
    "$instr" $((instr / 11011))
fi
[ "$median_ms" -le 300 ]
