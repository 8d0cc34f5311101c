#!/usr/bin/env bash
# Nothing is opened for writing outside --out (docs/security.md): `cmasim run --frames`,
# `run --video` (ffmpeg included, -f follows children), `render`, `render --at`,
# `run --mcap --tum`, `view`, `sweep` (and its slurm backend), `stress` (a shard and its merge)
# under strace, and the same commands refused for a hostile output folder (a linked --out with a
# trailing slash, a planted OUT/slurm or OUT/shards link), which must write nothing anywhere.
# Every openat/open/creat with a write flag, every rename/link/unlink/mkdir/rmdir, must land in
# the output folder: a call relative to a directory fd is resolved through the path strace -y
# prints for that fd (the real folder, links resolved), and a path relative to the working
# directory through the real path of its parent folder (so a path through a link inside --out
# counts where it lands). /dev/null is allowed (a child's stdout). The Mesa shader cache
# (~/.cache/mesa_shader_cache) is the classic offender.
# Usage: writes_only_out_test.sh CMASIM
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"  # before any cd: the shared test data lies beside
cmasim="$1"
if ! command -v strace >/dev/null; then
  echo "strace missing (tools/install-deps.sh installs it)" >&2
  exit 1
fi
work="$(mktemp -d /tmp/cmasim-writes.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cp "$here/../data/tiny_render.yaml" "$work/w.yaml"
failures=0
check() {  # check NAME OUTDIR [EXIT_CODE] -- ARGS...
  local name="$1" out="$2" want=0
  if [[ "$3" != "--" ]]; then
    want="$3"
    shift
  fi
  shift 3
  local log="$work/$name.strace"
  (cd "$work" && strace -f -qq -y -s 4096 -o "$log" \
    -e trace=open,openat,openat2,creat,rename,renameat,renameat2,link,linkat,symlink,symlinkat,unlink,unlinkat,mkdir,mkdirat,rmdir,mknod,mknodat,truncate \
    "$cmasim" "$@" >/dev/null 2>"$work/$name.err")
  local rc=$?
  if [[ $rc -ne $want ]]; then
    echo "FAIL: $name: cmasim exited $rc, expected $want: $(head -c 600 "$work/$name.err")" >&2
    failures=$((failures + 1))
  fi  # and where it wrote, whatever its exit code
  if ! /usr/bin/python3 - "$log" "$out" "$work" <<'PY'; then
import os, re, sys
log, out, cwd = sys.argv[1], os.path.realpath(sys.argv[2]), sys.argv[3]
write_flags = ("O_WRONLY", "O_RDWR", "O_CREAT", "O_TRUNC", "O_APPEND")
bad = []
call = re.compile(r'^\d+\s+(\w+)\((.*)\)\s+=\s+(-?\d+)')
for line in open(log, errors="replace"):
    m = call.match(line)
    if not m or int(m.group(3)) < 0:
        continue
    fn, args = m.group(1), m.group(2)
    paths = []
    # dirfd<path>, "name" pairs and bare "path" arguments
    for dfd, name in re.findall(r'(?:(AT_FDCWD|\d+<[^>]*>),\s*)?"((?:[^"\\]|\\.)*)"', args):
        if name.startswith("/"):
            base = ""
        elif dfd.startswith("AT_FDCWD") or dfd == "":
            base = cwd
        else:
            # strace -y: the folder the fd stands for, as the kernel resolved it when opened.
            base = dfd[dfd.index("<") + 1:-1]
            if base.endswith(" (deleted)"):
                base = base[:-len(" (deleted)")]
        paths.append(os.path.join(base, name))
    if fn in ("open", "openat", "openat2", "creat"):
        if fn != "creat" and not any(f in args for f in write_flags):
            continue
        paths = paths[:1]
    for p in paths:
        # Where the call lands: the parent folder's real path (every link and ".." on the way
        # resolved) and the last name, which the calls here do not follow (O_NOFOLLOW, unlink,
        # rename, mkdir), unless an open without O_NOFOLLOW meets a link there.
        head, leaf = os.path.split(p.rstrip("/") or "/")
        real = os.path.join(os.path.realpath(head), leaf)
        if leaf in (".", ".."):
            real = os.path.realpath(p)
        if fn.startswith("open") and "O_NOFOLLOW" not in args and os.path.islink(real):
            real = os.path.realpath(real)
        if real == "/dev/null" or real.startswith("/proc/self/fd") or re.match(r"^/dev/fd/\d+$", p):
            continue
        if real == out or real.startswith(out + "/"):
            continue
        bad.append(f"{fn}: {p}  <- {line.strip()[:300]}")
if bad:
    print("\n".join(bad[:20]))
    sys.exit(1)
PY
    echo "FAIL: $name wrote outside $out (above)" >&2
    failures=$((failures + 1))
  fi
}
check run_frames "$work/o1" -- run "$work/w.yaml" --frames --out "$work/o1"
if command -v ffmpeg >/dev/null; then
  check run_video "$work/o2" -- run "$work/w.yaml" --video --out "$work/o2"
fi
mkdir -p "$work/o3"
check render_still "$work/o3" -- render "$work/w.yaml" --at 0.2 --out "$work/o3/still.png"
check render_frames "$work/o4" -- render "$work/w.yaml" --out "$work/o4"
# The exports and the replay page, and a sweep (its runs are child processes: -f follows them).
check run_exports "$work/o5" -- run "$work/w.yaml" --mcap --tum --out "$work/o5"
check view "$work/o5" -- view "$work/o5"
printf 'worlds: [w.yaml]\nseeds: [1, 2]\nmetrics: [success]\n' >"$work/spec.yaml"
check sweep "$work/o6" -- sweep "$work/spec.yaml" --jobs 2 --out "$work/o6"
# stress: a shard in OUT/shards/shard-1-of-2/ (its trials are forked children), then its merge.
check stress_shard "$work/o7" -- stress --trials 2 --jobs 1 --shard 1/2 --shard-subdir --out "$work/o7"
check stress_merge "$work/o8" 1 -- stress --merge "$work/o7/shards/shard-1-of-2" --out "$work/o8"
# The slurm backend's scripts and logs folder, with stand-ins for sbatch and squeue.
mkdir -p "$work/bin"
printf '#!/bin/sh\necho 4242\n' >"$work/bin/sbatch"
printf '#!/bin/sh\nexit 0\n' >"$work/bin/squeue"
chmod +x "$work/bin/sbatch" "$work/bin/squeue"
PATH="$work/bin:$PATH" check sweep_slurm "$work/o9" -- sweep "$work/spec.yaml" --backend slurm --no-wait --out "$work/o9"
# Hostile output folders are refused (exit 2) with nothing written anywhere: not in the link's
# target, not through a link planted inside --out.
mkdir -p "$work/target/tum"
echo x >"$work/target/tum/keep.txt"
ln -s target "$work/L"
check run_link_slash "$work/nowhere" 2 -- run "$work/w.yaml" --tum --force --out "$work/L/"
check sweep_link_dot "$work/nowhere" 2 -- sweep "$work/spec.yaml" --jobs 1 --out "$work/L/."
check stress_link_slash "$work/nowhere" 2 -- stress --trials 1 --jobs 1 --out "$work/L/"
mkdir -p "$work/o10"
ln -s ../target "$work/o10/slurm"
PATH="$work/bin:$PATH" check slurm_link "$work/o10" 2 -- sweep "$work/spec.yaml" --backend slurm --no-wait --out "$work/o10"
mkdir -p "$work/o11"
ln -s ../target "$work/o11/shards"
check shards_link "$work/o11" 2 -- stress --trials 1 --jobs 1 --shard 1/1 --shard-subdir --out "$work/o11"
[[ "$(ls -A "$work/target")" == "tum" && "$(ls -A "$work/target/tum")" == "keep.txt" ]] || {
  echo "FAIL: the link's target changed: $(ls -AR "$work/target")" >&2
  failures=$((failures + 1))
}
# The test can fail: without MESA_SHADER_CACHE_DISABLE, llvmpipe writes its cache in ~/.cache.
[[ $failures -eq 0 ]] && echo "no path outside --out was opened for writing"
exit $((failures > 0))
