#!/usr/bin/env bash
# Regenerates reports/<design>/ for every design in designs/ and the labelled picture of the
# hardpoints in docs/ (all committed; `cargo test` checks they are current). Run from anywhere:
#   reports/regenerate.sh
# The renders are made with software Vulkan and the CPU adapter pinned (as CI has it), so they
# match across machines within the tests' image tolerance. A design whose target fails (exit 1) still gets its report.
set -euo pipefail
cd "$(dirname "$0")/.."
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}"
export WISHBONE_ADAPTER="${WISHBONE_ADAPTER:-cpu}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
cargo build --release --quiet
# A car file (docs/car.md, designs/*-car.yaml) gets the car report: the car, then each axle's corner
# report under front/ and rear/ (the same bytes as that corner's own folder here).
for design in designs/*.yaml; do
  stem="$(basename "$design" .yaml)"
  status=0
  target/release/wishbone report "$design" -o "reports/$stem" --quiet || status=$?
  if [ "$status" -gt 1 ]; then
    echo "reports/regenerate.sh: wishbone report $design failed (exit $status)" >&2
    exit "$status"
  fi
  echo "reports/$stem"
done
# The picture of docs/conventions.md (tests/it/docs.rs runs this very line to check it is current).
target/release/wishbone render designs/fsae-front.yaml --view iso --labels --size 1200x900 -o docs/hardpoints.png
echo docs/hardpoints.png
