# Sourced by the whole-process bench scripts (sweep.sh, surface.sh, report.sh): `time_runs N CMD...` runs
# CMD N times and sets `median_ms` and `best_ms` (wall clock) and `cpu_ms` (the median of the
# runs' user + sys time). Needs `$out`, a scratch folder. The file CMD names after `-o` is removed
# before each run, outside the timing, so that every run writes a new file: replacing a large one
# would add the kernel's cost of freeing the old one (some 50 ms for the sweep's 99 MB here),
# which is not wishbone's work.
time_runs() {
  local n=$1 start end sorted prev="" target=""
  shift
  for a in "$@"; do
    [ "$prev" = "-o" ] && target=$a
    prev=$a
  done
  local walls=() cpus=()
  for _ in $(seq "$n"); do
    [ -n "$target" ] && rm -f "$target"
    start=$(date +%s%N)
    /usr/bin/env time -f '%U %S' -o "$out/time" "$@"
    end=$(date +%s%N)
    walls+=($(( (end - start) / 1000000 )))
    cpus+=($(awk '{printf "%d", ($1 + $2) * 1000}' "$out/time"))
  done
  read -r median_ms best_ms <<< "$(median_best "${walls[@]}")"
  read -r cpu_ms _ <<< "$(median_best "${cpus[@]}")"
}

# `median_best V...` prints the median (the lower of the middle two for an even count) and the
# least of the integers V.
median_best() {
  local sorted
  sorted=($(printf '%s\n' "$@" | sort -n))
  echo "${sorted[$(( ($# - 1) / 2 ))]} ${sorted[0]}"
}
