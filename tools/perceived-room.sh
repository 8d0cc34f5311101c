#!/usr/bin/env bash
# 3D closed loop: worlds/perceived_room.yaml over seeds 1..N, planned on the perceived obstacles
# (two ceiling Kinects) and on the ground truth (the same world with `obstacles: truth`).
# Prints per seed and in total: success (every drone reached its goal) and drone-obstacle
# contacts. Usage: tools/perceived-room.sh [CMASIM] [N]   (default build/cli/cmasim, 20)
set -euo pipefail
cmasim=${1:-build/cli/cmasim}
n=${2:-20}
world=worlds/perceived_room.yaml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The truth variant: the planner line without the perception keys (our own file, fixed text).
# Its sensors stay, so it reports what they would have seen.
sed -e 's/, obstacles: perceived,$/}/' -e '/^          sensor: \[ceiling_a, ceiling_b\], perceived_margin: 0.05}$/d' \
  "$world" >"$tmp/truth.yaml"
grep -q 'obstacles: perceived' "$tmp/truth.yaml" && { echo "truth variant not made" >&2; exit 2; }
printf '%-5s %-10s %8s %9s %10s %8s\n' seed input success contacts detection p95_mm
for input in perceived truth; do
  w=$world
  [[ $input == truth ]] && w=$tmp/truth.yaml
  for ((s = 1; s <= n; ++s)); do
    "$cmasim" run "$w" --seed "$s" --out "$tmp/$input-$s" --force >/dev/null
    /usr/bin/python3 - "$tmp/$input-$s/summary.json" "$s" "$input" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
c = j["communities"][0]
print(f'{sys.argv[2]:<5} {sys.argv[3]:<10} {int(c["success"]):>8} {c["contacts"]["drone_obstacle"]:>9} '
      f'{j.get("perception_detection_rate", float("nan")):>10.4f} {1000 * j.get("perception_p95_error_m", float("nan")):>8.1f}')
PY
  done
done | tee "$tmp/rows.txt"
/usr/bin/python3 - "$tmp/rows.txt" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1])]
for inp in ("perceived", "truth"):
    r = [x for x in rows if x[1] == inp]
    print(f"{inp}: {sum(int(x[2]) for x in r)}/{len(r)} successes, "
          f"{sum(int(x[3]) for x in r)} drone-obstacle contacts, "
          f"{sum(1 for x in r if int(x[3]) > 0)} runs with a contact")
PY
