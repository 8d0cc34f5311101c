#!/usr/bin/env bash
# make bench: the sweep spec of 10^6 cells loaded and checked, and the throughput of the local
# backend (a pool of run processes), for cmasim sweep
# (bench/sweep/short_runs.yaml: 20 short runs) and cmasim stress (20 trials): --jobs 2 against
# --jobs 1 on this machine; target >= 1.8x on 2 cores. Each configuration runs REPEAT times and
# the fastest counts (noise only slows a run down): by default 3 times for the sweep (about 4 s a
# pair, and a single pair varied by 0.04x) and once for the stress campaign (about 27 s a pair).
# Usage: tools/bench-sweep.sh BUILD_DIR
set -euo pipefail
build=${1:-build-release}
cmasim=$(realpath "$build/cli/cmasim")
work=$(mktemp -d /tmp/cmasim-bench-sweep.XXXXXX)
trap 'rm -rf "$work"' EXIT
seconds() {  # the wall seconds of a command
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>&1 || true
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}
best() { grep . | sort -n | head -1; }  # (the here-string ends in an empty line)
echo "== local backend throughput: 20 runs, --jobs 1 vs --jobs 2 (target >= 1.8x)"
printf '%-28s %10s %10s %8s\n' "campaign" "jobs 1 [s]" "jobs 2 [s]" "speed-up"
for what in sweep stress; do
  one="" two=""
  if [[ $what == sweep ]]; then repeat=${REPEAT:-3}; else repeat=${REPEAT:-1}; fi
  for ((k = 0; k < repeat; ++k)); do
    for j in 1 2; do
      rm -rf "$work/out"
      if [[ $what == sweep ]]; then
        t=$(seconds "$cmasim" sweep bench/sweep/short_runs.yaml --out "$work/out" --jobs "$j")
      else
        t=$(seconds "$cmasim" stress --trials 20 --seed 1 --out "$work/out" --jobs "$j" --force)
      fi
      if [[ $j == 1 ]]; then one+="$t"$'\n'; else two+="$t"$'\n'; fi
    done
  done
  t1=$(best <<<"$one")
  t2=$(best <<<"$two")
  printf '%-28s %10s %10s %7sx\n' "$what (20 runs, best of $repeat)" "$t1" "$t2" "$(awk -v a="$t1" -v b="$t2" 'BEGIN { printf "%.2f", a / b }')"
done
# Loading and checking a spec of 10^6 cells (bench/sweep/million_cells.yaml): `cmasim sweep`
# with an --out that cannot be made, so it stops with exit 2 right after the spec and every
# value are checked, before any run. Target: <= 10 s and <= 500 MB peak resident memory.
echo "== sweep spec of 10^6 cells: load and check (target <= 10 s, <= 500 MB)"
touch "$work/not_a_dir"
/usr/bin/time -f "%e %M" -o "$work/time" "$cmasim" sweep bench/sweep/million_cells.yaml \
  --out "$work/not_a_dir/x" >/dev/null 2>"$work/err" || true
grep -q "cannot create the output directory" "$work/err" || { cat "$work/err"; exit 1; }
read -r secs kib < <(tail -1 "$work/time")
awk -v s="$secs" -v k="$kib" 'BEGIN { printf "%.2f s, %.0f MB peak%s\n", s, k / 1024,
  (s <= 10 && k / 1024 <= 500) ? "" : "  (target missed)" }'
