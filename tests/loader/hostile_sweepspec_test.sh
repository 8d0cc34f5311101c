#!/usr/bin/env bash
# Sweep specs against hostile input (issue 26, items 6-8): an alias bomb in grid or points
# values is refused at once within a small memory limit, a swept top-level `name` runs the world
# it names, errors point at the spec's value, values that mean the same are duplicates, and a
# spec of 10^6 cells is checked in bounded time and memory.
# Usage: hostile_sweepspec_test.sh CMASIM
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=hostile_common.sh
source "$here/hostile_common.sh"

sed 's/^duration: 4/duration: 0.3/' "$here/../sweep/data/tiny.yaml" >"$work/tiny.yaml"
touch "$work/a_file"  # --out a_file/x: refused after the spec is checked, before any run

# expect_bounded KIB SECONDS CODE NEEDLE -- ARGS...: as expect, under ulimit -v KIB and a time
# limit, so a blow-up shows as a failure rather than a hang.
expect_bounded() {
  local kib="$1" secs="$2" code="$3" needle="$4"
  shift 5
  local out rc
  out="$( (ulimit -v "$kib" && timeout "$secs" "$cmasim" "$@") 2>&1 </dev/null)"
  rc=$?
  if [[ $rc -ne $code ]]; then
    fail "cmasim $* (ulimit -v $kib, ${secs} s) -> exit $rc, expected $code; output: ${out:0:400}"
  elif [[ "$out" != *"$needle"* ]]; then
    fail "cmasim $* -> no '$needle' in: ${out:0:400}"
  fi
}

# --- Alias bombs: 10^7 numbers in ~300 bytes ----------------------------------------------------
bomb='[&a [1,1,1,1,1,1,1,1,1,1], &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a], &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b], &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c], &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d], &f [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e], [*f,*f,*f,*f,*f,*f,*f,*f,*f,*f]]'
printf 'worlds: [tiny.yaml]\ngrid:\n  planner.vmax: %s\nseeds: [1]\n' "$bomb" >"$work/bomb_grid.yaml"
printf 'worlds: [tiny.yaml]\npoints:\n  - {planner.vmax: %s}\nseeds: [1]\n' "$bomb" >"$work/bomb_points.yaml"
printf 'worlds: [tiny.yaml]\ngrid:\n  planner.vmax: [&a [1, *a]]\nseeds: [1]\n' >"$work/cycle.yaml"
for f in bomb_grid bomb_points; do
  expect_bounded 1000000 10 2 "$f.yaml:3:" -- sweep "$work/$f.yaml" --out "$work/o_$f"
  expect_bounded 1000000 10 2 "(an alias bomb?)" -- sweep "$work/$f.yaml" --out "$work/o_$f"
done
expect_bounded 1000000 10 2 "cycle.yaml:3:25: error: this YAML alias refers to a node that contains it" \
  -- sweep "$work/cycle.yaml" --out "$work/o_cycle"
[[ -e "$work/o_bomb_grid" || -e "$work/o_cycle" ]] && fail "a refused spec created its --out"

# --- Swept keys land at their own key -----------------------------------------------------------
printf 'worlds: [tiny.yaml]\ngrid:\n  name: [alpha, beta]\n  planner.vmax: [0.5]\nseeds: [1]\n' \
  >"$work/name.yaml"
expect 0 "2 of 2 runs finished" -- sweep "$work/name.yaml" --out "$work/o_name" --jobs 1
names="$(grep -h '^name:' "$work"/o_name/runs/*/world.yaml | sort | tr '\n' ' ')"
[[ "$names" == "name: alpha name: beta " ]] || fail "swept names: the runs' worlds say '$names'"
grep -q '^duration: 0.3$' "$work"/o_name/runs/*/world.yaml || fail "the duration moved"
# A problem of the second key is reported at its value in the spec, not in the world file.
printf 'worlds: [tiny.yaml]\ngrid:\n  name: [alpha, beta]\n  duration: [2, -3]\nseeds: [1]\n' \
  >"$work/second.yaml"
expect 2 "second.yaml:4:17: error: 'duration' must be > 0 s, got -3" -- \
  sweep "$work/second.yaml" --out "$work/o_second"

# --- Duplicates by meaning ----------------------------------------------------------------------
printf 'worlds: [tiny.yaml]\ngrid:\n  planner.vmax: [1, 1.0]\nseeds: [1]\n' >"$work/dup.yaml"
expect 2 "dup.yaml:3:21: error: the value 1.0 is given twice for 'planner.vmax': it means the same as 1" \
  -- sweep "$work/dup.yaml" --out "$work/o_dup"
printf 'worlds: [tiny.yaml]\ngrid: {planner.vmax: [1]}\npoints:\n  - {planner.vmax: 1e0}\nseeds: [1]\n' \
  >"$work/dup_point.yaml"
expect 2 "dup_point.yaml:4:5: error: this point repeats a cell of the grid" -- \
  sweep "$work/dup_point.yaml" --out "$work/o_dup_point"

# --- 10^6 cells: checked in bounded time and memory (bench/sweep measures it) -----------------
values() { seq -s, "$1" "$2" | sed 's/^/[/; s/$/]/'; }
{
  echo "worlds: [tiny.yaml]"
  echo "grid:"
  echo "  communities.0.count: $(values 1 10)"
  echo "  duration: $(values 1 10)"
  echo "  record.rate: $(values 1 10)"
  echo "  obstacles.0.random.count: $(values 1 10)"
  echo "  planner.rate: $(values 11 20)"
  echo "  planner.vmax: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4]"
  echo "seeds: [1]"
} >"$work/million.yaml"
expect_bounded 2000000 60 2 "cannot open the output directory" -- \
  sweep "$work/million.yaml" --out "$work/a_file/x"

finish
