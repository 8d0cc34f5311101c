#!/usr/bin/env bash
# The CLI against hostile and careless arguments (issue 13; promises of docs/security.md).
# Every subcommand with every class of bad argument exits 2 with a message (never 134, never a
# hang); planted links in --out are never followed; a world's name never leaves --out; stale
# frames never survive --force; SIGHUP stops a run like SIGTERM.
# Usage: cli_hostile_test.sh CMASIM [SECTION]. SECTION is one of args, links, force, signals,
# stress (default: all of them); ctest runs each as its own test, in parallel.
here="$(cd "$(dirname "$0")" && pwd)"  # before any cd: the shared test data lies beside
# shellcheck source=hostile_common.sh
source "$here/hostile_common.sh"

tiny="$work/tiny.yaml"
cp "$here/../data/tiny_render.yaml" "$tiny"
mkfifo "$work/fifo.yaml"
ln -s loop_b "$work/loop_a"
ln -s loop_a "$work/loop_b"
long="$work/$(printf 'd%.0s' $(seq 1 300))/$(printf 'e%.0s' $(seq 1 300))"
long="$long/$long/$long/$long/$long/$long/$long/$long/$long/$long/$long/$long/$long/$long"

# --- Bad arguments, every command ------------------------------------------------------------
if want args; then
expect 2 "did you mean 'run'?" -- runn
expect 2 "did you mean 'render'?" -- rendr
expect 2 "unknown command" -- frobnicate
for cmd in run render validate stress verify sweep view; do
  expect 2 "" -- "$cmd" --no-such-option
done
for cmd in run render; do
  expect 2 "world file name is empty" -- "$cmd" ""
  expect 2 "[0, 2^64 - 1]" -- "$cmd" "$tiny" --seed -1 --out "$work/s1"
  expect 2 "[0, 2^64 - 1]" -- "$cmd" "$tiny" --seed 18446744073709551616 --out "$work/s2"
  expect 2 "[0, 2^64 - 1]" -- "$cmd" "$tiny" --seed 1e3 --out "$work/s3"
  expect 2 "must be in (0, 1e+09] s, got -1" -- "$cmd" "$tiny" --duration -1 --out "$work/d1"
  expect 2 "must be a number" -- "$cmd" "$tiny" --duration nan --out "$work/d2"
  expect 2 "not found (no such file)" -- "$cmd" "$work/missing.yaml"
  expect 2 "is a directory" -- "$cmd" "$work"
  expect 2 "is a FIFO" -- "$cmd" "$work/fifo.yaml"
  expect 2 "is a device" -- "$cmd" /dev/zero
  expect 2 "cannot" -- "$cmd" "$tiny" --out /proc/x
  expect 2 "" -- "$cmd" "$tiny" --out "$work/loop_a"
  expect 2 "" -- "$cmd" "$tiny" --out "$long"
  expect 2 "is a file" -- "$cmd" "$tiny" --out "$tiny"
done
expect 2 "must be in [16, 8192], got 2" -- render "$tiny" --width 2 --out "$work/w"
expect 2 "must be in (0, 1000] Hz" -- render "$tiny" --fps 0 --out "$work/f"
expect 2 "got 1e+300" -- render "$tiny" --at 1e300 --out "$work/still.png"
expect 2 "past the run's duration" -- render "$tiny" --at 0.5 --out "$work/still.png"
expect 2 "--camera chooses what --frames or --video record" -- run "$tiny" --camera nosuch --out "$work/c"
expect 2 "unknown camera" -- run "$tiny" --frames --camera nosuch --out "$work/c2"
expect 2 "unknown camera" -- render "$tiny" --camera nosuch --out "$work/c3"
expect 2 "world file name is empty" -- validate ""
expect 2 "is a directory" -- validate "$work"
expect 2 "[0, 2^64 - 1]" -- validate "$tiny" --seed -5
expect 2 "[0, 2^64 - 1]" -- stress --seed -1 --trials 1 --out "$work/st"
expect 2 "" -- stress --trials 0 --out "$work/st"
expect 2 "--replay file name is empty" -- stress --replay "" --out "$work/st2"
expect 2 "cannot" -- stress --replay "$tiny" --out /proc/x
expect 2 "" -- stress --replay "$tiny" --out "$work/loop_a"
expect 2 "" -- verify --map "$work/missing.map" --scen "$work/missing.scen" --out "$work/v2"
printf 'type octile\nheight 4\nwidth 4\nmap\n....\n....\n....\n....\n' >"$work/m.map"
printf 'version 1\n0\tm.map\t4\t4\t0\t0\t3\t3\t4.24264069\n' >"$work/m.scen"
vmap=(--map "$work/m.map" --scen "$work/m.scen" --no-cma)
expect 2 "cannot" -- verify "${vmap[@]}" --out /proc/x
expect 2 "symbolic link" -- verify "${vmap[@]}" --out "$work/loop_a"
expect 2 "bytes long" -- verify "${vmap[@]}" --out "$long"
expect 2 "is a file" -- verify "${vmap[@]}" --out "$tiny"
expect 2 "--mcap-compression sets how run.mcap is compressed" -- run "$tiny" --mcap-compression lz4 --out "$work/m"
expect 2 "--time-stamp draws on the frames" -- run "$tiny" --time-stamp --out "$work/ts"
expect 2 "" -- run "$tiny" --mcap --mcap-compression bzip2 --out "$work/m2"

# sweep: a spec that is not a file, every bad --out, bad numbers.
printf 'worlds: [%s]\nseeds: [1]\nmetrics: [success]\n' "$tiny" >"$work/spec.yaml"
expect 2 "needs a SPEC" -- sweep
expect 2 "" -- sweep ""
expect 2 "not found" -- sweep "$work/missing.yaml"
expect 2 "is a directory" -- sweep "$work"
expect 2 "is a FIFO" -- sweep "$work/fifo.yaml"
expect 2 "is a device" -- sweep /dev/zero
expect 2 "cannot" -- sweep "$work/spec.yaml" --out /proc/x
expect 2 "" -- sweep "$work/spec.yaml" --out "$work/loop_a"
expect 2 "" -- sweep "$work/spec.yaml" --out "$long"
expect 2 "is a file" -- sweep "$work/spec.yaml" --out "$tiny"
expect 2 "" -- sweep "$work/spec.yaml" --jobs 0 --out "$work/sw0"
expect 2 "" -- sweep "$work/spec.yaml" --run-timeout -1 --out "$work/sw0"
expect 2 "" -- sweep "$work/spec.yaml" --shard 3/2 --out "$work/sw0"
expect 2 "" -- sweep --merge "$work/missing" --out "$work/sw0"
# view: a folder that holds no run, or is not a folder.
expect 2 "" -- view
expect 2 "not a directory" -- view ""
expect 2 "not a directory" -- view "$work/missing"
expect 2 "not a directory" -- view "$tiny"
expect 2 "no run here" -- view "$work"
expect 2 "not a directory" -- view "$work/loop_a"
expect 2 "" -- view --rate 0 "$work"

# validate can check a world that leaves its duration to the command line.
sed '/^duration:/d' "$tiny" >"$work/no_duration.yaml"
expect 2 "missing required key 'duration'" -- validate "$work/no_duration.yaml"
expect 0 "ok" -- validate "$work/no_duration.yaml" --duration 0.2

# A world's name never leaves --out; the errors are located.
printf 'name: ../../escaped\nduration: 0.1\narena: {size: [4, 4, 4]}\n' >"$work/trav.yaml"
expect 2 "trav.yaml:1:7: error:" -- run "$work/trav.yaml"
expect 2 "trav.yaml:1:7: error:" -- render "$work/trav.yaml"
[[ -e "$work/../escaped" || -e "$work/escaped" ]] && fail "a world name escaped the output folder"
# A file that is not a model is not echoed.
printf 'root:x:0:0:root:/root:/bin/bash\n' >"$work/passwd"
printf 'duration: 1\narena: {size: [4, 4, 4]}\ncommunities:\n  - {name: a, model: passwd, count: 1, start: [1, 1, 1], goal: [3, 3, 3]}\n' >"$work/pw.yaml"
out="$("$cmasim" validate "$work/pw.yaml" 2>&1)"
[[ "$out" == *"root:x"* ]] && fail "a non-model file's content was echoed: $out"
fi

# --- Planted links inside --out are never followed -------------------------------------------
if want links; then
target="$work/outside_target"
echo "precious" >"$target"
for planted in summary.json.tmp paths.png.tmp events.csv.partial obstacles.csv.partial events.csv \
  summary.json trajectory.csv.partial; do
  d="$work/planted_$planted"
  mkdir -p "$d"
  ln -s "$target" "$d/$planted"
  # summary.json and trajectory.csv.partial mark earlier results: those need --force.
  timeout 60 "$cmasim" run "$tiny" --force --out "$d" >/dev/null 2>&1
  rc=$?
  [[ "$(cat "$target")" == "precious" ]] || fail "planted link $planted: its target was written"
  [[ $rc -eq 0 ]] || fail "planted link $planted: exit $rc"
  [[ -L "$d/$planted" ]] && fail "planted link $planted is still there"
done
d="$work/planted_frames"
mkdir -p "$d/frames"
ln -s "$work" "$d/frames/overview"
timeout 60 "$cmasim" run "$tiny" --frames --out "$d" >/dev/null 2>&1
[[ $? -eq 2 ]] || fail "a frames folder that is a link must be refused (exit 2)"
ls "$work"/*.png >/dev/null 2>&1 && fail "frames were written through a link"
# --out that is itself a link is refused.
ln -s "$work/real_out" "$work/link_out"
mkdir -p "$work/real_out"
expect 2 "symbolic link" -- run "$tiny" --out "$work/link_out"
# The exports (run.mcap, tum/) and scene.json: planted links are removed, not written through;
# a tum/ folder that is a link is refused.
for planted in run.mcap.partial run.mcap scene.json.tmp tum/drone_a_0.txt.partial; do
  d="$work/planted_x_${planted//\//_}"
  mkdir -p "$d/tum"
  ln -s "$target" "$d/$planted"
  timeout 60 "$cmasim" run "$tiny" --mcap --tum --force --out "$d" >/dev/null 2>&1
  rc=$?
  [[ "$(cat "$target")" == "precious" ]] || fail "planted link $planted: its target was written"
  [[ $rc -eq 0 ]] || fail "planted link $planted (--mcap --tum): exit $rc"
  [[ -L "$d/$planted" ]] && fail "planted link $planted is still there"
done
d="$work/planted_tum"
mkdir -p "$d" "$work/tum_elsewhere"
ln -s "$work/tum_elsewhere" "$d/tum"
expect 2 "not a directory" -- run "$tiny" --tum --force --out "$d"
[[ -z "$(ls "$work/tum_elsewhere")" ]] || fail "tum/ files were written through a link"
# view: replay.html.tmp planted in the run's folder.
d="$work/planted_x_run.mcap"
ln -s "$target" "$d/replay.html.tmp"
expect 0 "" -- view "$d"
[[ "$(cat "$target")" == "precious" ]] || fail "view: a planted replay.html.tmp was written through"
[[ -f "$d/replay.html" && ! -L "$d/replay.html.tmp" ]] || fail "view: no replay.html, or the link stayed"
# sweep: a runs/ folder that is a link is refused, and nothing is written or removed through it.
printf 'worlds: [%s]\nseeds: [1]\nmetrics: [success]\n' "$tiny" >"$work/spec.yaml"
d="$work/planted_sweep"
mkdir -p "$d" "$work/runs_elsewhere/keep"
echo "kept" >"$work/runs_elsewhere/keep/file"
ln -s "$work/runs_elsewhere" "$d/runs"
expect 2 "not a directory" -- sweep "$work/spec.yaml" --jobs 1 --out "$d"
[[ "$(cat "$work/runs_elsewhere/keep/file" 2>/dev/null)" == "kept" ]] ||
  fail "sweep removed files through a planted runs/ link"
[[ "$(ls "$work/runs_elsewhere")" == "keep" ]] || fail "sweep wrote through a planted runs/ link"
# ... and a planted sweep.json.tmp is removed, not written through.
d="$work/planted_sweep2"
mkdir -p "$d"
ln -s "$target" "$d/sweep.json.tmp"
expect 0 "" -- sweep "$work/spec.yaml" --jobs 1 --out "$d"
[[ "$(cat "$target")" == "precious" ]] || fail "sweep: a planted sweep.json.tmp was written through"
fi

# --- --force: one guard for run and render, no stale frames ----------------------------------
if want force; then
timeout 120 "$cmasim" render "$tiny" --duration 1 --out "$work/rf" >/dev/null 2>&1 || fail "render 1 s"
expect 2 "already holds results; pass --force" -- render "$tiny" --out "$work/rf"
expect 2 "already holds results; pass --force" -- run "$tiny" --out "$work/rf"
timeout 120 "$cmasim" render "$tiny" --duration 0.2 --force --out "$work/rf" >/dev/null 2>&1 ||
  fail "render --force"
pngs=$(ls "$work/rf/frames/overview" | grep -c '\.png$')
frames=$(/usr/bin/python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(j["frames"], type(j["frames"]).__name__)' "$work/rf/summary.json")
[[ "$frames" == "$pngs int" ]] || fail "after --force: $pngs PNGs, summary frames '$frames'"
timeout 60 "$cmasim" run "$tiny" --force --out "$work/rf" >/dev/null 2>&1 || fail "run --force"
[[ -z "$(ls "$work/rf/frames/overview")" ]] || fail "run --force without --frames left old frames"
grep -q '"frames"' "$work/rf/summary.json" && fail "summary has 'frames' without --frames"
expect 2 "already holds results; pass --force" -- render "$tiny" --at 0.1 --out "$work/rf/paths.png"
# --force removes an earlier run's exports too: a re-run without --mcap/--tum leaves neither.
timeout 60 "$cmasim" run "$tiny" --force --mcap --tum --out "$work/rf" >/dev/null 2>&1 || fail "run --mcap --tum"
[[ -f "$work/rf/run.mcap" && -n "$(ls "$work/rf/tum")" ]] || fail "run --mcap --tum wrote no exports"
timeout 60 "$cmasim" run "$tiny" --force --out "$work/rf" >/dev/null 2>&1 || fail "run --force (no exports)"
[[ -e "$work/rf/run.mcap" || -n "$(ls "$work/rf/tum")" ]] && fail "run --force left an earlier run.mcap or tum/"
fi

# --- Signals: SIGHUP stops a run like SIGTERM --------------------------------------------------
if want signals; then
# No drones: a run with drones ends when they all arrive.
# One sphere steps at ~100 000 steps/s: 36000 s of it is minutes, recorded at 1 Hz.
printf 'name: long\nduration: 36000\nrecord: {rate: 1}\narena: {size: [4, 4, 3]}\nobstacles:\n  - {shape: sphere, radius: 0.2, position: [2, 2, 1.5], velocity: [0.5, 0, 0]}\n' >"$work/long.yaml"
for sig in HUP TERM INT; do
  "$cmasim" run "$work/long.yaml" --out "$work/sig_$sig" >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 50); do
    [[ -e "$work/sig_$sig/trajectory.csv.partial" ]] && break
    sleep 0.1
  done
  sleep 0.3
  kill -s "$sig" "$pid"
  wait "$pid"
  rc=$?
  [[ $rc -eq 130 ]] || fail "SIG$sig: exit $rc, expected 130"
  grep -q '"complete": false' "$work/sig_$sig/summary.json" 2>/dev/null ||
    fail "SIG$sig: no summary marked incomplete"
  [[ -e "$work/sig_$sig/trajectory.csv" ]] || fail "SIG$sig: trajectory.csv not kept"
done
fi

# --- An interrupted stress campaign does not read like success ---------------------------------
if want stress; then
"$cmasim" stress --trials 50 --jobs 1 --out "$work/stress_int" >"$work/stress.out" 2>&1 &
pid=$!
sleep 3
kill -s INT "$pid"
wait "$pid"
rc=$?
[[ $rc -eq 130 ]] || fail "stress interrupted: exit $rc"
grep -q "INTERRUPTED" "$work/stress.out" || fail "stress interrupted: no INTERRUPTED in output"
fi

finish
