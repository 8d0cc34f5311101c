#!/usr/bin/env bash
# The scale-out backends against hostile paths and options (issue 26, docs/security.md):
#  - GNU parallel never sees a user path as a template: every replacement string ({}, {/},
#    {#}, {=perl=}, ...) in --out and in the spec's path reaches cmasim literally, for sweep and
#    stress, and no Perl runs;
#  - --shards is bounded before any work, and no per-shard argument is passed on a command line;
#  - a control character in --sbatch-arg, --partition or --time is refused (exit 2, naming it)
#    before anything is written or submitted, and the job script's lines stay what they are;
#  - the "merge the shards with" hint is one shell command that merges the folder it names;
#  - a planted OUT/parallel link is bad input (exit 2), nothing is written through it.
# Slurm runs without a cluster here: stand-in sbatch and squeue on PATH record what they were
# given. The live one-node cluster is tools/scaleout-ci.sh's.
# Usage: hostile_backends_test.sh CMASIM [SECTION]; SECTION: parallel, shards, slurm, hint,
# links (default: all of them); ctest runs each as its own test.
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=hostile_common.sh
source "$here/hostile_common.sh"

# A sweep of two runs of a world that runs in about a second, in folder $1.
make_spec() {
  mkdir -p "$1"
  cp "$here/../sweep/data/tiny.yaml" "$1/tiny.yaml"
  printf 'worlds: [tiny.yaml]\nseeds: [1, 2]\nmetrics: [success]\n' >"$1/spec.yaml"
}
make_spec "$work/plain"
spec="$work/plain/spec.yaml"

# Nothing named PWNED may appear anywhere (the Perl payload touches it in the job's folder).
pwned() {
  [[ -z "$(find "$work" -name PWNED)" ]] || fail "$1: a user string ran as code (PWNED exists)"
  find "$work" -name PWNED -delete
}

# GNU parallel's replacement strings, and Perl expressions in them (docs of parallel(1)).
strings=('{}' '{.}' '{/}' '{//}' '{/.}' '{#}' '{%}' '{1}' '{2}' '{==}' '{+/}' '{+.}' '{..}'
  '{...}' '{=system("touch PWNED")=}' '{= $_="" =}' '{=$_="gone"=}')

if want parallel; then
  if ! command -v parallel >/dev/null; then
    fail "GNU parallel is not installed (tools/install-deps.sh installs it)"
  else
    i=0
    for s in "${strings[@]}"; do
      i=$((i + 1))
      # The same string in the spec's folder and in --out; a sweep of 2 shards.
      make_spec "$work/s$i$s"
      out="$work/o$i$s"
      (cd "$work" && timeout 120 "$cmasim" sweep "$work/s$i$s/spec.yaml" --backend parallel \
        --shards 2 --jobs 2 --out "$out" >"$work/log" 2>&1) ||
        fail "sweep --out 'o$i$s' (parallel) failed: $(head -c 600 "$work/log")"
      [[ -f "$out/sweep.csv" && -f "$out/shards/shard-1-of-2.json" &&
        -f "$out/shards/shard-2-of-2.json" ]] ||
        fail "sweep --out 'o$i$s' (parallel): the results are not in the folder named"
      pwned "sweep 'o$i$s'"
    done
    # Every folder is one this test made: none named after an expansion (o1/2, ...).
    extra="$(cd "$work" && ls -A | grep -v -e '^o[0-9]' -e '^s[0-9]' -e '^plain$' -e '^log$')"
    [[ -z "$extra" ]] || fail "parallel created folders of its own: $extra"
    # Stress: every string at once in --out (one shard, one trial: a trial takes seconds).
    all="$(printf '%s' "${strings[@]}")"
    out="$work/stress$all"
    (cd "$work" && timeout 300 "$cmasim" stress --trials 2 --backend parallel --shards 2 \
      --jobs 2 --out "$out" >"$work/log" 2>&1) ||
      fail "stress --out 'stress$all' (parallel) failed: $(head -c 600 "$work/log")"
    [[ -f "$out/report.json" && -f "$out/shards/shard-2-of-2/report.json" ]] ||
      fail "stress (parallel): the report is not in the folder named"
    pwned "stress"
    # The job file holds every path literally, each record a command for /bin/sh.
    [[ "$(tr -cd '\0' <"$out/parallel/jobs" | wc -c)" -eq 2 ]] ||
      fail "stress (parallel): the job file does not hold one record per shard"
  fi
fi

# Stand-ins for parallel, sbatch and squeue: they record their argv (one per line) and stdin.
bin="$work/bin"
mkdir -p "$bin"
cat >"$bin/parallel" <<'EOF'
#!/bin/sh
printf '%s\n' "$@" >"$FAKE_LOG/parallel.argv"
cat >"$FAKE_LOG/parallel.stdin"
EOF
cat >"$bin/sbatch" <<'EOF'
#!/bin/sh
printf '%s\n' "$@" >>"$FAKE_LOG/sbatch.argv"
echo 4711
EOF
printf '#!/bin/sh\nexit 0\n' >"$bin/squeue"
chmod +x "$bin/parallel" "$bin/sbatch" "$bin/squeue"
fake() { PATH="$bin:$PATH" FAKE_LOG="$work/fake" "$@"; }
mkdir -p "$work/fake"

if want shards; then
  # The bound comes first: no spec check, no 8 s of work, no "Argument list too long".
  for backend in parallel slurm local; do
    start=$SECONDS
    expect 2 "10000" -- sweep "$spec" --backend "$backend" --shards 1000000 --out "$work/b1"
    expect 2 "10000" -- stress --trials 5 --backend "$backend" --shards 10001 --out "$work/b2"
    ((SECONDS - start < 20)) || fail "--shards 1000000 ($backend) was not refused up front"
  done
  # 10000 shards (the bound): parallel's command line does not grow with the shards; the job
  # file, on its stdin, holds one record per shard.
  rm -f "$work/fake/parallel."*
  fake timeout 300 "$cmasim" sweep "$spec" --backend parallel --shards 10000 --out "$work/big" \
    >/dev/null 2>"$work/log"
  [[ $? -eq 1 ]] || fail "sweep --shards 10000 with a parallel that runs nothing: expected exit 1"
  grep -q "10000 of 10000 shards did not complete" "$work/log" ||
    fail "sweep --shards 10000: the missing shards are not reported: $(head -c 300 "$work/log")"
  args="$(wc -l <"$work/fake/parallel.argv" 2>/dev/null || echo 0)"
  ((args > 0 && args < 30)) || fail "parallel got $args arguments for 10000 shards"
  records="$(tr -cd '\0' <"$work/fake/parallel.stdin" | wc -c)"
  [[ "$records" -eq 10000 ]] || fail "parallel's input holds $records records, not 10000"
  grep -qz -- '--shard 10000/10000$' "$work/fake/parallel.stdin" ||
    fail "the job file does not end with shard 10000/10000"
  # Slurm: the array is one range, and the stress merge job names its shards by N (10000
  # folders listed on its exec line could pass ARG_MAX).
  rm -f "$work/fake/sbatch.argv"
  fake expect 0 "submitted array job" -- stress --trials 5 --backend slurm --shards 10000 \
    --no-wait --out "$work/bigs"
  grep -qx -- "--array=0-9999" "$work/fake/sbatch.argv" 2>/dev/null ||
    fail "stress --shards 10000: sbatch did not get --array=0-9999"
  merge="$work/bigs/slurm/merge.sbatch"
  [[ -f "$merge" && "$(wc -c <"$merge")" -lt 2000 ]] ||
    fail "stress --shards 10000: merge.sbatch lists the shards ($(wc -c <"$merge" 2>/dev/null) bytes)"
  grep -q -- "--shards 10000 --merge-shards" "$merge" ||
    fail "stress --shards 10000: the merge job does not merge by --shards"
  expect 2 "--merge-shards needs --shards" -- stress --merge-shards --out "$work/bigs"
  # What the merge job runs merges the shards it names.
  for k in 1 2; do
    "$cmasim" stress --trials 2 --shard $k/2 --shard-subdir --jobs 1 --out "$work/ms" \
      >/dev/null 2>&1 || fail "stress --shard $k/2 --shard-subdir failed"
  done
  expect 0 "2 trials" -- stress --out "$work/ms" --shards 2 --merge-shards --force
fi

if want slurm; then
  # A newline would end the script's comment line: the rest would run in every array task.
  for opt in --sbatch-arg --partition --time; do
    rm -rf "$work/sl" "$work/fake/sbatch.argv"
    fake expect 2 "$opt" -- sweep "$spec" --backend slurm --out "$work/sl" --no-wait \
      "$opt=--comment=x"$'\n'"touch $work/PWNED"
    fake expect 2 "$opt" -- stress --trials 2 --backend slurm --out "$work/sl" --no-wait \
      "$opt=x"$'\t\e[2Jy'
    [[ ! -e "$work/fake/sbatch.argv" ]] || fail "$opt with a newline: sbatch was called"
    [[ ! -e "$work/sl/slurm/array.sbatch" ]] || fail "$opt with a newline: a script was written"
  done
  # Quotes, $( ) and backquotes are ordinary bytes: passed to sbatch as one argument, and the
  # script is still a shebang, #SBATCH lines, comments and one exec line.
  weird="--comment=it's \$(touch $work/PWNED) \`touch $work/PWNED\` ; touch $work/PWNED"
  rm -rf "$work/sl" "$work/fake/sbatch.argv"
  fake expect 0 "submitted array job 4711" -- sweep "$spec" --backend slurm --out "$work/sl" \
    --no-wait --sbatch-arg="$weird"
  script="$work/sl/slurm/array.sbatch"
  if [[ -f "$script" ]]; then
    bad="$(grep -v -e '^#' -e '^exec ' "$script")"
    [[ -z "$bad" ]] || fail "array.sbatch has lines that are not comments or the exec: $bad"
    [[ "$(grep -c '^exec ' "$script")" -eq 1 ]] || fail "array.sbatch has more than one exec"
    bash -n "$script" || fail "array.sbatch is not valid bash"
  else
    fail "no array.sbatch written"
  fi
  grep -qxF -- "$weird" "$work/fake/sbatch.argv" 2>/dev/null ||
    fail "sbatch did not get --sbatch-arg as one argument"
  pwned "slurm"
fi

if want hint; then
  # A local shard prints the merge command; pasted into a shell, it must merge exactly OUT.
  out="$work/h b'c\"d \$(touch $work/PWNED) \`touch $work/PWNED\`;x"
  "$cmasim" sweep "$spec" --shard 1/2 --jobs 1 --out "$out" >"$work/log" 2>&1 ||
    fail "sweep --shard 1/2 failed: $(head -c 300 "$work/log")"
  hint="$(sed -n 's/.*merge the shards with: //p' "$work/log")"
  ln -sf "$cmasim" "$bin/cmasim"
  # Shard 2 is missing: the merge exits 1 and says so, in OUT.
  (cd "$work" && PATH="$bin:$PATH" bash -c "$hint" >"$work/log2" 2>&1)
  rc=$?
  [[ $rc -eq 1 ]] || fail "the printed merge command exited $rc, not 1: $hint: $(head -c 300 "$work/log2")"
  grep -q "unfinished: 2/2" "$work/log2" || fail "the merge of '$hint' does not report shard 2"
  [[ -f "$out/sweep.partial.md" ]] || fail "the merge of '$hint' did not write into OUT"
  pwned "the merge hint"
  [[ "$(cd "$work" && ls -A | grep -c '^h ')" -eq 1 ]] || fail "the merge hint made other folders"
fi

if want links; then
  # A planted OUT/parallel link: bad input, nothing written through it.
  mkdir -p "$work/pl" "$work/elsewhere"
  ln -s "$work/elsewhere" "$work/pl/parallel"
  fake expect 2 "parallel" -- sweep "$spec" --backend parallel --shards 2 --out "$work/pl"
  [[ -z "$(ls -A "$work/elsewhere")" ]] || fail "the parallel backend wrote through OUT/parallel"
fi

finish
