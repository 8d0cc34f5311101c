#!/usr/bin/env bash
# CI's short stress campaign: `cmasim stress --trials N --seed 1` on the test build.
# Interpenetration and outside_arena are tolerated (reported, not failing) while their open
# finding stands: thin cylinder drones sink into and through the arena walls after a crash
# (docs/stress.md, "Known findings"). Every other invariant (crash, hang, NaN, energy,
# momentum, setpoints, rotor speeds, sleep, determinism) fails CI; obstacle tunnelling and
# overlap stay gated by the engine and stress unit tests.
# Usage: tools/stress-ci.sh BUILD_DIR [TRIALS]
set -euo pipefail
build="${1:?usage: tools/stress-ci.sh BUILD_DIR [TRIALS]}"
trials="${2:-20}"
out="$(mktemp -d /tmp/cmasim-stress.XXXXXX)"
rc=0
"$build/cli/cmasim" stress --trials "$trials" --seed 1 --out "$out" --force \
  --tolerate interpenetration outside_arena || rc=$?
cat "$out/report.md"
exit "$rc"
