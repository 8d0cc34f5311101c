#!/usr/bin/env bash
# Where results go (issue 25): every command writes under its --out or under out/ of the current
# directory by default, never beside it; each refuses to overwrite results without --force, with
# the same message; a command that fails before writing leaves no folder behind.
# Usage: output_rules_test.sh CMASIM SOURCE_DIR
set -euo pipefail
cmasim=$1
src=$2
tmp=$(mktemp -d /tmp/cmasim-output-rules.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() {
  echo "output_rules_test: FAIL: $*" >&2
  exit 1
}
cd "$tmp"
cp "$src/worlds/pillars.yaml" "$src/worlds/perceived_room.yaml" .
mkdir -p models && cp -r "$src/models/meshes" models/  # in case a world names a mesh

# refuses DESCRIPTION DIR COMMAND...: exit 2 and the one message, and the results untouched.
refuses() {
  local what=$1 dir=$2
  shift 2
  local before after rc=0
  before=$(find "$dir" -type f -printf '%p %s %T@\n' | sort)
  "$cmasim" "$@" >"$tmp/log" 2>&1 || rc=$?
  [ "$rc" -eq 2 ] || { cat "$tmp/log"; fail "$what: a second run exits $rc, not 2"; }
  grep -qF "cmasim: error: '$dir' already holds results; pass --force to overwrite them" "$tmp/log" ||
    { cat "$tmp/log"; fail "$what: not the common message"; }
  after=$(find "$dir" -type f -printf '%p %s %T@\n' | sort)
  [ "$before" = "$after" ] || fail "$what: the refused run changed $dir"
  "$cmasim" "$@" --force >"$tmp/log" 2>&1 || { cat "$tmp/log"; fail "$what: --force does not overwrite"; }
}

# Defaults: under out/ of the current directory.
"$cmasim" run pillars.yaml --duration 0.5 >/dev/null || fail "run"
[ -f out/pillars/summary.json ] || fail "run's default folder is not out/<world name>/"
refuses run out/pillars run pillars.yaml --duration 0.5

"$cmasim" render pillars.yaml --duration 0.5 --at 0.25 >/dev/null || fail "render --at"
[ -f out/pillars-render/still.png ] || fail "render --at's default still is not out/<world name>-render/still.png"
refuses "render --at" out/pillars-render/still.png render pillars.yaml --duration 0.5 --at 0.25

"$cmasim" render pillars.yaml --duration 0.3 --fps 5 >/dev/null || fail "render"
[ -f out/pillars-render/paths.png ] || fail "render's default folder is not out/<world name>-render/"
refuses render out/pillars-render render pillars.yaml --duration 0.3 --fps 5

tiny=(--obstacles 1 --placements 1 --trials 1)
"$cmasim" verify "${tiny[@]}" >/dev/null 2>&1 || fail "verify"
[ -f out/verify/verify.csv ] || fail "verify's default folder is not out/verify/"
refuses verify out/verify verify "${tiny[@]}"

"$cmasim" stress --trials 1 --jobs 1 >/dev/null 2>&1 || fail "stress"
[ -f out/stress/report.json ] || fail "stress's default folder is not out/stress/"
refuses stress out/stress stress --trials 1 --jobs 1

# Nothing but out/ (and the copied inputs) in the current directory.
extra=$(ls -A | grep -vxE 'out|pillars.yaml|perceived_room.yaml|models|log' || true)
[ -z "$extra" ] || fail "written beside out/: $extra"

# Failing before writing anything leaves no folder: --depth without sensors, a bad camera, a bad
# replay file, each into a folder (and parents) that did not exist.
expect_nothing() {
  local what=$1 dir=$2
  shift 2
  local rc=0
  "$cmasim" "$@" >"$tmp/log" 2>&1 || rc=$?
  [ "$rc" -eq 2 ] || { cat "$tmp/log"; fail "$what: exit $rc, not 2"; }
  [ ! -e "$dir" ] || fail "$what: left $dir behind ($(find "$dir" | head -5 | tr '\n' ' '))"
}
expect_nothing "run --depth without sensors" new/a run pillars.yaml --depth --out new/a/b
expect_nothing "run --frames with an unknown camera" new/c run pillars.yaml --frames --camera nope --out new/c
expect_nothing "render --at with an unknown camera" new/d render pillars.yaml --at 0.1 --camera nope --out new/d/still.png
expect_nothing "stress --replay of a missing file" new/e stress --replay missing.yaml --out new/e
[ ! -e new ] || fail "left new/ behind"
# A folder that existed before stays, even when empty.
mkdir -p kept
expect_nothing "run --depth into an existing folder" kept/x run pillars.yaml --depth --out kept/x
[ -d kept ] || fail "removed a folder that existed before"
echo "output_rules_test: defaults under out/, one refusal message, nothing left by failed commands"
