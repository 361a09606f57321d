#!/usr/bin/env bash
# The 1000 × 1000 surface of issue 13 as a whole process, to a file, in CSV and in Parquet:
#   wishbone surface designs/fsae-front.yaml --lambda L0:L1:1000 --rack -30:30:1000 [--format parquet] -o FILE
# (λ spans ±0.15 rad about the design, as the criterion benchmark's grid), the median and best
# wall time of N runs each (default 5), the median CPU time (user + sys), the file's size
# and the machine's load average, which matters on a shared machine.
# Run: bash benches/surface.sh   or   N=10 bash benches/surface.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
n="${N:-5}"
# The design λ (degrees): the surface's λ at rack 0, travel 0.
l0=$(target/release/wishbone sweep designs/fsae-front.yaml --travel 0 | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "lambda_deg") c = i } NR == 2 { print $c }')
lambda=$(awk -v l="$l0" 'BEGIN { d = 0.15 * 180 / 3.141592653589793; printf "%.12g:%.12g:1000", l - d, l + d }')
source benches/timing.sh
for format in csv parquet; do
  time_runs "$n" target/release/wishbone surface designs/fsae-front.yaml \
    --lambda "$lambda" --rack -30:30:1000 --format "$format" -o "$out/surface.$format"
  printf '1000 x 1000 surface to %-7s %11d bytes (%6.1f MB): median %d.%03d s wall, best %d.%03d s, median CPU %d.%03d s over %d runs; %s cores, load %s\n' \
    "$format:" "$(stat -c %s "$out/surface.$format")" "$(echo "$(stat -c %s "$out/surface.$format") / 1000000" | bc -l)" \
    $((median_ms / 1000)) $((median_ms % 1000)) $((best_ms / 1000)) $((best_ms % 1000)) $((cpu_ms / 1000)) $((cpu_ms % 1000)) "$n" "$(nproc)" \
    "$(cut -d' ' -f1-3 /proc/loadavg)"
done
