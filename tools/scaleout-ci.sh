#!/usr/bin/env bash
# CI: cmasim sweep and cmasim stress run through --backend slurm (a one-node Slurm cluster
# started here from Debian's packages, tools/slurm-local.sh) and --backend parallel (GNU
# parallel), and must equal the local backend bit for bit outside the timing columns. One shard
# of each fails on purpose (CMASIM_TEST_FAIL_SHARD): the report must name it, the command it
# prints must resubmit only that one, and the final merge must be complete. Every daemon is
# stopped by its PID file at the end. Skips, saying why, where the packages cannot be installed.
# Usage: tools/scaleout-ci.sh BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${1:-build}
cmasim=$(realpath "$build/cli/cmasim")
skip() {
  echo "== scale-out: SKIPPED: $*"
  exit 0
}
[[ $(id -u) -eq 0 ]] || skip "installing and starting Slurm needs root"
tools/install-deps.sh --scaleout >/dev/null 2>&1 ||
  skip "cannot install slurmctld slurmd slurm-client munge parallel (tools/install-deps.sh --scaleout)"

work=$(mktemp -d /tmp/cmasim-scaleout.XXXXXX)
chmod 755 "$work"  # munged runs as the munge user and must reach its files below
cleanup() { "$root/tools/slurm-local.sh" stop "$work/slurm" || true; }
trap cleanup EXIT
tools/slurm-local.sh start "$work/slurm"
export SLURM_CONF=$work/slurm/slurm.conf
equal() { "$root/tools/equal-outside-timing.py" "$@"; }

# A 3 x 2 x 4 sweep: planner types x vmax x seeds over a world that runs in a second.
cp tests/sweep/data/tiny.yaml "$work/tiny.yaml"
cat >"$work/spec.yaml" <<'SPEC'
worlds: [tiny.yaml]
grid:
  planner.type: [cma, straight, astar-intervals]
  planner.vmax: [0.6, 1.2]
seeds: [1, 2, 3, 4]
metrics: [success, time_to_goal, path_ratio, contacts]
SPEC

# Runs a backend command that must fail one shard; prints the resubmit command it reported.
failing_then_resubmit() {
  local name=$1 expect=$2
  shift 2
  local log="$work/$name.log" rc=0
  CMASIM_TEST_FAIL_SHARD=$fail_shard "$@" >"$log" 2>&1 || rc=$?
  cat "$log"
  [[ $rc -eq 1 ]] || { echo "FAIL: $name: expected exit 1 with shard $fail_shard failing, got $rc"; exit 1; }
  grep -qF -- "$expect" "$log" || { echo "FAIL: $name: the report does not name $expect"; exit 1; }
  local again
  again=$(sed -n 's/.*\(resubmit only those with\|re-run only those (parallel --resume-failed) with\): //p' "$log" | tail -1)
  [[ -n $again ]] || { echo "FAIL: $name: no resubmit command printed"; exit 1; }
  echo "== $name: resubmitting: $again"
  # The printed line is what a user would paste into their shell.
  bash -c "$again"
}

echo "== scale-out: sweep, local backend (reference)"
"$cmasim" sweep "$work/spec.yaml" --out "$work/sweep-local" --jobs 2 >/dev/null

echo "== scale-out: sweep through Slurm (6 array tasks, task 2 = shard 3 fails on purpose)"
fail_shard=3
failing_then_resubmit sweep-slurm "did not complete their shard: --array=2" \
  "$cmasim" sweep "$work/spec.yaml" --backend slurm --shards 6 --cpus-per-task 1 --array-limit 4 \
  --time 00:10:00 --poll 1 --out "$work/sweep-slurm"
equal sweep "$work/sweep-local/sweep.csv" "$work/sweep-slurm/sweep.csv"

echo "== scale-out: sweep through GNU parallel (4 shards, shard 2 fails on purpose)"
fail_shard=2
failing_then_resubmit sweep-parallel "shards did not complete: 2/4" \
  "$cmasim" sweep "$work/spec.yaml" --backend parallel --shards 4 --jobs 2 --out "$work/sweep-parallel"
equal sweep "$work/sweep-local/sweep.csv" "$work/sweep-parallel/sweep.csv"

echo "== scale-out: stress (20 trials), local backend (reference)"
"$cmasim" stress --trials 20 --seed 1 --out "$work/stress-local" --jobs 2 >/dev/null

echo "== scale-out: stress through Slurm (4 array tasks, task 1 = shard 2 fails on purpose)"
fail_shard=2
failing_then_resubmit stress-slurm "did not complete their shard: --array=1" \
  "$cmasim" stress --trials 20 --seed 1 --backend slurm --shards 4 --poll 1 --out "$work/stress-slurm"
equal stress "$work/stress-local/report.json" "$work/stress-slurm/report.json"

echo "== scale-out: stress through GNU parallel (4 shards, shard 4 fails on purpose)"
fail_shard=4
failing_then_resubmit stress-parallel "shards did not complete: 4/4" \
  "$cmasim" stress --trials 20 --seed 1 --backend parallel --shards 4 --jobs 2 --out "$work/stress-parallel"
equal stress "$work/stress-local/report.json" "$work/stress-parallel/report.json"

echo "== scale-out: hostile names through the live backends (docs/security.md)"
# GNU parallel's replacement strings and sbatch's filename patterns in --out, and shell code in
# --sbatch-arg, are plain bytes: the results land in the folder named, equal, and nothing runs.
# (#SBATCH lines take one word: no spaces, quotes or '#' in a Slurm --out.)
out="$work/sweep-slurm-{}{.}%j%u"
"$cmasim" sweep "$work/spec.yaml" --backend slurm --shards 3 --poll 1 --time 00:10:00 --out "$out" \
  --sbatch-arg="--comment=x \$(touch $work/PWNED) \`touch $work/PWNED\` ; touch $work/PWNED"
equal sweep "$work/sweep-local/sweep.csv" "$out/sweep.csv"
ls "$out/slurm/logs/"*.out >/dev/null || { echo "FAIL: the Slurm logs are not in $out/slurm/logs"; exit 1; }
out="$work/sweep-parallel-{}{/}{#}{=system(\"touch PWNED\")=} 'q' \$(touch PWNED)"
(cd "$work" && "$cmasim" sweep "$work/spec.yaml" --backend parallel --shards 3 --jobs 2 --out "$out")
equal sweep "$work/sweep-local/sweep.csv" "$out/sweep.csv"
if [[ -n "$(find "$work" -name PWNED)" ]]; then
  echo "FAIL: a hostile name ran as code (PWNED exists)"
  exit 1
fi

echo "== scale-out: all backends agree"
