#!/usr/bin/env bash
# Nothing is opened for writing outside --out (docs/security.md): `cmasim run --frames`,
# `run --video` (ffmpeg included, -f follows children), `render`, `render --at`,
# `run --mcap --tum`, `view` and `sweep` under strace. Every
# openat/open/creat with a write flag, every rename/link/unlink/mkdir, must resolve (strace -y
# prints the directory an fd stands for) to a path under the output folder; /dev/null is allowed
# (a child's stdout). The Mesa shader cache (~/.cache/mesa_shader_cache) is the classic offender.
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
check() {  # check NAME OUTDIR -- ARGS...
  local name="$1" out="$2"
  shift 3
  local log="$work/$name.strace"
  (cd "$work" && strace -f -qq -y -s 4096 -o "$log" \
    -e trace=open,openat,openat2,creat,rename,renameat,renameat2,link,linkat,symlink,symlinkat,unlink,unlinkat,mkdir,mkdirat,truncate \
    "$cmasim" "$@" >/dev/null 2>"$work/$name.err")
  local rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "FAIL: $name: cmasim exited $rc: $(head -c 600 "$work/$name.err")" >&2
    failures=$((failures + 1))
    return
  fi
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
            base = dfd[dfd.index("<") + 1:-1]
        paths.append(os.path.normpath(os.path.join(base, name)))
    if fn in ("open", "openat", "openat2", "creat"):
        if fn != "creat" and not any(f in args for f in write_flags):
            continue
        paths = paths[:1]
    for p in paths:
        real = os.path.realpath(p) if os.path.exists(p) else p
        if real == "/dev/null" or real.startswith("/proc/self/fd") or re.match(r"^/dev/fd/\d+$", p):
            continue
        if real == out or real.startswith(out + "/") or p == out or p.startswith(out + "/"):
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
# The test can fail: without MESA_SHADER_CACHE_DISABLE, llvmpipe writes its cache in ~/.cache.
[[ $failures -eq 0 ]] && echo "no path outside --out was opened for writing"
exit $((failures > 0))
