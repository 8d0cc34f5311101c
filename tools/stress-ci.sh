#!/usr/bin/env bash
# CI's short stress campaign: `cmasim stress --trials N --seed 1` on the test build.
# Any invariant violation, crash or hang fails CI (exit 1); docs/stress.md lists what the full
# 200-trial campaign still finds.
# Usage: tools/stress-ci.sh BUILD_DIR [TRIALS]
set -euo pipefail
build="${1:?usage: tools/stress-ci.sh BUILD_DIR [TRIALS]}"
trials="${2:-20}"
out="$(mktemp -d /tmp/cmasim-stress.XXXXXX)"
rc=0
"$build/cli/cmasim" stress --trials "$trials" --seed 1 --out "$out" --force || rc=$?
cat "$out/report.md"
exit "$rc"
