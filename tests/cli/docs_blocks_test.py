"""Every command in README.md and docs/*.md runs as written (issue 25).

Extracts every fenced ```sh, ```yaml and ```python block and runs it; checks that every shipped
path the text names (worlds/..., sweeps/..., models/..., examples/..., tools/..., docs/...)
exists. The rules, for contributors, are in docs/contributing.md ("Commands in the docs"):

- Each document's blocks run in order in a fresh scratch folder of its own, never in the source
  tree. The folder holds copies of worlds/, sweeps/, models/, examples/, tools/ and
  tests/data/movingai/, `build/`
  (build/cli/cmasim and `cmasim` on PATH are the built binary, build/python the module) and what
  `make run` leaves (out/room/).
- A sh block runs in one bash (set -e, pipefail): a line that fails fails the test, named by
  file and line. `make TARGET...` lines are checked with `make -n` in the source tree (the target
  exists and its recipe expands); they are not run (the test is part of `make test`).
- A line whose comment says `(needs: slurm)`, `(needs: cluster)`, `(needs: evo)` or
  `(needs: clang)` is not run, and the test prints it as skipped.
- Shortened, as documented: `--trials N` of `cmasim stress` runs at most 4 trials,
  `cmasim verify --figure11` one placement of one trial per obstacle count, and the scratch
  copies of sweeps/*.yaml run seed 1 only. Nothing else is changed.
- A yaml block that is a sweep spec is checked with `cmasim sweep SPEC --check`; one that names
  a shipped file in its first comment (`# sweeps/example.yaml`) must be that file verbatim. A
  whole world is validated with `cmasim validate`; a fragment (some top-level keys) is validated
  inside a small world that supplies the keys it leaves out.
- A python block runs with /usr/bin/python3 and PYTHONPATH=build/python.

Usage: docs_blocks_test.py CMASIM SOURCE_DIR BUILD_DIR [DOC...]  (DOC: only these, e.g. docs/sweep.md)
"""

import glob
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

CMASIM, SRC, BUILD = (os.path.realpath(a) for a in sys.argv[1:4])
ONLY = sys.argv[4:]
NEEDS = re.compile(r"#.*\(needs: (slurm|cluster|evo|clang)\)\s*$")
MAX_TRIALS = 4
SHIPPED_PATH = re.compile(
    r"(?<![\w./-])((?:worlds|sweeps|models|examples|tools|docs)/[\w./-]*\w)")
BASE_WORLD = {  # what a fragment of a world leaves out
    "name": "name: docs_block",
    "seed": "seed: 1",
    "duration": "duration: 5",
    "arena": "arena: {size: [24, 18, 10]}",
    "communities": "communities:\n  - {name: alpha, model: crazyflie2, count: 2, start: [1, 1, 1],"
                   " spacing: 0.5, goal: [5, 5, 2]}",
}

# The `cmasim` of the scratch folder: the built binary, with the documented shortening.
WRAPPER = f"""#!/bin/bash
# docs_blocks_test.py: the built cmasim; `stress --trials N` runs at most {MAX_TRIALS} trials,
# `verify --figure11` one placement of one trial per obstacle count.
args=()
if [ "$1" = verify ] && [[ " $* " == *" --figure11 "* ]] && [[ " $* " != *" --placements "* ]]; then
  args=("$@" --placements 1 --trials 1)
elif [ "$1" = stress ]; then
  prev=
  for a in "$@"; do
    if [ "$prev" = --trials ] && [ "$a" -gt {MAX_TRIALS} ] 2>/dev/null; then a={MAX_TRIALS}; fi
    args+=("$a"); prev=$a
  done
else
  args=("$@")
fi
exec {CMASIM} "${{args[@]}}"
"""

failures = []
skipped = []
ran = {"sh": 0, "yaml": 0, "python": 0, "make": 0}


def blocks(path):
    """(language, first line number, text) of each fenced block."""
    out, lang, start, body, indent = [], None, 0, [], ""
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            m = re.match(r"^(\s*)```(\w*)\s*$", line)
            if lang is None and m:
                indent, lang, start, body = m.group(1), m.group(2) or "text", n + 1, []
            elif lang is not None and re.match(r"^\s*```\s*$", line):
                out.append((lang, start, "".join(body)))
                lang = None
            elif lang is not None:
                body.append(line[len(indent):] if line.startswith(indent) else line)
    return out


def logical_lines(text, start):
    """(line number, command) with backslash continuations joined."""
    lines, cur, first = [], "", None
    for i, raw in enumerate(text.splitlines()):
        if first is None:
            first = start + i
        if raw.endswith("\\"):
            cur += raw[:-1] + " "
            continue
        lines.append((first, cur + raw))
        cur, first = "", None
    return lines


def make_scratch(after_run):
    d = tempfile.mkdtemp(prefix="cmasim-docs-")
    for sub in ("worlds", "sweeps", "models", "examples", "tools", "tests/data/movingai"):
        shutil.copytree(os.path.join(SRC, sub), os.path.join(d, sub), symlinks=True)
    for spec in glob.glob(os.path.join(d, "sweeps", "*.yaml")):  # seed 1 only (documented)
        with open(spec, encoding="utf-8") as f:
            text = f.read()
        with open(spec, "w", encoding="utf-8") as f:
            f.write(re.sub(r"(?m)^seeds:.*$", "seeds: [1]", text))
    os.makedirs(os.path.join(d, "build", "cli"))
    os.makedirs(os.path.join(d, ".bin"))
    for exe in (os.path.join(d, "build", "cli", "cmasim"), os.path.join(d, ".bin", "cmasim")):
        with open(exe, "w", encoding="utf-8") as f:
            f.write(WRAPPER)
        os.chmod(exe, 0o755)
    os.symlink(os.path.join(BUILD, "python"), os.path.join(d, "build", "python"))
    shutil.copytree(after_run, os.path.join(d, "out", "room"))
    return d


def env_for(scratch):
    env = dict(os.environ)
    env["PATH"] = os.path.join(scratch, ".bin") + ":" + env["PATH"]
    env["PYTHONPATH"] = os.path.join(scratch, "build", "python")
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    env.setdefault("GALLIUM_DRIVER", "llvmpipe")
    return env


def run(cmd, cwd, env, where, timeout=1200, **kw):
    t0 = time.monotonic()
    # A session of its own: a block that times out is ended with everything it started.
    p = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         stdin=subprocess.PIPE if "input" in kw else subprocess.DEVNULL,
                         text=True, start_new_session=True)
    try:
        out, err = p.communicate(kw.get("input"), timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        failures.append(f"{where}: timed out after {timeout} s")
        return None
    finally:
        print(f"{where}: {time.monotonic() - t0:.1f} s", flush=True)
    r = subprocess.CompletedProcess(cmd, p.returncode, out, err)
    if r.returncode != 0:
        tail = "\n".join((r.stdout + r.stderr).strip().splitlines()[-15:])
        failures.append(f"{where}: exit {r.returncode}\n{tail}")
    return r


def check_make(line, where):
    words = line.split("#", 1)[0].split()
    ran["make"] += 1
    run(["make", "-n", "-C", SRC, f"BUILD={BUILD}"] + words[1:], SRC, dict(os.environ), where)


def run_sh(doc, start, text, scratch, env):
    script = ["set -eo pipefail", "trap 'echo \"failed: line $__line\" >&2' ERR"]
    for n, line in logical_lines(text, start):
        where = f"{doc}:{n}"
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        if NEEDS.search(stripped):
            skipped.append(f"{where}: {stripped}")
            continue
        if stripped.startswith("make ") or stripped == "make":
            check_make(stripped, where)
            continue
        script.append(f"__line={n}")
        script.append(stripped)
    if len(script) > 2:
        ran["sh"] += 1
        run(["bash", "-c", "\n".join(script)], scratch, env, f"{doc}:{start} (sh block)")


def run_yaml(doc, start, text, scratch, env):
    where = f"{doc}:{start} (yaml block)"
    keys = re.findall(r"(?m)^([A-Za-z_]\w*):", text)
    first = re.match(r"\s*#\s*((?:worlds|sweeps)/\S+\.yaml)", text)
    ran["yaml"] += 1
    if first:  # the block is this shipped file, verbatim
        shipped = os.path.join(SRC, first.group(1))
        if not os.path.isfile(shipped):
            failures.append(f"{where}: names {first.group(1)}, which is not shipped")
        else:
            with open(shipped, encoding="utf-8") as f:
                if f.read() != text:
                    failures.append(f"{where}: differs from {first.group(1)}")
    if "worlds" in keys:  # a sweep spec: beside the shipped ones, so ../worlds resolves
        path = os.path.join(scratch, "sweeps", f"docs_block_{start}.yaml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        run([CMASIM, "sweep", path, "--check"], scratch, env, where)
        return
    if "name" not in keys or "arena" not in keys:
        text = "\n".join(v for k, v in BASE_WORLD.items() if k not in keys) + "\n" + text
    path = os.path.join(scratch, "worlds", f"docs_block_{start}.yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    run([CMASIM, "validate", path], scratch, env, where)


def run_python(doc, start, text, scratch, env):
    ran["python"] += 1
    run(["/usr/bin/python3", "-"], scratch, env, f"{doc}:{start} (python block)", input=text)


def check_paths(doc, text):
    for m in SHIPPED_PATH.finditer(text):
        p = m.group(1).rstrip(".")
        if "*" in p or "<" in p or p.endswith("/"):
            continue
        line = text.count("\n", 0, m.start()) + 1
        # A path in a document under docs/ may be relative to docs/ (links: images/x.png).
        if not (os.path.exists(os.path.join(SRC, p)) or os.path.exists(os.path.join(SRC, "docs", p))):
            failures.append(f"{doc}:{line}: names {p}, which does not exist")


def main():
    docs = [os.path.join(SRC, "README.md")] + sorted(glob.glob(os.path.join(SRC, "docs", "*.md")))
    after_run = tempfile.mkdtemp(prefix="cmasim-docs-room-")
    try:
        out = os.path.join(after_run, "room")
        r = subprocess.run([CMASIM, "run", "--out", out], capture_output=True, text=True)
        if r.returncode != 0:
            print("cmasim run (what make run does) failed:\n" + r.stderr, file=sys.stderr)
            return 1
        for path in docs:
            doc = os.path.relpath(path, SRC)
            if ONLY and doc not in ONLY:
                continue
            with open(path, encoding="utf-8") as f:
                check_paths(doc, f.read())
            todo = [b for b in blocks(path) if b[0] in ("sh", "yaml", "python")]
            if not todo:
                continue
            scratch = make_scratch(out)
            env = env_for(scratch)
            try:
                for lang, start, text in todo:
                    {"sh": run_sh, "yaml": run_yaml, "python": run_python}[lang](
                        doc, start, text, scratch, env)
            finally:
                shutil.rmtree(scratch, ignore_errors=True)
    finally:
        shutil.rmtree(after_run, ignore_errors=True)
    for s in skipped:
        print("skipped (marked): " + s)
    if not ONLY and (ran["sh"] < 8 or ran["yaml"] < 3 or ran["python"] < 2):
        failures.append(f"too few blocks found ({ran}): the extraction no longer reads them")
    for f in failures:
        print("FAIL: " + f, file=sys.stderr)
    print(f"docs_blocks_test: ran {ran['sh']} sh blocks, {ran['make']} make lines (make -n), "
          f"{ran['yaml']} yaml blocks, {ran['python']} python blocks; {len(skipped)} lines "
          f"skipped as marked; {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
