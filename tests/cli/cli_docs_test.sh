#!/usr/bin/env bash
# Every option the binary's --help lists is documented in docs/cli.md, in the section of its
# command ("## cmasim <command>"; options of cmasim itself anywhere before the first command).
# Reads the help of the built binary, so options added later are checked too.
# Usage: cli_docs_test.sh CMASIM SOURCE_DIR
set -euo pipefail
cmasim=$1
doc="$2/docs/cli.md"
[ -f "$doc" ] || { echo "no $doc" >&2; exit 1; }

# Long options (--name) of one help text's option lists.
options_of() {
  awk '/^[A-Za-z][A-Za-z ]*:$/ { section = tolower($0); next }
       section ~ /^options/ { print }' |
    grep -oE '(^|[ ,])--[A-Za-z0-9][A-Za-z0-9_-]*' | sed -E 's/^[ ,]//' | sort -u
}
# The part of cli.md about `cmasim COMMAND` (empty COMMAND: the text before the first command).
section_of() {
  if [ -z "$1" ]; then
    awk '/^## cmasim / { exit } { print }' "$doc"
  else
    awk -v h="## cmasim $1" 'index($0, h) == 1 && (length($0) == length(h) || substr($0, length(h) + 1, 1) == " ") { on = 1; print; next }
         /^## / { on = 0 } on { print }' "$doc"
  fi
}

top_help=$("$cmasim" --help)
commands=$(awk '/^[A-Za-z][A-Za-z ]*:$/ { section = tolower($0); next }
                section ~ /^subcommands/ && NF { print $1 }' <<<"$top_help")
[ -n "$commands" ] || { echo "no subcommands found in 'cmasim --help':"; echo "$top_help"; exit 1; } >&2

missing=0 checked=0
check() {  # check COMMAND HELP_TEXT
  local cmd=$1 help=$2 section opt
  section=$(section_of "$cmd")
  if [ -n "$cmd" ] && [ -z "$section" ]; then
    echo "docs/cli.md has no section '## cmasim $cmd'" >&2
    missing=$((missing + 1))
    return
  fi
  while read -r opt; do
    [ -z "$opt" ] || [ "$opt" = "--help" ] && continue
    checked=$((checked + 1))
    if ! grep -qF -- "\`$opt" <<<"$section"; then
      echo "docs/cli.md: '${cmd:-cmasim}' option $opt is not documented" >&2
      missing=$((missing + 1))
    fi
  done < <(options_of <<<"$help")
}
check "" "$top_help"
for c in $commands; do
  check "$c" "$("$cmasim" "$c" --help)"
done
if [ "$checked" -lt 10 ]; then
  echo "only $checked options found in the help texts: the parser no longer reads them" >&2
  exit 1
fi
[ "$missing" -eq 0 ] || { echo "$missing undocumented option(s)" >&2; exit 1; }
echo "cli_docs_test: all $checked options of $(wc -w <<<"$commands") commands are in docs/cli.md"
