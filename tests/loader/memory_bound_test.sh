#!/usr/bin/env bash
# The documented memory bound (docs/security.md) under `ulimit -v`: 16 MiB files of tiny nodes
# (a flat list of numbers, a list of empty lists, a list of one-key maps) are refused with the
# node limit's error, exit 2, within an address space of 2 GiB; before the limit they took up to
# 4 GB. A world at the node limit (1e5 obstacle maps, ~1.3M nodes) still loads within it.
# Usage: memory_bound_test.sh CMASIM [CASE]: CASE is numbers, lists, maps or big (default: all);
# ctest runs each case as its own test, in parallel.
set -uo pipefail
cmasim="$1"
case_name="${2:-all}"
work="$(mktemp -d /tmp/cmasim-membound.XXXXXX)"
trap 'rm -rf "$work"' EXIT
limit_kib=$((2 * 1024 * 1024))
failures=0
gen() {  # gen FILE ELEMENT: 16 MiB - 64 bytes of `obstacles: [ELEMENT,ELEMENT,...]`
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys
path, el = sys.argv[1], sys.argv[2] + ","
head = "duration: 1\narena: {size: [4, 4, 4]}\nobstacles: ["
n = (16 * 1024 * 1024 - 64 - len(head)) // len(el)
open(path, "w").write(head + el * n + "1]\n")
PY
}
declare -A element=([numbers]="1" [lists]="[]" [maps]="{a: 1}")
for c in numbers lists maps; do
  [[ "$case_name" == all || "$case_name" == "$c" ]] || continue
  el="${element[$c]}"
  f="$work/bomb.yaml"
  gen "$f" "$el"
  err="$(ulimit -v $limit_kib; timeout 60 "$cmasim" validate "$f" 2>&1)"
  rc=$?
  if [[ $rc -ne 2 || "$err" != *"YAML nodes"* ]]; then
    echo "FAIL: bomb of '$el': exit $rc under ulimit -v $limit_kib: ${err:0:300}" >&2
    failures=$((failures + 1))
  fi
done
# 1e5 obstacles written out: the largest world the limits allow loads within the bound.
if [[ "$case_name" == all || "$case_name" == big ]]; then
/usr/bin/python3 - "$work/big.yaml" <<'PY'
import sys
lines = ["duration: 0.01", "physics: {rate: 200}", "record: {rate: 100}",
         "arena: {size: [1000, 1000, 100]}", "obstacles:"]
for i in range(100000):
    lines.append(f"  - {{shape: sphere, radius: 0.1, position: [{1 + (i % 300) * 3}, {1 + (i // 300) * 3 % 990}, {5 + (i // 99000) * 3}], mass: 0}}")
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
PY
err="$(ulimit -v $limit_kib; timeout 120 "$cmasim" validate "$work/big.yaml" 2>&1)"
rc=$?
if [[ $rc -ne 0 ]]; then
  echo "FAIL: 1e5 obstacles did not load under ulimit -v $limit_kib: exit $rc: ${err:0:300}" >&2
  failures=$((failures + 1))
fi
fi
[[ $failures -eq 0 ]] && echo "($case_name) node bombs refused and 1e5 obstacles loaded within ulimit -v $limit_kib KiB"
exit $((failures > 0))
