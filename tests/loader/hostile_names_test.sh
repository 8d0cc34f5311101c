#!/usr/bin/env bash
# Hostile category "names" (issue 26): every class of control byte in every name a world gives
# (the world's, a community's, a model's, a camera's, a sensor's), through validate, run (also
# --mcap --tum --frames --depth) and view. A bad name is refused at its FILE:LINE:COL with exit 2,
# nothing is written, and nothing cmasim prints holds a control byte (escape injection); the
# names the rule allows (UTF-8, commas, quotes, spaces) run, export and view.
# Usage: hostile_names_test.sh CMASIM [SECTION]; SECTION names (the default: all).
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=hostile_common.sh
source "$here/hostile_common.sh"

# no_control_bytes LABEL FILE: FILE holds no C0 byte but newline, no DEL, no UTF-8 C1 (c2 80-9f),
# and no direction override (e2 80 8e/8f, e2 80 aa-ae, e2 81 a6-a9).
no_control_bytes() {
  if LC_ALL=C grep -qaP '[\x00-\x09\x0b-\x1f\x7f]|\xc2[\x80-\x9f]|\xe2\x80[\x8e\x8f\xaa-\xae]|\xe2\x81[\xa6-\xa9]' "$2"; then
    fail "$1: a control byte reached the output: $(LC_ALL=C grep -aoP '.{0,20}[\x00-\x09\x0b-\x1f\x7f].{0,20}' "$2" | head -2 | od -c | head -3)"
  fi
}

# world NAME-YAML: a small world; the placeholders @WORLD@ @COMMUNITY@ @CAMERA@ @SENSOR@ @MODEL@
# are replaced with safe values unless the caller put a hostile one in.
world() {
  cat <<YAML
name: @WORLD@
duration: 0.2
arena: {size: [4, 4, 3]}
obstacles:
  - {shape: sphere, radius: 0.2, position: [2, 2, 1.5], velocity: [0.5, 0, 0]}
communities:
  - {name: @COMMUNITY@, model: @MODEL@, count: 2, start: [1, 1, 1], spacing: 0.5, goal: [3, 3, 1]}
render: {width: 32, height: 24, fps: 5, cameras: [{name: @CAMERA@, position: [0.5, 0.5, 2], look_at: [2, 2, 1]}]}
sensors: [{name: @SENSOR@, position: [2, 0.2, 2.5], look_at: [2, 2, 1], rate: 5}]
YAML
}
# fill KEY VALUE < world: VALUE at KEY (byte for byte: no sed, whose replacement would turn the
# YAML escape \x1b into a raw byte), safe values elsewhere.
shopt -u patsub_replacement 2>/dev/null
fill() {
  local t
  t="$(cat)"
  t="${t//@$1@/$2}"
  t="${t//@WORLD@/w}"
  t="${t//@COMMUNITY@/c}"
  t="${t//@CAMERA@/cam}"
  t="${t//@SENSOR@/s}"
  t="${t//@MODEL@/crazyflie2}"
  printf '%s\n' "$t"
}

if want names; then
  # Every C0 byte (as a YAML escape: the file itself is plain text), DEL, C1 (NEL, CSI, the last),
  # the direction overrides, and the path characters.
  classes=()
  for c in $(seq 0 31); do classes+=("$(printf '\\x%02x' "$c")"); done
  classes+=('\e[2J' '\e]0;owned\a' '\x7f' '\N' '\u009b31m' '\u009f' '\u202e' '\u2066' '\u200f' '/' '\\\\')
  n=0
  for key in WORLD COMMUNITY CAMERA SENSOR; do
    for cls in "${classes[@]}"; do
      n=$((n + 1))
      world | fill "$key" "\"x${cls}y\"" >"w$n.yaml"
      for cmd in validate run; do
        extra=()
        [[ $cmd == run ]] && extra=(--out "o$n" --mcap --tum --frames --camera cam --depth)
        timeout 60 "$cmasim" "$cmd" "w$n.yaml" "${extra[@]}" >"log$n" 2>&1 </dev/null
        rc=$?
        [[ $rc -eq 2 ]] || fail "$cmd: a $key name x${cls}y: exit $rc, expected 2: $(head -c 300 "log$n")"
        grep -qE "^w$n.yaml:[0-9]+:[0-9]+: error: (the world's|a community's|a camera's|a sensor's) name" "log$n" ||
          fail "$cmd: a $key name x${cls}y: no FILE:LINE:COL error for the name: $(head -c 300 "log$n" | od -c | head -4)"
        no_control_bytes "$cmd: a $key name x${cls}y" "log$n"
        [[ -e "o$n" ]] && fail "run: a $key name x${cls}y: o$n was written"
      done
    done
  done
  # A model named by a file whose stem holds ESC (the world reaches it through a YAML escape).
  cp "$root/models/crazyflie2.yaml" "$work/m"$'\e'"[2J.yaml"
  sed -i '/^name:/d' "$work/m"$'\e'"[2J.yaml"
  world | fill MODEL '"./m\e[2J.yaml"' >wm.yaml
  timeout 60 "$cmasim" run wm.yaml --out om >logm 2>&1 </dev/null
  rc=$?
  [[ $rc -eq 2 ]] || fail "a model file stem with ESC: exit $rc, expected 2: $(head -c 300 logm)"
  grep -q "is named by its file's stem" logm || fail "a model file stem with ESC: no error naming it: $(head -c 300 logm | od -c | head)"
  no_control_bytes "a model file stem with ESC" logm
  # A model's own name: with ESC.
  sed 's/^name:.*/name: "q\\e[1m"/' "$root/models/crazyflie2.yaml" >"$work/q.yaml"
  world | fill MODEL ./q.yaml >wq.yaml
  expect 2 "a model's name 'q\\x1b[1m'" -- validate wq.yaml
  # An unknown key holding ESC and BEL: the diagnostic quotes it printable.
  { world | fill X x; echo '"k\e]0;t\a": 1'; } >wk.yaml
  timeout 60 "$cmasim" validate wk.yaml >logk 2>&1 </dev/null
  grep -q 'k\\x1b]0;t\\x07' logk || fail "an unknown key with ESC is not quoted as \\xNN: $(od -c logk | head -3)"
  no_control_bytes "an unknown key with ESC" logk

  # Names the rule allows: UTF-8, commas, quotes, spaces, a leading '-' (not for the world).
  for name in '"Ωmega ✈"' "\"a,b\"" "'q\"uote'" '"-dash"' '" sp ace "' "\"it's\""; do
    n=$((n + 1))
    world | fill COMMUNITY "$name" | sed "s|^name: .*|name: ok$n|" >"w$n.yaml"
    timeout 120 "$cmasim" run "w$n.yaml" --out "o$n" --mcap --tum --depth >"log$n" 2>&1 </dev/null
    rc=$?
    [[ $rc -eq 0 ]] || { fail "community $name: run exit $rc: $(head -c 300 "log$n")"; continue; }
    no_control_bytes "community $name: run's output" "log$n"
    LC_ALL=C grep -qaP '\x00' "o$n/trajectory.csv" && fail "community $name: a NUL in trajectory.csv"
    [[ -s "o$n/run.mcap" ]] || fail "community $name: no run.mcap"
    [[ $(ls "o$n/tum" | grep -c '\.txt$') -ge 2 ]] || fail "community $name: tum/ holds $(ls "o$n/tum")"
    ls "o$n/tum" | grep -q '\.partial$' && fail "community $name: a tum file kept .partial"
    timeout 120 "$cmasim" view "o$n" >"logv$n" 2>&1 </dev/null ||
      fail "community $name: view of the run's own files: $(head -c 300 "logv$n")"
    [[ -s "o$n/replay.html" ]] || fail "community $name: no replay.html"
  done
fi

finish
