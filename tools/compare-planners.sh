#!/usr/bin/env bash
# Runs one world with every planner type over a range of seeds and prints a Markdown table:
# success (all drones reached) with zero drone contacts, contacts, mean time to goal.
# Usage: tools/compare-planners.sh CMASIM WORLD [FIRST_SEED LAST_SEED] [OUT_DIR]
set -euo pipefail
cmasim=$1
world=$2
first=${3:-1}
last=${4:-20}
out=${5:-out/compare}
mkdir -p "$out"
printf '| planner | clean successes | all reached | drone-obstacle contacts | drone-drone contacts | mean time to goal [s] | mean path ratio |\n'
printf '|---|---|---|---|---|---|---|\n'
for planner in cma cma-paper astar-intervals straight; do
  # The same world with another default planner type (the file's other planner keys kept).
  variant="$out/$(basename "$world" .yaml).$planner.yaml"
  sed -E "s/^planner: \{type: [a-z-]+/planner: {type: $planner/" "$world" > "$variant"
  for seed in $(seq "$first" "$last"); do
    "$cmasim" run "$variant" --seed "$seed" --force --out "$out/$planner/$seed" > /dev/null
  done
  python3 - "$out/$planner" "$planner" "$first" "$last" <<'PY'
import json, sys
root, planner, first, last = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
clean = reached = do = dd = 0
ttg, ratio = [], []
for seed in range(first, last + 1):
    s = json.load(open(f"{root}/{seed}/summary.json"))
    ok = all(c["success"] for c in s["communities"])
    reached += ok
    c_do = s["collisions"]["drone_obstacle"]
    c_dd = s["collisions"]["drone_drone"]
    do += c_do
    dd += c_dd
    clean += ok and c_do == 0 and c_dd == 0
    for c in s["communities"]:
        ratio.append(c["path_ratio"])
        if c["time_to_goal"] is not None:
            ttg.append(c["time_to_goal"])
n = last - first + 1
mean = lambda v: f"{sum(v) / len(v):.1f}" if v else "–"
print(f"| {planner} | {clean}/{n} | {reached}/{n} | {do} | {dd} | {mean(ttg)} | {sum(ratio) / len(ratio):.3f} |")
PY
done
