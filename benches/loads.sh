#!/usr/bin/env bash
# Wall time of `wishbone loads` on the bundled cases as a whole process (issue 23: ≤ 10 ms), for
# the FSAE corner (a rocker, three cases) and the road corner (a direct damper, three cases), and of
# `wishbone --version` beside them (the process's start alone): the median and best of N runs
# (default 51), in µs, each run timed on its own (no `time` wrapper, whose fork and exec would be
# counted too), with the load average. Exits 1 when a median is over 10 ms.
# Run: benches/loads.sh   or   N=201 benches/loads.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
n="${N:-51}"
source benches/timing.sh
worst=0
run_us "wishbone --version (start-up alone)" target/release/wishbone --version
for d in fsae-front road-front; do
  run_us "wishbone loads designs/$d.yaml" target/release/wishbone loads "designs/$d.yaml"
  printf '  (%d rows; goal 10 ms)\n' $(( $(wc -l < "$out/stdout") - 1 ))
  [ "$median" -gt "$worst" ] && worst=$median
done
[ "$worst" -le 10000 ]
