#!/usr/bin/env bash
# Wall time of `wishbone report designs/fsae-front.yaml -o DIR` in a release build, with software
# Vulkan pinned as CI has it: the median and best of N runs (default 5), in seconds. Exits 1 when
# the median is over the 3 s budget (issue 5). Run: benches/report.sh   or   N=10 benches/report.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
cargo build --release --quiet
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
n="${N:-5}"
times=()
for _ in $(seq "$n"); do
  start=$(date +%s%N)
  status=0
  target/release/wishbone report designs/fsae-front.yaml -o "$out/report" --quiet || status=$?
  end=$(date +%s%N)
  [ "$status" -le 1 ] || { echo "benches/report.sh: wishbone report failed (exit $status)" >&2; exit "$status"; }
  times+=($(( (end - start) / 1000000 )))
done
sorted=($(printf '%s\n' "${times[@]}" | sort -n))
median=${sorted[$(( (n - 1) / 2 ))]}
best=${sorted[0]}
printf 'wishbone report designs/fsae-front.yaml: median %d.%03d s, best %d.%03d s over %d runs (%s cores; budget 3 s)\n' \
  $((median / 1000)) $((median % 1000)) $((best / 1000)) $((best % 1000)) "$n" "$(nproc)"
[ "$median" -le 3000 ]
