#!/usr/bin/env bash
# Runs sweeps/planners.yaml and writes its overview table into README.md between the
# <!-- planner-table:begin --> and <!-- planner-table:end --> markers (resume applies: runs
# already finished in the output directory for the same planners and world are kept).
# Usage: tools/planner-table.sh [BUILD_DIR] [OUT_DIR]   (defaults: build, out/sweeps/planners)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/sweeps/planners}
rc=0
"$build/cli/cmasim" sweep sweeps/planners.yaml --out "$out" --force || rc=$?
[[ -f $out/sweep.md ]] || { echo "planner-table: the sweep did not complete (exit $rc)" >&2; exit 1; }
# The overview table: the lines from the one after "## Overview" up to the next blank line.
table=$(awk '/^## Overview/ {on = 1; next} on && /^\|/ {print; got = 1; next} got && !/^\|/ {exit}' "$out/sweep.md")
awk -v table="$table" '
  /<!-- planner-table:begin -->/ {print; print table; skip = 1; next}
  /<!-- planner-table:end -->/ {skip = 0}
  !skip {print}' README.md >README.md.tmp
mv README.md.tmp README.md
echo "planner-table: README.md updated from $out/sweep.md"
exit "$rc"
