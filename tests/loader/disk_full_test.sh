#!/usr/bin/env bash
# The .partial contract of docs/output.md at every failure point: a run writes into a tiny tmpfs
# with F bytes free, for F = 0, 4 KiB, 8 KiB, ... up to enough, so that the disk fills in turn
# at trajectory.csv, obstacles.csv, events.csv, paths.png and summary.json. After every run:
#   - exit 0: summary.json says complete: true, every file has its final name, nothing else;
#   - exit 1: no *.tmp is left; the three CSVs are either all final or all *.partial; a
#     summary.json, if any, says complete: false and names the failure;
#   - never a final-named summary with complete: true beside a missing or partial file.
# With `exports`, the run also writes run.mcap and tum/ (--mcap --tum), which must fail in turn
# too: a final-named run.mcap is whole (ends with the MCAP magic), and nothing is left as *.tmp.
# Needs root (mount -t tmpfs); skipped (exit 77) otherwise.
# Usage: disk_full_test.sh CMASIM [exports]
set -uo pipefail
cmasim="$1"
variant="${2:-csv}"
extra=() files_expected=(trajectory.csv obstacles.csv events.csv paths.png summary.json)
step_kib=4
if [[ "$variant" == exports ]]; then
  extra=(--mcap --mcap-compression none --tum)
  files_expected+=(run.mcap)
  step_kib=8  # the exports double what is written; every file is still hit in turn
fi
[[ $(id -u) -eq 0 ]] || { echo "not root: skipped"; exit 77; }
work="$(mktemp -d /tmp/cmasim-diskfull.XXXXXX)"
mnt="$work/mnt"
mkdir -p "$mnt"
if ! mount -t tmpfs -o size=2m,mode=0755 cmasim-diskfull "$mnt" 2>/dev/null; then
  rm -rf "$work"
  echo "cannot mount a tmpfs here: skipped"
  exit 77
fi
cleanup() {
  umount "$mnt" 2>/dev/null || umount -l "$mnt"
  rm -rf "$work"
}
trap cleanup EXIT
cat >"$work/w.yaml" <<'YAML'
name: w
duration: 1
arena: {size: [4, 4, 3]}
record: {rate: 60}
obstacles:
  - {shape: sphere, radius: 0.2, position: [2, 2, 1.5], velocity: [2, 1, 0]}
  - {shape: sphere, radius: 0.2, position: [1, 3, 1.5], velocity: [-1, 2, 0]}
communities:
  - {name: a, model: crazyflie2, count: 2, start: [1, 1, 1], spacing: 0.5, goal: [3, 3, 1]}
YAML
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}
declare -A named=()
free_kib=0
while :; do
  rm -rf "$mnt"/*
  avail=$(($(stat -f -c '%a*%S' "$mnt")))
  fill=$((avail - free_kib * 1024))
  [[ $fill -gt 0 ]] && fallocate -l "$fill" "$mnt/filler"
  out="$mnt/o"
  # --no-space-check: the disk is filled before the start on purpose, so that it runs out at
  # each file in turn; the up-front refusal by projected size is hostile_diskfull_test.sh's.
  err="$("$cmasim" run "$work/w.yaml" "${extra[@]}" --no-space-check --out "$out" 2>&1 >/dev/null)"
  rc=$?
  rm -f "$mnt/filler"
  files="$(cd "$out" 2>/dev/null && ls | tr '\n' ' ')"
  case $rc in
    0)
      grep -q '"complete": true' "$out/summary.json" || fail "F=$free_kib KiB: exit 0 but summary not complete"
      for f in "${files_expected[@]}"; do
        [[ -f "$out/$f" ]] || fail "F=$free_kib KiB: exit 0 without $f ($files)"
      done
      ls -R "$out" | grep -qE '\.(partial|tmp)$' && fail "F=$free_kib KiB: exit 0 with leftovers: $files"
      break
      ;;
    1 | 2)
      [[ $rc -eq 2 ]] && { [[ -d "$out" ]] || { free_kib=$((free_kib + step_kib)); continue; }; }
      ls -R "$out" 2>/dev/null | grep -qE '\.tmp$' && fail "F=$free_kib KiB: a .tmp was left: $files"
      if [[ -f "$out/run.mcap" ]] &&
        [[ "$(tail -c 8 "$out/run.mcap" | od -An -tx1 | tr -d ' \n')" != "894d434150300d0a" ]]; then
        fail "F=$free_kib KiB: a final-named run.mcap is not whole"
      fi
      finals=0 partials=0
      for f in trajectory.csv obstacles.csv events.csv; do
        [[ -e "$out/$f" ]] && finals=$((finals + 1))
        [[ -e "$out/$f.partial" ]] && partials=$((partials + 1))
      done
      if [[ $((finals + partials)) -gt 0 && $finals -ne 3 && $partials -ne 3 ]]; then
        fail "F=$free_kib KiB: mixed final and partial CSVs: $files"
      fi
      if [[ -e "$out/summary.json" ]]; then
        grep -q '"complete": false' "$out/summary.json" ||
          fail "F=$free_kib KiB: exit $rc but summary.json does not say complete: false"
        grep -q '"failure"' "$out/summary.json" || fail "F=$free_kib KiB: summary names no failure"
      fi
      for f in "${files_expected[@]}"; do
        [[ "$err" == *"$f"* ]] && named[$f]=1
      done
      ;;
    *) fail "F=$free_kib KiB: exit $rc: $err" ;;
  esac
  free_kib=$((free_kib + step_kib))
  [[ $free_kib -gt 1500 ]] && { fail "never completed"; break; }
done
for f in "${files_expected[@]}"; do
  [[ -n "${named[$f]:-}" ]] || fail "no run failed at $f"
done
[[ $failures -eq 0 ]] && echo "disk full at every file in turn ($variant): the .partial contract held (last F = $free_kib KiB)"
exit $((failures > 0))
