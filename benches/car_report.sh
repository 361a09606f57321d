#!/usr/bin/env bash
# The car report against a corner report (issue 22: "the car report within 2× of a corner
# report"): `wishbone report designs/fsae-car.yaml` and `wishbone report designs/fsae-front.yaml`
# (the slower corner: six views, two animations) taken in turn, N times each (default 5), with
# software Vulkan pinned as CI has it. Prints both medians, their ratio and the load they ran under;
# exits 1 when the ratio is over 2. Run: benches/car_report.sh   or   N=10 benches/car_report.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}"
export WISHBONE_ADAPTER="${WISHBONE_ADAPTER:-cpu}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
cargo build --release --quiet
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
n="${N:-5}"
car=()
corner=()
load_before=$(cut -d' ' -f1 /proc/loadavg)
run() {
  local start status=0
  start=$(date +%s%N)
  target/release/wishbone report "$1" -o "$out/$2" --quiet 2>"$out/stderr" || status=$?
  [ "$status" -le 1 ] || { cat "$out/stderr" >&2; echo "benches/car_report.sh: wishbone report $1 failed (exit $status)" >&2; exit "$status"; }
  echo $(( ($(date +%s%N) - start) / 1000000 ))
}
for _ in $(seq "$n"); do
  corner+=("$(run designs/fsae-front.yaml corner)")
  car+=("$(run designs/fsae-car.yaml car)")
done
source benches/timing.sh
read -r c_median c_best <<< "$(median_best "${corner[@]}")"
read -r k_median k_best <<< "$(median_best "${car[@]}")"
ratio=$(awk -v a="$k_median" -v b="$c_median" 'BEGIN { printf "%.2f", a / b }')
printf 'wishbone report designs/fsae-front.yaml: median %d.%03d s, best %d.%03d s\n' $((c_median / 1000)) $((c_median % 1000)) $((c_best / 1000)) $((c_best % 1000))
printf 'wishbone report designs/fsae-car.yaml:   median %d.%03d s, best %d.%03d s\n' $((k_median / 1000)) $((k_median % 1000)) $((k_best / 1000)) $((k_best % 1000))
printf 'car / corner: %s× over %d runs each, taken in turn (%s cores, load %s before; budget 2×)\n' "$ratio" "$n" "$(nproc)" "$load_before"
awk -v r="$ratio" 'BEGIN { exit !(r <= 2.0) }'
