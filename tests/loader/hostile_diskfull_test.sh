#!/usr/bin/env bash
# Hostile category "outputs-size" (issue 26): a disk that fills in the middle of a run, and
# outputs too large to write at all.
#   diskfull: the default world (not a 1 s world that writes everything at its end) on tmpfs
#     folders of 120 to 300 kB, from the CLI with and without --mcap --tum, a sensor world with
#     --depth (filled by the depth frames), and from Python
#     cmasim.run. Never an abort (exit 134, "terminate called"): exit 1, a message naming the
#     file and "No space left on device", no CSV with its final name, and a summary.json, if
#     there was room for it, that says complete: false. Python raises OSError with that message.
#   estimate: outputs projected past the limit or past the free space are refused up front,
#     exit 2, with the projected size, before anything is written.
# Usage: hostile_diskfull_test.sh CMASIM [SECTION]; with CMASIM_HOSTILE_PYTHON=1 (and PYTHONPATH
# giving the module) also through Python.
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=hostile_common.sh
source "$here/hostile_common.sh"

mounts=()
unmount_all() {
  for mnt in "${mounts[@]}"; do umount "$mnt" 2>/dev/null || umount -l "$mnt"; done
  rm -rf "$work"
}
trap unmount_all EXIT

# tmpfs KB: mounts a fresh tmpfs of KB kilobytes at $m, or fails (not root, no mount). Not in a
# $(...) subshell: the mount must be remembered for the cleanup.
tmpfs() {
  m="$work/mnt${#mounts[@]}"
  mkdir -p "$m"
  mount -t tmpfs -o "size=$1k,mode=0755" cmasim-hostile "$m" 2>/dev/null || return 1
  mounts+=("$m")
}

# check_failed_run DIR RC OUTPUT LABEL: the contract of a run that ran out of space.
check_failed_run() {
  local out="$1" rc="$2" msg="$3" label="$4"
  if [[ $rc -eq 0 ]]; then
    # It fitted: then everything is complete and final.
    grep -q '"complete": true' "$out/summary.json" 2>/dev/null || fail "$label: exit 0, summary not complete"
    return
  fi
  [[ $rc -eq 1 ]] || fail "$label: exit $rc, expected 1 (never an abort); output: ${msg:0:300}"
  [[ "$msg" != *"terminate called"* ]] || fail "$label: terminate called: ${msg:0:300}"
  [[ "$msg" == *"No space left on device"* ]] || fail "$label: no errno text in: ${msg:0:300}"
  # Every failure is cmasim's own message, naming its file and reason; no library's raw line.
  [[ "$msg" != *"libpng error"* && "$msg" != *"libpng write error"* ]] ||
    fail "$label: a raw libpng message: ${msg:0:300}"
  [[ "$msg" == *"$out/"* ]] || fail "$label: the message names no file of $out: ${msg:0:300}"
  for f in trajectory.csv obstacles.csv events.csv run.mcap; do
    [[ -e "$out/$f" ]] && fail "$label: $f has its final name after a failed run"
  done
  [[ -d "$out/tum" ]] && ls "$out/tum" | grep -qv '\.partial$' &&
    fail "$label: a tum/ file has its final name: $(ls "$out/tum" | head -3)"
  if [[ -e "$out/summary.json" ]]; then
    grep -q '"complete": false' "$out/summary.json" || fail "$label: summary.json does not say complete: false"
    grep -q '"failure"' "$out/summary.json" || fail "$label: summary.json names no failure"
  fi
}

if want diskfull; then
  tmpfs 120 || { echo "cannot mount a tmpfs here (not root?): diskfull skipped"; exit 77; }
  for kb in 120 160 200 240 300; do
    for extra in "" "--mcap --tum"; do
      tmpfs "$kb"
      out="$m/o"
      # shellcheck disable=SC2086
      msg="$(timeout 120 "$cmasim" run --out "$out" --no-space-check $extra 2>&1 </dev/null)"
      check_failed_run "$out" $? "$msg" "run $extra on $kb kB"
    done
    # Depth frames fill it (perception's writes, not the CSV writer's): the CSVs must still keep
    # their .partial names, as after any failed write.
    tmpfs "$kb"
    out="$m/o"
    msg="$(timeout 120 "$cmasim" run "$root/worlds/perceived_room.yaml" --depth --no-space-check \
      --out "$out" 2>&1 </dev/null)"
    check_failed_run "$out" $? "$msg" "perceived_room --depth on $kb kB"
    [[ -n "${CMASIM_HOSTILE_PYTHON:-}" ]] || continue  # no module (a sanitizer build)
    tmpfs "$kb"
    out="$m/o"
    msg="$(timeout 120 /usr/bin/python3 - "$out" 2>&1 <<'PY'
import sys
import cmasim
try:
    cmasim.run(out=sys.argv[1], space_check=False)
except OSError as e:
    print("OSError:", e)
    sys.exit(1)
PY
)"
    rc=$?
    check_failed_run "$out" $rc "$msg" "python cmasim.run on $kb kB"
    [[ $rc -ne 1 || "$msg" == *"OSError: cmasim.run: recording failed"* ]] ||
      fail "python on $kb kB: no OSError: ${msg:0:300}"
  done
fi

if want estimate; then
  # 16 Kinects at 120 Hz for 100000 s: about 15 TB of depth frames. Refused before anything is
  # written, with the projected size.
  {
    echo "name: big"
    echo "duration: 100000"
    echo "arena: {size: [4, 4, 3]}"
    echo "record: {rate: 1}"
    echo "communities:"
    echo "  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 1]}"
    echo "sensors:"
    for i in $(seq 1 16); do
      echo "  - {name: s$i, position: [2, 0.5, 2.5], look_at: [2, 2, 0], rate: 120}"
    done
  } >big.yaml
  expect 2 "this run would write about 1" -- run big.yaml --depth --out big
  expect 2 "depth/ 1" -- run big.yaml --depth --out big
  expect 2 "one run may write" -- run big.yaml --depth --out big --no-space-check
  [[ -e big ]] && fail "a refused run created its output folder"
  # Frames for a million seconds, a video, an MCAP with them.
  cat >tiny.yaml <<'YAML'
name: tiny
duration: 0.2
arena: {size: [4, 4, 3]}
record: {rate: 1}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 1]}
YAML
  expect 2 "frames/ " -- run tiny.yaml --duration 1e6 --frames --out f1
  expect 2 "videos " -- run tiny.yaml --duration 1e6 --video --out f2
  expect 2 "run.mcap " -- run tiny.yaml --duration 1e6 --frames --mcap --mcap-compression none --out f3
  expect 2 "frames/ " -- render tiny.yaml --duration 1e6 --out f4
  for d in f1 f2 f3 f4; do [[ -e $d ]] && fail "a refused run created $d"; done
  expect 0 "" -- run tiny.yaml --out fits
  # Past the free space of --out's file system (statvfs): the default world's CSV rows alone are
  # megabytes; a 200 kB tmpfs cannot hold them.
  if tmpfs 200; then
    expect 2 "free on the file system of '$m/o'" -- run --out "$m/o"
    expect 2 "free on the file system of '$m/new/deeper'" -- run --out "$m/new/deeper"
    [[ -e "$m/o" || -e "$m/new" ]] && fail "a refused run wrote into the tmpfs: $(ls "$m")"
    expect 0 "" -- run tiny.yaml --out "$m/tiny"
    if [[ -n "${CMASIM_HOSTILE_PYTHON:-}" ]]; then
      msg="$(timeout 120 /usr/bin/python3 - "$m/p" 2>&1 <<'PY'
import sys
import cmasim
try:
    cmasim.run(out=sys.argv[1])
except ValueError as e:
    print("ValueError:", e)
PY
)"
      [[ "$msg" == *"ValueError: this run would write about"*"free on the file system"* ]] ||
        fail "python: no ValueError for a run past the free space: ${msg:0:300}"
      [[ -e "$m/p" ]] && fail "python: a refused run wrote $m/p"
    fi
  else
    echo "cannot mount a tmpfs here (not root?): the free-space checks skipped"
  fi
fi

finish
