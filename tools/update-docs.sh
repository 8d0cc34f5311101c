#!/usr/bin/env bash
# Regenerates the generated parts of the docs from the code: the planner-key table of
# docs/world-format.md (from planner::planner_params()). Usage: tools/update-docs.sh [BUILD_DIR]
# The tests (planner_tests Docs.*) fail until the docs match.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target planner_param_table >/dev/null
table=$("$build/tests/planner/planner_param_table")
begin='<!-- planner-table: generated from planner_params() -->'
end='<!-- end planner-table -->'
grep -qF "$begin" docs/world-format.md || { echo "no '$begin' in docs/world-format.md" >&2; exit 1; }
TABLE="$table" awk -v b="$begin" -v e="$end" '
  $0 == b { print; print ENVIRON["TABLE"]; skip = 1; next }
  index($0, e) == 1 { skip = 0 }
  !skip { print }' docs/world-format.md >docs/world-format.md.new
mv docs/world-format.md.new docs/world-format.md
echo "docs/world-format.md: planner table regenerated"
