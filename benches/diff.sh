#!/usr/bin/env bash
# Image regression speed (issue 26), whole processes, one table, every tool on the same pictures in
# the same run: one 1600 × 1200 pair (a render and the same render with 1 % of its area painted
# over) by `wishbone diff --metric pixel`, by `wishbone diff` (FLIP), by odiff (npm odiff-bin) and
# by pixelmatch (npm pixelmatch's CLI); and a folder of 100 pictures (the bundled reports' first
# 100 PNGs, by path, four of them painted over the same way) by `wishbone diff DIR DIR -o OUT`.
# Median and best wall time of N runs (default 5) and the median CPU time (user + sys, which a
# loaded machine inflates less). Goals: the pixel metric ahead of odiff on the pair, FLIP
# on the pair ≤ 0.2 s, the folder ≤ 2 s; exits 1 when one is missed.
# Installs its npm tools (and pixelmatch's pngjs, which paints) itself. Run: benches/diff.sh   or   N=11 benches/diff.sh
#   or   WISHBONE=target/release/wishbone benches/diff.sh (no build: a binary built already)
set -euo pipefail
cd "$(dirname "$0")/.."
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}" WISHBONE_ADAPTER="${WISHBONE_ADAPTER:-cpu}" XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
# odiff and pixelmatch, pinned, in a folder of their own (not in .ci/node: odiff-bin's per-platform
# optional packages keep `npm ci` from accepting a lock file written on one platform).
node_dir="${DIFF_BENCH_NODE:-target/diff-bench-node}"
node_bin="$node_dir/node_modules/.bin"
if [ ! -x "$node_bin/odiff" ] || [ ! -x "$node_bin/pixelmatch" ]; then
  mkdir -p "$node_dir"
  npm install --prefix "$node_dir" --no-save --no-audit --no-fund --silent odiff-bin@4.5.0 pixelmatch@8.0.0 ||
    { echo "benches/diff.sh: cannot install odiff-bin 4.5.0 and pixelmatch 8.0.0 with npm" >&2; exit 2; }
fi
for t in odiff pixelmatch; do
  [ -x "$node_bin/$t" ] || { echo "benches/diff.sh: $node_bin/$t is missing" >&2; exit 2; }
done
# WISHBONE=path/to/wishbone times that binary instead of building this tree's release one.
wb="${WISHBONE:-target/release/wishbone}"
[ -n "${WISHBONE:-}" ] || cargo build --release --quiet
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
n="${N:-5}"
source benches/timing.sh

# paint IN OUT: OUT is IN with a block of 1 % of its area (a square) painted magenta, by pngjs.
paint() {
  NODE_PATH="$node_dir/node_modules" node -e '
    const fs = require("fs"), { PNG } = require("pngjs");
    const png = PNG.sync.read(fs.readFileSync(process.argv[1]));
    const side = Math.round(Math.sqrt(0.01 * png.width * png.height));
    const x0 = Math.floor(png.width / 3), y0 = Math.floor(png.height / 3);
    for (let y = y0; y < Math.min(y0 + side, png.height); y++)
      for (let x = x0; x < Math.min(x0 + side, png.width); x++) {
        const i = 4 * (y * png.width + x);
        png.data[i] = 255; png.data[i + 1] = 0; png.data[i + 2] = 200; png.data[i + 3] = 255;
      }
    fs.writeFileSync(process.argv[2], PNG.sync.write(png));' "$1" "$2"
}

"$wb" render designs/fsae-front.yaml -o "$out/a.png"
paint "$out/a.png" "$out/b.png"

# 100 pictures: the reports' first 100 PNGs by path; four painted over in the actual folder.
mkdir -p "$out/expected" "$out/actual"
find reports -name '*.png' | LC_ALL=C sort | head -100 | while read -r f; do
  mkdir -p "$out/expected/$(dirname "$f")" "$out/actual/$(dirname "$f")"
  cp "$f" "$out/expected/$f"
  cp "$f" "$out/actual/$f"
done
pictures=$(find "$out/expected" -name '*.png' | wc -l)
find "$out/expected" -name '*.png' | LC_ALL=C sort | awk 'NR % 25 == 3' | while read -r f; do
  paint "$f" "$out/actual/${f#"$out/expected/"}"
done

# timed NAME ALLOWED_STATUSES CMD...: median and best wall ms of N runs into rows.
rows=()
timed() {
  local name=$1 allowed=$2 walls=() cpus=() start end status
  shift 2
  for _ in $(seq "$n"); do
    rm -rf "$out/o"
    status=0
    start=$(date +%s%N)
    /usr/bin/env time -f '%U %S' -o "$out/time" "$@" >"$out/stdout" 2>"$out/stderr" || status=$?
    end=$(date +%s%N)
    cpus+=($(cpu_ms_of "$out/time"))
    case " $allowed " in
      *" $status "*) ;;
      *) cat "$out/stdout" "$out/stderr" >&2; echo "benches/diff.sh: $name exited $status" >&2; exit 2 ;;
    esac
    walls+=($(( (end - start) / 1000000 )))
  done
  read -r median_ms best_ms <<< "$(median_best "${walls[@]}")"
  read -r cpu_ms _ <<< "$(median_best "${cpus[@]}")"
  rows+=("$(printf '| %s | %d.%03d | %d.%03d | %d.%02d |' "$name" $((median_ms / 1000)) $((median_ms % 1000)) \
    $((best_ms / 1000)) $((best_ms % 1000)) $((cpu_ms / 1000)) $((cpu_ms % 1000 / 10)))")
}

load=$(cut -d' ' -f1 /proc/loadavg)
timed "pair: wishbone diff --metric pixel" "1" "$wb" diff "$out/a.png" "$out/b.png" --metric pixel --diff-out "$out/o.png"
pixel_ms=$median_ms
timed "pair: wishbone diff (FLIP)" "1" "$wb" diff "$out/a.png" "$out/b.png" --diff-out "$out/o.png"
flip_ms=$median_ms
timed "pair: odiff" "22" "$node_bin/odiff" "$out/a.png" "$out/b.png" "$out/o.png"
odiff_ms=$median_ms
timed "pair: pixelmatch" "66" "$node_bin/pixelmatch" "$out/a.png" "$out/b.png" "$out/o.png"
timed "folder of $pictures: wishbone diff DIR DIR -o OUT (FLIP)" "1" "$wb" diff "$out/expected" "$out/actual" -o "$out/o"
folder_ms=$median_ms
timed "folder of $pictures: wishbone diff --metric pixel" "1" "$wb" diff "$out/expected" "$out/actual" --metric pixel -o "$out/o"

printf 'benches/diff.sh: %d runs each, %s cores, load %s at the start; pair %s (1 %% painted), folder %s\n\n' \
  "$n" "$(nproc)" "$load" "$(file -b "$out/a.png" | cut -d, -f2 | tr -d ' ')" "$(grep -o '[0-9]* of [0-9]* pictures fail[^;]*' "$out/stdout" || true)"
echo "| What | median s | best s | CPU s (median, user + sys) |"
echo "|---|---|---|---|"
printf '%s\n' "${rows[@]}"
echo
status=0
[ "$pixel_ms" -lt "$odiff_ms" ] || { echo "goal missed: the pixel metric ($pixel_ms ms) is not ahead of odiff ($odiff_ms ms)"; status=1; }
[ "$flip_ms" -le 200 ] || { echo "goal missed: FLIP on the pair took $flip_ms ms (goal 200 ms)"; status=1; }
[ "$folder_ms" -le 2000 ] || { echo "goal missed: the folder took $folder_ms ms (goal 2000 ms)"; status=1; }
exit "$status"
