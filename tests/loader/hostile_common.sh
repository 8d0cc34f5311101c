# Sourced by the hostile-input scripts (cli_hostile_test.sh and hostile_*_test.sh): a scratch
# directory removed on exit, the CLI under test, the section filter, and the checks.
# The sourcing script sets `here` (its own folder) before sourcing.
set -uo pipefail
cmasim="$1"
section="${2:-all}"
want() { [[ "$section" == all || "$section" == "$1" ]]; }
root="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d /tmp/cmasim-cli-hostile.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect CODE NEEDLE -- ARGS...: runs cmasim ARGS (30 s at most), checks the exit code and that
# stderr (or stdout) contains NEEDLE.
expect() {
  local code="$1" needle="$2"
  shift 3
  local out rc
  out="$(timeout 60 "$cmasim" "$@" 2>&1 </dev/null)"
  rc=$?
  if [[ $rc -ne $code ]]; then
    fail "cmasim $* -> exit $rc, expected $code; output: ${out:0:400}"
  elif [[ -n "$needle" && "$out" != *"$needle"* ]]; then
    fail "cmasim $* -> no '$needle' in: ${out:0:400}"
  fi
}

# finish: prints the verdict and exits 1 if any check failed.
finish() {
  if [[ $failures -gt 0 ]]; then
    echo "$failures hostile-input check(s) failed ($section)" >&2
    exit 1
  fi
  echo "hostile-input checks passed ($section)"
}
