#!/usr/bin/env bash
# Hostile output folders (issue 26, category "outputs"; promises of docs/security.md): an --out
# that is a link is refused however the path ends ("L/", "L/.", "L//", "x/../L", "L/sub/.."),
# by every command that writes, with exit 2 and before anything is written; nothing is created
# or removed through a link planted inside --out (slurm/, parallel/, shards/, models/); the link
# targets' own files survive, with and without --force.
# Usage: hostile_outputs_test.sh CMASIM [SECTION]. SECTION is one of out, inside, backends
# (default: all of them).
here="$(cd "$(dirname "$0")" && pwd)"  # before any cd: the shared test data lies beside
# shellcheck source=hostile_common.sh
source "$here/hostile_common.sh"

tiny="$work/tiny.yaml"
cp "$here/../data/tiny_render.yaml" "$tiny"
printf 'worlds: [%s]\nseeds: [1]\nmetrics: [success]\n' "$tiny" >"$work/spec.yaml"
printf 'type octile\nheight 4\nwidth 4\nmap\n....\n....\n....\n....\n' >"$work/m.map"
printf 'version 1\n0\tm.map\t4\t4\t0\t0\t3\t3\t4.24264069\n' >"$work/m.scen"
vmap=(--map "$work/m.map" --scen "$work/m.scen" --no-cma)

# plant DIR: DIR holds files cmasim never wrote, where a run, a render, a sweep and a stress
# campaign would write or remove theirs.
plant() {
  mkdir -p "$1/tum" "$1/frames/overview" "$1/runs/keep" "$1/shards" "$1/logs"
  for f in keep.txt tum/keep.txt frames/overview/000001.png runs/keep/result.json \
    shards/shard-1-of-1.json logs/keep.out; do
    echo "not cmasim's" >"$1/$f"
  done
}
# untouched DIR WHAT: DIR holds exactly what plant put there, unchanged.
untouched() {
  local listing
  listing="$(cd "$1" && find . -mindepth 1 | LC_ALL=C sort | tr '\n' ' ')"
  local want="./frames ./frames/overview ./frames/overview/000001.png ./keep.txt ./logs ./logs/keep.out ./runs ./runs/keep ./runs/keep/result.json ./shards ./shards/shard-1-of-1.json ./tum ./tum/keep.txt "
  if [[ "$listing" != "$want" ]]; then
    fail "$2: the link's target changed: $listing"
    return
  fi
  for f in keep.txt tum/keep.txt frames/overview/000001.png runs/keep/result.json \
    shards/shard-1-of-1.json logs/keep.out; do
    [[ "$(cat "$1/$f")" == "not cmasim's" ]] || fail "$2: $f in the link's target was rewritten"
  done
}

# --- --out is a link, however the path is written ----------------------------------------------
if want out; then
target="$work/target"
plant "$target"
ln -s target "$work/L"
mkdir -p "$work/real"
forms=("$work/L" "$work/L/" "$work/L/." "$work/L//" "$work/L/./" "$work/real/../L"
  "$work/L/sub/..")
for out in "${forms[@]}"; do
  for force in "" --force; do
    expect 2 "symbolic link" -- run "$tiny" $force --tum --frames --out "$out"
    expect 2 "symbolic link" -- render "$tiny" $force --out "$out"
    expect 2 "symbolic link" -- stress --trials 1 --jobs 1 $force --out "$out"
    expect 2 "symbolic link" -- sweep "$work/spec.yaml" --jobs 1 $force --out "$out"
  done
  expect 2 "symbolic link" -- render "$tiny" --at 0.1 --out "$out/still.png"
  expect 2 "symbolic link" -- verify "${vmap[@]}" --out "$out"
  expect 2 "symbolic link" -- stress --replay "$tiny" --jobs 1 --out "$out"
  untouched "$target" "--out $out"
done
[[ -e "$work/L/sub" ]] && fail "a folder was created through the link (L/sub/..)"
# The same through the merge commands: a merged sweep or campaign goes nowhere through a link.
"$cmasim" sweep "$work/spec.yaml" --jobs 1 --out "$work/sw" >/dev/null 2>&1 || fail "sweep for merge"
"$cmasim" stress --trials 2 --jobs 1 --shard 1/1 --shard-subdir --out "$work/st" >/dev/null 2>&1 ||
  fail "stress shard for merge"
for out in "$work/L/" "$work/L/."; do
  expect 2 "symbolic link" -- sweep --merge "$work/sw" --out "$out"
  expect 2 "symbolic link" -- stress --merge "$work/st/shards/shard-1-of-1" --force --out "$out"
done
untouched "$target" "--merge --out L/"
# view DIR writes DIR/replay.html: a linked run folder is refused, the run there untouched.
"$cmasim" run "$tiny" --out "$work/run_target" >/dev/null 2>&1 || fail "run for view"
ln -s run_target "$work/Lrun"
for dir in "$work/Lrun" "$work/Lrun/" "$work/Lrun/." "$work/real/../Lrun"; do
  expect 2 "symbolic link" -- view "$dir"
done
[[ -e "$work/run_target/replay.html" ]] && fail "view wrote replay.html through a linked folder"
# A folder on the way to --out may be a link (the user's choice of place, as /tmp can be).
expect 0 "" -- run "$tiny" --out "$work/L/fresh/"
[[ -f "$work/target/fresh/summary.json" ]] || fail "run --out L/fresh/: no summary in the target"
rm -rf "$work/target/fresh"
# ... but ".." never climbs out of a link: L/.. is the target's parent for the kernel.
expect 2 "climbs out of the symbolic link" -- run "$tiny" --out "$work/L/../escaped"
[[ -e "$work/escaped" ]] && fail "run --out L/../escaped created a folder"
fi

# --- Links planted inside --out: no folder is created, no file written through them -----------
if want inside; then
target="$work/target_in"
plant "$target"
# stress shards: OUT/shards, and OUT/shards/shard-K-of-N, as a link.
d="$work/in_shards"
mkdir -p "$d"
ln -s "$target" "$d/shards"
expect 2 "not a directory" -- stress --trials 1 --jobs 1 --shard 1/1 --shard-subdir --out "$d"
d="$work/in_shard"
mkdir -p "$d/shards"
ln -s "$target" "$d/shards/shard-1-of-1"
expect 2 "not a directory" -- stress --trials 1 --jobs 1 --shard 1/1 --shard-subdir --out "$d"
# stress --merge: a models/ link in --out is refused; a shard's fail file that is a link (to a
# secret) is not copied.
echo "secret" >"$work/secret"
"$cmasim" stress --trials 2 --jobs 1 --shard 1/1 --shard-subdir --out "$work/st_in" >/dev/null 2>&1 ||
  fail "stress shard for merge"
shard="$work/st_in/shards/shard-1-of-1"
ln -s "$work/secret" "$shard/fail_planted.yaml"
mkdir -p "$shard/models/meshes"
echo "o mesh" >"$shard/models/meshes/crate.obj"
ln -s "$work/secret" "$shard/models/meshes/planted.obj"
expect 0 "" -- stress --merge "$shard" --out "$work/merged"
[[ -e "$work/merged/fail_planted.yaml" ]] && fail "stress --merge copied a fail file that is a link"
[[ -e "$work/merged/models/meshes/planted.obj" ]] && fail "stress --merge copied a mesh link"
[[ -f "$work/merged/models/meshes/crate.obj" ]] || fail "stress --merge did not copy models/"
d="$work/in_models"
mkdir -p "$d"
ln -s "$target" "$d/models"
expect 2 "not a directory" -- stress --merge "$shard" --out "$d"
untouched "$target" "links inside --out"
fi

# --- The backends' folders: OUT/slurm and OUT/parallel as links -------------------------------
if want backends; then
target="$work/target_b"
plant "$target"
# Stand-ins for sbatch, squeue and GNU parallel: the folders are checked before any is run.
mkdir -p "$work/bin"
printf '#!/bin/sh\necho 4242\n' >"$work/bin/sbatch"
printf '#!/bin/sh\nexit 0\n' >"$work/bin/squeue"
printf '#!/bin/sh\nexit 0\n' >"$work/bin/parallel"
chmod +x "$work/bin/sbatch" "$work/bin/squeue" "$work/bin/parallel"
export PATH="$work/bin:$PATH"
for cmd in sweep stress; do
  if [[ $cmd == sweep ]]; then args=(sweep "$work/spec.yaml"); else args=(stress --trials 2); fi
  d="$work/b_${cmd}_slurm"
  mkdir -p "$d"
  ln -s "$target" "$d/slurm"
  expect 2 "not a directory" -- "${args[@]}" --backend slurm --no-wait --out "$d"
  d="$work/b_${cmd}_parallel"
  mkdir -p "$d"
  ln -s "$target" "$d/parallel"
  expect 2 "not a directory" -- "${args[@]}" --backend parallel --out "$d"
  for out in "$work/L_b/" "$work/L_b/."; do
    [[ -L "$work/L_b" ]] || ln -s target_b "$work/L_b"
    expect 2 "symbolic link" -- "${args[@]}" --backend slurm --no-wait --out "$out"
    expect 2 "symbolic link" -- "${args[@]}" --backend parallel --out "$out"
  done
  # A real folder: the scripts and slurm/logs/ are made in it.
  d="$work/b_${cmd}_ok"
  expect 0 "submitted array job 4242" -- "${args[@]}" --backend slurm --no-wait --out "$d"
  [[ -f "$d/slurm/array.sbatch" && -d "$d/slurm/logs" ]] ||
    fail "$cmd --backend slurm: no slurm/array.sbatch or slurm/logs/"
done
untouched "$target" "backend folders"
fi

finish
