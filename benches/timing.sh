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
    cpus+=($(cpu_ms_of "$out/time"))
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

# `cpu_ms_of FILE` prints the user + sys milliseconds in FILE, written by `time -f '%U %S'`. GNU time
# writes "Command exited with non-zero status N" on a line before it when the command fails, so only
# the last line is read (reading both once glued a 0 in front: "090" ms, which bash takes for octal).
cpu_ms_of() {
  tail -n 1 "$1" | awk '{printf "%d", ($1 + $2) * 1000}'
}

# `run_us LABEL CMD...` runs CMD N times (`$n`), each timed on its own in µs by the shell's clock (no
# `time` wrapper, whose fork and exec would be counted too), its stdout kept in `$out/stdout` and its
# stderr dropped; prints the median and best with the load average and sets `median` and `best` (µs).
run_us() {
  local label=$1 start us=()
  shift
  for _ in $(seq "$n"); do
    start=$(date +%s%N)
    "$@" >"$out/stdout" 2>/dev/null
    us+=($(( ($(date +%s%N) - start) / 1000 )))
  done
  read -r median best <<< "$(median_best "${us[@]}")"
  printf '%s: median %d µs wall, best %d µs over %d runs; load %s\n' "$label" "$median" "$best" "$n" "$(cut -d' ' -f1-3 /proc/loadavg)"
}
