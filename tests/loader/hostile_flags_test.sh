#!/usr/bin/env bash
# Hostile numeric flags (issue 26): every numeric option of every command goes through one
# checked parser with a range (cli/arg_checks.hpp). NaN, infinities, huge exponents, trailing
# text and values out of range exit 2 with a message naming the range, which never prints a
# 309-digit bound; and no numeric option escapes the audit (each one's --help shows its range).
# Usage: hostile_flags_test.sh CMASIM [SECTION]; SECTION flags (the default: all).
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=hostile_common.sh
source "$here/hostile_common.sh"

if want flags; then
  # The audit: a numeric option without a range shows a bare INT / FLOAT / UINT in --help.
  for cmd in run render validate stress sweep view verify; do
    unchecked="$("$cmasim" "$cmd" --help 2>&1 | grep -E '^ +-.*\b(INT|UINT|FLOAT|NUMBER)\b' |
      grep -vE ':(NUMBER|INT) in [[(]')"
    [[ -z "$unchecked" ]] || fail "$cmd: numeric options without a checked range: $unchecked"
  done
  cp "$here/../data/tiny_render.yaml" tiny.yaml
  mkdir -p run
  printf 't,drone,community,x,y,z\n' >run/trajectory.csv
  # COMMAND-PREFIX | FLAG: every flag gets every hostile value.
  cases=(
    "run tiny.yaml --out o|--duration" "render tiny.yaml --out o|--duration"
    "render tiny.yaml --out o|--width" "render tiny.yaml --out o|--height"
    "render tiny.yaml --out o|--fps" "render tiny.yaml --out o.png|--at"
    "validate tiny.yaml|--duration" "view run|--rate"
    "stress --out st|--trials" "stress --out st|--jobs" "stress --out st|--rerun-every"
    "stress --out st|--trial-timeout" "stress --out st|--shards" "stress --out st|--poll"
    "stress --out st|--cpus-per-task" "stress --out st|--array-limit"
    "sweep spec.yaml --out sw|--jobs" "sweep spec.yaml --out sw|--run-timeout"
    "sweep spec.yaml --out sw|--shards" "sweep spec.yaml --out sw|--poll"
    "verify --out v|--placements" "verify --out v|--trials" "verify --out v|--clearance"
    "verify --out v|--cell" "verify --out v|--arc-segments" "verify --out v|--jitter"
    "verify --out v|--cma-rate" "verify --out v|--map-cell"
  )
  for c in "${cases[@]}"; do
    prefix="${c%|*}" flag="${c#*|}"
    for value in nan NaN -nan inf -inf 1e400 -1e400 -1 1e300 5abc "" 0x10 " 5"; do
      # shellcheck disable=SC2086
      out="$(timeout 60 "$cmasim" $prefix "$flag" "$value" 2>&1 </dev/null)"
      rc=$?
      [[ $rc -eq 2 ]] || fail "$prefix $flag '$value': exit $rc, expected 2: ${out:0:200}"
      [[ "$out" == *"must be"* ]] || fail "$prefix $flag '$value': no range in: ${out:0:200}"
      [[ "$out" != *17976931348623157* && ${#out} -lt 600 ]] ||
        fail "$prefix $flag '$value': a 309-digit bound or a long message: ${out:0:200}"
    done
  done
  # The two of the issue, by their messages.
  expect 2 "must be a number in [1, 1000] Hz, got 'nan'" -- view run --rate nan
  expect 2 "must be in (0, 1e+09] s, got -1" -- sweep spec.yaml --run-timeout -1
  expect 2 "must be a number in (0, 1e+09] s, got 'nan'" -- sweep spec.yaml --run-timeout nan
  expect 2 "[0, 2^64 - 1]" -- verify --seed -1 --out v
  expect 2 "--obstacles expects N or A..B" -- verify --obstacles nan --out v
  expect 2 "--size expects S or A..B" -- verify --size nan --out v
  expect 2 "--size expects S or A..B" -- verify --size 1..inf --out v
  [[ -e o || -e st || -e sw || -e v || -e run/replay.html ]] && fail "a refused command wrote: $(ls)"
fi

finish
