#!/usr/bin/env bash
# Reads run.mcap back with the independent reader (web/test/check_mcap.js: @mcap/core, fzstd,
# lz4js, the Foxglove schemas, all pinned in web/package-lock.json), for each chunk compression,
# with rendered frames in one of them. Usage: mcap_reader_test.sh CMASIM SOURCE_DIR WORK_DIR
set -euo pipefail
cmasim=$1 src=$2 work=$3
world=$src/tests/export/data/export_world.yaml
rm -rf "$work" && mkdir -p "$work"
check() { node "$src/web/test/check_mcap.js" "$@"; }

"$cmasim" run "$world" --out "$work/zstd" --mcap --frames --camera overview --time-stamp >/dev/null
frames=$(ls "$work/zstd/frames/overview" | wc -l)
check "$work/zstd" --images "$frames"
"$cmasim" run "$world" --out "$work/lz4" --mcap --mcap-compression lz4 --duration 1 >/dev/null
check "$work/lz4"
"$cmasim" run "$world" --out "$work/none" --mcap --mcap-compression none --duration 1 >/dev/null
check "$work/none"
# Depth frames of the ceiling sensors beside the written 16-bit PNGs.
"$cmasim" run "$src/worlds/perceived_room.yaml" --out "$work/depth" --mcap --depth --duration 1 >/dev/null
ls "$work/depth/depth/"*/*.png >/dev/null
check "$work/depth"
# The default world, briefly (its shapes, 20 obstacles).
"$cmasim" run --out "$work/room" --mcap --duration 4 >/dev/null
check "$work/room"

# A corrupted chunk must be caught (the check can fail).
cp "$work/none/run.mcap" "$work/none/run.mcap.good"
python3 - "$work/none/run.mcap" <<'PY'
import sys
p = sys.argv[1]
b = bytearray(open(p, "rb").read())
i = b.find(b'"transforms"', 200)   # inside the first chunk's records
b[i + 1] ^= 0x20
open(p, "wb").write(bytes(b))
PY
if check "$work/none" 2>/dev/null; then echo "FAIL: a corrupted chunk passed the check"; exit 1; fi
echo "corrupted chunk rejected, as it should be"
