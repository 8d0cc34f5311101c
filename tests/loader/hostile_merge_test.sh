#!/usr/bin/env bash
# `cmasim sweep --merge` and sweep resume against crafted sweep folders (issue 26, items 9-14
# and the merge bullets of "Degraded"; docs/security.md, docs/sweep.md). Each case starts from
# the shard folders of a real 2-run sweep and changes one thing: a shard count of 3e7 or 2e9,
# FIFOs (as sweep.json, a shard file, result.json, a run's file, behind a linked run folder),
# a sparse 10 GB file, missing keys, bad indices, values and hashes, a shard past its size
# bound, type errors, a status with a newline. Every case ends within its timeout, with exit 2
# and `FILE[:LINE:COL]: error:` for bad input, never a raw nlohmann message.
# Usage: hostile_merge_test.sh CMASIM
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=hostile_common.sh
source "$here/hostile_common.sh"

cp "$here/../sweep/data/tiny.yaml" "$work/tiny.yaml"
cat >"$work/s.yaml" <<'EOF'
worlds: [tiny.yaml]
grid: {planner.type: [cma, straight]}
seeds: [1]
EOF
for k in 1 2; do
  "$cmasim" sweep s.yaml --out base --shard "$k/2" --jobs 1 >/dev/null 2>&1 ||
    fail "the sweep's shard $k/2 did not run"
done
py=/usr/bin/python3
# jedit FILE CODE: runs the Python CODE on FILE's JSON as `j`, writes it back (one line).
jedit() {
  "$py" -c 'import json,sys; f=sys.argv[1]; j=json.load(open(f)); exec(sys.argv[2]); open(f,"w").write(json.dumps(j)+"\n")' "$1" "$2"
}
s1=shards/shard-1-of-2.json
h1="$("$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["results"][0]["hash"])' "base/$s1")"
# fresh DIR: a copy of the two shards' folder.
fresh() {
  rm -rf "$1"
  cp -a base "$1"
}

# check CODE NEEDLE ARGS...: cmasim ARGS, killed after 60 s (SIGKILL 5 s after SIGTERM: a
# process blocked in open() on a FIFO ignores SIGTERM); exit code, NEEDLE, no nlohmann text.
out=""
check() {
  local code="$1" needle="$2" rc
  shift 2
  out="$(timeout -k 5 60 "$cmasim" "$@" 2>&1 </dev/null)"
  rc=$?
  if [[ $rc -ne $code ]]; then
    fail "cmasim $* -> exit $rc, expected $code; output: ${out:0:600}"
  elif [[ "$out" != *"$needle"* ]]; then
    fail "cmasim $* -> no '$needle' in: ${out:0:600}"
  elif [[ "$out" == *"json.exception"* ]]; then
    fail "cmasim $* -> a raw nlohmann message: ${out:0:600}"
  fi
}
# merge CODE NEEDLE DIR...: cmasim sweep --merge DIR... --out m (a new folder).
merge() {
  local code="$1" needle="$2"
  shift 2
  rm -rf m
  check "$code" "$needle" sweep --merge "$@" --out m
}

merge 0 "2 of 2 runs merged" base

# --- 9: the shard count is bounded by the sweep's size; the missing list by 20 -------------------
fresh c
jedit "c/$s1" 'j["shard"]["count"]=30000000'
merge 2 "$s1:1:" c
[[ "$out" == *"must be a whole number in [1, 1000000]"* ]] || fail "count 3e7: $out"
jedit "c/$s1" 'j["shard"]["count"]=2000000000'
merge 2 "must be a whole number in [1, 1000000]" c
jedit "c/$s1" 'j["shard"]["count"]=0'
merge 2 "must be a whole number in [1, 1000000]" c
# A legal but huge split: shard 1 of a million (the other 999 999 are counted, 20 listed).
fresh c
rm c/shards/shard-2-of-2.json
jedit "c/$s1" 'j["shard"]["count"]=1000000'
mv "c/$s1" c/shards/shard-1-of-1000000.json
merge 1 "999999 shards missing or unfinished: 2/1000000 3/1000000" c
[[ ${#out} -lt 2000 ]] || fail "the missing shards' list is ${#out} bytes long"
[[ "$out" == *" and 999979 more"* ]] || fail "no count of the shards not listed: ${out:0:600}"
fresh c
mv "c/$s1" c/shards/shard-1-of-30000000.json
merge 2 "not a shard file's name" c

# --- 10: FIFOs never block, links are never copied --------------------------------------------
fresh c
rm c/sweep.json && mkfifo c/sweep.json
merge 2 "c/sweep.json: error: is a FIFO (named pipe), not a file" c
fresh c
rm "c/$s1" && mkfifo "c/$s1"
merge 2 "is a FIFO" c
# A run folder that is a link to a folder holding a FIFO: refused, nothing of it copied ...
fresh c
mkdir evil && mkfifo evil/result.json
rm -rf "c/runs/$h1" && ln -s "$work/evil" "c/runs/$h1"
merge 2 "c/runs/$h1: error: is a symbolic link" c
[[ -e "m/runs/$h1" || -L "m/runs/$h1" ]] && fail "a linked run folder was copied"
# ... and a resume over a FIFO result.json or sweep.json ends (it runs that run again).
fresh r
rm "r/runs/$h1/result.json" && mkfifo "r/runs/$h1/result.json"
check 0 "1 of 1 runs finished (0 found finished)" sweep s.yaml --out r --shard 1/2 --jobs 1
[[ -f "r/runs/$h1/result.json" ]] || fail "resume over a FIFO result.json left no result.json"
rm r/sweep.json && mkfifo r/sweep.json
check 2 "r/sweep.json: error: is a FIFO" sweep s.yaml --out r --shard 1/2 --jobs 1
# A FIFO as a file a run writes: an error, and no partial copy under any name.
fresh c
rm "c/runs/$h1/trajectory.csv" && mkfifo "c/runs/$h1/trajectory.csv"
merge 2 "trajectory.csv: error: is a FIFO" c
ls m/runs 2>/dev/null | grep -q "$h1" && fail "a partial copy of a run folder: $(ls m/runs)"
# Into a folder of its own: the run's folder comes along, and resume reuses every run.
fresh c
merge 0 "2 of 2 runs merged" c
check 0 "(2 found finished)" sweep s.yaml --out m --jobs 1

# --- 11: only the files a run writes, holes kept --------------------------------------------------
fresh c
truncate -s 10G "c/runs/$h1/big.bin"
truncate -s 10G "c/runs/$h1/events.csv"
ln -s /etc/passwd "c/runs/$h1/passwd"
merge 0 "big.bin: warning: is a file that no run writes: not copied" c
[[ "$out" == *"passwd: warning: is a symbolic link that no run writes"* ]] || fail "link: $out"
[[ -e "m/runs/$h1/big.bin" || -e "m/runs/$h1/passwd" ]] && fail "a stray file was copied"
used=$(du -k "m/runs/$h1/events.csv" | cut -f1)
[[ $used -lt 10000 ]] || fail "a sparse 10 GB events.csv takes $used kB once copied"
[[ $(stat -c %s "m/runs/$h1/events.csv") -eq 10737418240 ]] || fail "the copy lost its size"

# --- 12, 13: every key checked, every record against the sweep ------------------------------------
for code in 'del j["shard"]' 'del j["results"][0]["index"]' 'del j["results"][0]["hash"]' \
  'del j["results"][0]["values"]' 'del j["shard"]["index"]'; do
  fresh c
  jedit "c/$s1" "$code"
  merge 2 "$s1:1:" c
  [[ "$out" == *'missing key "'* ]] || fail "$code: no 'missing key': $out"
done
for case in 'j["results"][0]["index"]=1e20|must be a whole number' \
  'j["results"][0]["index"]=-1|must be a whole number' \
  'j["results"][0]["index"]=2|is not a run of shard 1/2' \
  'j["results"][0]["index"]=0.5|must be a whole number' \
  'j["results"][0]["values"]+=["x","y","z"]|"values" has 4 entries' \
  'j["results"][0]["values"]=["astar-intervals"]|is not that of the record' \
  'j["results"][0]["seed"]=7|is not that of the record' \
  'j["results"][0]["status"]="ok\nforged,row"|"status" must be one of' \
  'j["complete"]="yes"|"complete" must be true or false' \
  'j["results"]=j["results"]*2|says it is complete with 2 records' \
  'j["results"][0]["summary"]=[1]|"summary" must be a map or null' \
  'j["fingerprint"]="0123456789abcdef"|not of the sweep of its folder' \
  'j["format"]="x"|not a cmasim sweep shard file'; do
  fresh c
  jedit "c/$s1" "${case%%|*}"
  merge 2 "${case#*|}" c
  [[ "$out" == *"$s1:1:"* ]] || fail "${case%%|*}: not located: $out"
done
fresh c
printf '{"format": "cmasim-sweep-shard-1",\n "results": [1, 2,\n' >"c/$s1"
merge 2 "$s1:3:1: error: not valid JSON" c
fresh c
"$py" -c 'print("[" * 100000)' >"c/$s1"
merge 2 "nested more than 64 deep" c

# --- 14: a shard file is bounded by its sweep's size before it is read ----------------------------
fresh c
truncate -s 300M "c/$s1"
merge 2 "more than the 83886080 allowed" c
fresh c
jedit "c/$s1" 'j["results"][0]["summary"]={"x": "y" * 70000000}'
merge 2 "record 0 is 70000" c
[[ "$out" == *"more than the 67108864 a run's record may take"* ]] || fail "a 70 MB record: $out"
fresh c
truncate -s 300M c/sweep.json
merge 2 "more than the 16777216 allowed" c
finish
