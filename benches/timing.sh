# Sourced by the whole-process bench scripts (sweep.sh, surface.sh): `time_runs N CMD...` runs
# CMD N times and sets `median_ms` and `best_ms` (wall clock) and `cpu_ms` (the median of the
# runs' user + sys time). Needs `$out`, a scratch folder.
time_runs() {
  local n=$1 start end sorted
  shift
  local walls=() cpus=()
  for _ in $(seq "$n"); do
    start=$(date +%s%N)
    /usr/bin/env time -f '%U %S' -o "$out/time" "$@"
    end=$(date +%s%N)
    walls+=($(( (end - start) / 1000000 )))
    cpus+=($(awk '{printf "%d", ($1 + $2) * 1000}' "$out/time"))
  done
  sorted=($(printf '%s\n' "${walls[@]}" | sort -n))
  median_ms=${sorted[$(( (n - 1) / 2 ))]}
  best_ms=${sorted[0]}
  sorted=($(printf '%s\n' "${cpus[@]}" | sort -n))
  cpu_ms=${sorted[$(( (n - 1) / 2 ))]}
}
