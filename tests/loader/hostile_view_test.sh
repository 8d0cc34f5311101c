#!/usr/bin/env bash
# `cmasim view` against hostile run folders (issue 26, item 15 and its "Degraded" bullets;
# docs/replay.md, docs/security.md): every input is bounded by size before it is read and the
# page by its numbers (huge files are sparse, made with truncate, so this stays fast); links and
# FIFOs are named for what they are, never followed or opened; scene.json is checked against its
# schema (types, ranges, references), every problem FILE:LINE:COL, all at once; CSV values are
# bounded; names with control bytes never reach the terminal raw.
# Usage: hostile_view_test.sh CMASIM. With CMASIM_CHECK_RSS=1 (ctest, but not under the
# sanitizers) the peak memory of the big inputs is measured too, with /usr/bin/time.
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=hostile_common.sh
source "$here/hostile_common.sh"
rss_checks="${CMASIM_CHECK_RSS:-0}"

# A real run to tamper with: one drone, one sphere, 0.3 s.
"$cmasim" run "$here/../data/tiny_render.yaml" --out "$work/run" >/dev/null 2>&1 ||
  fail "the tiny world did not run"
fresh() {  # fresh NAME: a copy of the run to tamper with, in $work/NAME
  rm -rf "${work:?}/$1"
  cp -r "$work/run" "$work/$1"
}
fresh good
expect 0 "1 drones, 1 obstacles" -- view "$work/good"
expect 2 "--rate: must be a number in [1, 1000] Hz, got 'nan'" -- view --rate nan "$work/good"
expect 2 "--rate: must be in [1, 1000] Hz, got 0.5" -- view --rate 0.5 "$work/good"

# within_bounds LIMIT_MB LIMIT_S -- ARGS: cmasim ARGS exits 2 within LIMIT_S s and LIMIT_MB of
# peak memory (not checked under the sanitizers, whose shadow memory is counted).
within_bounds() {
  local mb="$1" s="$2"
  shift 3
  local start end kb
  start=$(date +%s)
  if [[ "$rss_checks" == 1 && -x /usr/bin/time ]]; then
    kb=$(/usr/bin/time -f '%M' timeout 60 "$cmasim" "$@" 2>&1 >/dev/null </dev/null | tail -1)
    [[ "$kb" =~ ^[0-9]+$ ]] || kb=0
    ((kb <= mb * 1024)) || fail "cmasim $*: $((kb / 1024)) MB of peak memory, more than $mb MB"
  fi
  end=$(date +%s)
  ((end - start <= s)) || fail "cmasim $*: $((end - start)) s, more than $s s"
}

# --- Item 15: every input bounded by size before it is read ----------------------------------
fresh big_events
truncate -s 1260M "$work/big_events/events.csv"
expect 2 "events.csv: error: is 1321205760 bytes, more than the" -- view "$work/big_events"
within_bounds 200 10 -- view "$work/big_events"
[[ -e "$work/big_events/replay.html" ]] && fail "view wrote a page of a 1.26 GB events.csv"
fresh big_obstacles
truncate -s 9G "$work/big_obstacles/obstacles.csv"
expect 2 "obstacles.csv: error: is 9663676416 bytes, more than the" -- view "$work/big_obstacles"
fresh big_scene
truncate -s 300M "$work/big_scene/scene.json"
expect 2 "scene.json: error: is 314572800 bytes, more than the" -- view "$work/big_scene"
within_bounds 200 10 -- view "$work/big_scene"
# A 40 MB scene.json of 20 million values (issue 26: a 200 MB one took 4.5 GB): refused when it
# passes the bound on values, in bounded memory.
fresh many_values
{
  printf '{"meshes":[{"vertices":['
  yes '0,' | head -n 20000000 | tr -d '\n'
  printf '0]}]}\n'
} >"$work/many_values/scene.json"
expect 2 "values: more than a replay page holds" -- view "$work/many_values"
within_bounds 400 60 -- view "$work/many_values"
# Contacts are never dropped: more than the page holds is refused, with the file named.
fresh many_contacts
{
  echo "t,kind,a,b"
  yes '0.100000000,drone-arena,0,-1' | head -n 2100000
} >"$work/many_contacts/events.csv"
expect 2 "contacts: more than the page's budget of numbers holds" -- view "$work/many_contacts"
within_bounds 300 60 -- view "$work/many_contacts"
# One endless line of NUL bytes (a sparse trajectory.csv) costs no memory.
fresh nul_line
: >"$work/nul_line/trajectory.csv"
truncate -s 100M "$work/nul_line/trajectory.csv"
expect 2 "trajectory.csv:1:1: error: a line longer than 65536 bytes" -- view "$work/nul_line"
within_bounds 200 20 -- view "$work/nul_line"

# --- Type errors: exit 2 with FILE:LINE:COL, never json.exception ------------------------------
edit_scene() {  # edit_scene NAME SED: a copy of the run whose scene.json went through sed
  fresh "$1"
  sed -i -e "$2" "$work/$1/scene.json"
}
edit_scene color_string 's/"color":\[[^]]*\]/"color":"red"/'
expect 2 "scene.json:1:" -- view "$work/color_string"
expect 2 "communities[0].color: expected a list, got a string" -- view "$work/color_string"
out="$("$cmasim" view "$work/color_string" 2>&1)"
[[ "$out" == *json.exception* ]] && fail "view printed nlohmann's exception text: $out"
edit_scene seed_string 's/"seed":[0-9]*/"seed":"x"/'
expect 2 "seed: expected an integer, got a string" -- view "$work/seed_string"
edit_scene not_json 's/"arena"/arena/'
expect 2 "scene.json:1:2: error: not valid JSON" -- view "$work/not_json"
edit_scene truncated 's/.\{20\}$//'
expect 2 "truncated?" -- view "$work/truncated"

# --- Crafted scene.json values that left a blank page ------------------------------------------
edit_scene community_99 's/"community":0/"community":99/'
expect 2 "drones[0].community: community 99 does not exist (1 communities)" -- view "$work/community_99"
edit_scene box_no_size 's/"radius":0.2,"shape":"sphere"/"shape":"box"/'
expect 2 "obstacles[0]: a box needs 'size'" -- view "$work/box_no_size"
edit_scene arena_1e9 's/"size":\[4.0,/"size":[1e9,/'
expect 2 "arena.size[0]: is 1e+09, outside (0, 1e+06]" -- view "$work/arena_1e9"
edit_scene unknown_key 's/"duration"/"duration_typo":1,"duration"/'
expect 2 "unknown key 'duration_typo'" -- view "$work/unknown_key"
edit_scene missing_key 's/"record_rate":[0-9.e+]*,//'
expect 2 "missing key 'record_rate'" -- view "$work/missing_key"
edit_scene bad_triangle 's/"triangles":\[0,/"triangles":[9999,/'
expect 2 "does not exist (" -- view "$work/bad_triangle"
# All at once: three problems, three lines.
edit_scene three 's/"community":0/"community":99/; s/"size":\[4.0,/"size":[-4,/; s/"static":[a-z]*/"static":1/'
n=$("$cmasim" view "$work/three" 2>&1 | grep -c 'scene.json:1:[0-9]*: error: ')
[[ "$n" -eq 3 ]] || fail "view reported $n of the 3 problems of a scene.json"

# --- CSV values: bounded, located --------------------------------------------------------------
edit_csv() {  # edit_csv NAME FILE SED
  fresh "$1"
  sed -i -e "$3" "$work/$1/$2"
}
edit_csv x_1e308 trajectory.csv '3s/^\([^,]*,[^,]*,[^,]*\),[^,]*/\1,1e308/'
expect 2 "trajectory.csv:3:" -- view "$work/x_1e308"
expect 2 "column 'x' is 1e308, outside [-1e+07, 1e+07]" -- view "$work/x_1e308"
edit_csv q_1e308 obstacles.csv '2s/^\(\([^,]*,\)\{8\}\)[^,]*/\11e308/'
expect 2 "obstacles.csv:2:" -- view "$work/q_1e308"
edit_csv t_1e308 events.csv '$a1e308,drone-arena,0,-1'
expect 2 "events.csv:2:1: error: column 't' is 1e308" -- view "$work/t_1e308"
edit_csv event_index events.csv '$a0.1,drone-obstacle,0,7'
expect 2 "events.csv:2:" -- view "$work/event_index"
expect 2 "column 'b' is 7, outside [0, 0]" -- view "$work/event_index"
fresh empty_trajectory
: >"$work/empty_trajectory/trajectory.csv"
expect 2 "trajectory.csv:1:1: error: empty file (no header line)" -- view "$work/empty_trajectory"

# --- Links and FIFOs in place of the inputs: named, never followed, never opened -------------
fresh linked
echo "t,kind,a,b" >"$work/elsewhere.csv"
rm "$work/linked/events.csv"
ln -s "$work/elsewhere.csv" "$work/linked/events.csv"
expect 2 "events.csv: error: is a symbolic link" -- view "$work/linked"
fresh fifo
rm "$work/fifo/obstacles.csv"
mkfifo "$work/fifo/obstacles.csv"
expect 2 "obstacles.csv: error: is a FIFO" -- view "$work/fifo"
fresh fifo_scene
rm "$work/fifo_scene/scene.json"
mkfifo "$work/fifo_scene/scene.json"
expect 2 "scene.json: error: is a FIFO" -- view "$work/fifo_scene"
fresh fifo_summary
rm "$work/fifo_summary/summary.json"
mkfifo "$work/fifo_summary/summary.json"
expect 2 "summary.json: error: is a FIFO" -- view "$work/fifo_summary"
fresh dir_events
rm "$work/dir_events/events.csv"
mkdir "$work/dir_events/events.csv"
expect 2 "events.csv: error: is a directory" -- view "$work/dir_events"

# --- Names with control bytes (whatever run writes): the page holds them escaped --------------
fresh names
esc=$'\e'
sed -i -e "s/\"name\":\"a\"/\"name\":\"x\\\\ny\\\\u0000z\\\\u001b[31m\"/" "$work/names/scene.json"
sed -i -e "2,\$s/^\([^,]*,[^,]*\),a,/\1,\"x\ny${esc}[31m\"\"q\",/" "$work/names/trajectory.csv"
out="$("$cmasim" view "$work/names" 2>&1)"
rc=$?
[[ $rc -eq 0 ]] || fail "view of a run with control bytes in a name: exit $rc: ${out:0:300}"
[[ "$out" == *"$esc"* ]] && fail "view printed an ESC byte to the terminal"
grep -q 'u001b\[31m' "$work/names/replay.html" || fail "the page does not hold the name escaped"
# A problem in such a file shows the bytes as \xNN, never raw.
sed -i -e '3s/^[^,]*,/1e308,/' "$work/names/trajectory.csv"
out="$("$cmasim" view "$work/names" 2>&1)"
[[ "$out" == *"$esc"* ]] && fail "a problem printed an ESC byte to the terminal"
expect 2 "trajectory.csv:" -- view "$work/names"

finish
