#!/usr/bin/env bash
# Builds the fuzz targets (clang, libFuzzer + ASan + UBSan) in build-fuzz and runs each for a
# bounded time: the world loader, seeded with every shipped world and the bad corpus, then the
# mesh loader, seeded with OBJ, STL (ASCII and binary), PLY (ASCII and binary) and DAE files,
# then the sweep spec, seeded with the shipped specs and tests/fuzz/sweep_seeds, then the sweep
# merge's shard files, seeded with real shard files of small sweeps, then what `cmasim view`
# reads (scene.json, the CSV files), seeded with a real run's files.
# Usage: tools/fuzz.sh [SECONDS]   (default 150 in all: an equal share, 30 s, for each target)
# Exit code: 0 if nothing was found; non-zero on a crash, leak, hang (> 5 s on one input) or
# memory blow-up (> 2 GB). The offending input is written to $FUZZ_OUT/artifacts/ (kept);
# a clean run without FUZZ_OUT removes its scratch directory.
# Environment: FUZZ_OUT (scratch directory for the new corpus entries and artifacts; default a
# fresh directory under /tmp), JOBS (build parallelism, default 2).
set -euo pipefail
seconds="${1:-150}"
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-fuzz"
jobs="${JOBS:-2}"
out="${FUZZ_OUT:-$(mktemp -d /tmp/cmasim-fuzz.XXXXXX)}"

"$root/tools/install-deps.sh" --sanitizers

export CCACHE_NOHASHDIR=1 CCACHE_BASEDIR="$root"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMASIM_FUZZ=ON \
    -DCMASIM_BUILD_TESTS=OFF -DCMASIM_BUILD_BENCH=OFF -DCMASIM_BUILD_RENDER=OFF >/dev/null
fi
targets=(world_loader_fuzz mesh_loader_fuzz sweep_spec_fuzz shard_merge_fuzz scene_json_fuzz)
cmake --build "$build" --target "${targets[@]}" -j "$jobs"
# SECONDS is the total: each target has an equal share.
share=$(((seconds + ${#targets[@]} - 1) / ${#targets[@]}))

# Seeds: read-only inputs. New entries go to $out/corpus, never into the repository.
seeds="$out/seeds"
rm -rf "$seeds"
mkdir -p "$seeds" "$out/corpus" "$out/artifacts"
i=0
while IFS= read -r -d '' f; do
  cp "$f" "$seeds/$(printf '%03d' "$i")_$(basename "$f")"
  i=$((i + 1))
done < <(find "$root/worlds" "$root/tests/data/bad" "$root/tests/data/good" \
  "$root/tests/data/fuzz-regressions" -name '*.yaml' -type f -print0 2>/dev/null | sort -z)
echo "fuzz: $i seeds, running for ${seconds} s; corpus and artifacts in $out" >&2

# detect_leaks: a leak fails the run. -timeout: one input taking > 5 s counts as a hang.
# -max_len: inputs (and seeds) are cut at 64 KiB, which keeps each run fast.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
# fuzz TARGET PREFIX RSS_MB CORPUS SEEDS [OPTION...]: one target for its share, unless an earlier
# one failed; new corpus entries go to CORPUS (scratch), artifacts to artifacts/PREFIX*.
fuzz() {
  local target="$1" prefix="$2" rss="$3" corpus="$4" seed_dir="$5"
  shift 5
  [[ $status -eq 0 ]] || return 0
  mkdir -p "$corpus"
  "$build/tests/fuzz/$target" \
    -max_total_time="$share" -timeout=5 -rss_limit_mb="$rss" -max_len=65536 \
    -artifact_prefix="$out/artifacts/$prefix" -print_final_stats=1 "$@" \
    "$corpus" "$seed_dir" || status=$?
}
fuzz world_loader_fuzz "" 2048 "$out/corpus" "$seeds" -dict="$root/tests/fuzz/world.dict"
# The mesh loader: -rss_limit_mb catches a header count that gets allocated before it is checked.
# assimp's own leaks on malformed files are suppressed (tests/fuzz/mesh_lsan.supp says which).
LSAN_OPTIONS="suppressions=$root/tests/fuzz/mesh_lsan.supp" \
  fuzz mesh_loader_fuzz mesh- 1024 "$out/mesh_corpus" "$root/tests/fuzz/mesh_seeds"
# The sweep spec: -rss_limit_mb catches an expansion (aliases, cells) that is not bounded first.
mkdir -p "$out/sweep_seeds"
cp "$root"/sweeps/*.yaml "$root"/tests/fuzz/sweep_seeds/*.yaml "$out/sweep_seeds/"
fuzz sweep_spec_fuzz sweep- 2048 "$out/sweep_corpus" "$out/sweep_seeds"
# The merge's shard files: bytes as a shard's JSON, parsed, checked and tabulated.
fuzz shard_merge_fuzz shard- 2048 "$out/shard_corpus" "$root/tests/fuzz/shard_seeds"
# What `cmasim view` reads: scene.json against its schema, and (inputs starting "t,") the CSV
# readers. -rss_limit_mb catches a count that is allocated before it is bounded.
fuzz scene_json_fuzz view- 1024 "$out/view_corpus" "$root/tests/fuzz/view_seeds" \
  -dict="$root/tests/fuzz/scene.dict"
if [[ $status -ne 0 ]]; then
  echo "fuzz: FAILED (exit $status); the input is in $out/artifacts/" >&2
elif [[ -z "${FUZZ_OUT:-}" ]]; then
  rm -rf "$out"  # a clean run of a throw-away directory leaves nothing behind
fi
exit $status
