#!/usr/bin/env bash
# Wall time of `wishbone car` on the bundled car as a whole process (issue 22: ≤ 20 ms), and of
# `wishbone --version` beside it (the process's start alone): the median and best of N runs
# (default 51), in µs, each run timed on its own, with the load average. Exits 1 when the median
# is over 20 ms.
# Run: benches/car.sh   or   N=201 benches/car.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
n="${N:-51}"
source benches/timing.sh
run_us "wishbone --version (start-up alone)" target/release/wishbone --version
run_us "wishbone car designs/fsae-car.yaml" target/release/wishbone car designs/fsae-car.yaml
printf '  (%d rows; goal 20 ms)\n' $(( $(wc -l < "$out/stdout") - 1 ))
[ "$median" -le 20000 ]
