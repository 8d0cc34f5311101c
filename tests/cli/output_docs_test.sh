#!/usr/bin/env bash
# docs/output.md names every file `cmasim run --frames` writes and every key of its summary.json
# (nested keys included). Usage: output_docs_test.sh CMASIM SOURCE_DIR
set -euo pipefail
cmasim=$1
doc="$2/docs/output.md"
tmp=$(mktemp -d /tmp/cmasim-output-docs.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
"$cmasim" run --duration 0.2 --frames --out "$tmp/out" >"$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
# A world with depth sensors and --depth: its frames and previews too.
"$cmasim" run "$2/worlds/perceived_room.yaml" --duration 0.1 --depth --out "$tmp/depth" \
  >"$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
missing=0
# Files: by name, with frame numbers, camera and sensor names generalised as the doc writes them.
while read -r f; do
  name=$(sed -E 's#^frames/[^/]+/[0-9]+\.png$#frames/<camera>/NNNNNN.png#; s#^[^/]+\.mp4$#<camera>.mp4#; s#^depth/[^/]+/[0-9]+\.png$#depth/<sensor>/NNNNNN.png#; s#^depth/[^/]+/preview\.png$#depth/<sensor>/preview.png#' <<<"$f")
  grep -qF "\`$name\`" "$doc" || { echo "docs/output.md does not list the file $f" >&2; missing=$((missing + 1)); }
done < <(for d in out depth; do (cd "$tmp/$d" && find . -type f | sed 's#^\./##'); done | sort -u)
ls "$tmp/depth/depth/"*/preview.png >/dev/null || { echo "run --depth wrote no preview.png" >&2; missing=$((missing + 1)); }
# Keys: every "key": of summary.json, as `key` in the summary.json section.
section=$(awk '/^## summary.json/ { on = 1 } /^## / && !/summary.json/ { on = 0 } on' "$doc")
keys=$(grep -oE '"[A-Za-z0-9_]+":' "$tmp/out/summary.json" | tr -d '":' | sort -u)
[ "$(wc -w <<<"$keys")" -ge 20 ] || { echo "too few keys read from summary.json" >&2; exit 1; }
for k in $keys; do
  grep -qE "\`$k(\`|\[|\{)|[{,] ?$k[,}]" <<<"$section" || { echo "docs/output.md does not document summary key '$k'" >&2; missing=$((missing + 1)); }
done
[ "$missing" -eq 0 ] || exit 1
echo "output_docs_test: every file and $(wc -w <<<"$keys") summary keys are documented"
