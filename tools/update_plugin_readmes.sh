#!/usr/bin/env bash
# Regenerates the port and parameter tables of the plugin READMEs. In plugins/GROUP/NAME/README.md, everything between
# the two marker lines
#   <!-- pushflow inspect --markdown begin -->
#   <!-- pushflow inspect --markdown end -->
# is replaced by the output of `pushflow inspect NAME --markdown`; the rest of the file is left as it is, and a
# README without the markers is skipped. tests/plugin_readme_test.cpp checks that the block is up to date.
#
# usage: tools/update_plugin_readmes.sh [README.md ...]     (default: every plugins/*/*/README.md)
#   PUSHFLOW=path/to/pushflow   the binary to ask (default: build/release/bin/pushflow)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
pushflow=${PUSHFLOW:-$root/build/release/bin/pushflow}
begin='<!-- pushflow inspect --markdown begin -->'
end='<!-- pushflow inspect --markdown end -->'
[[ -x $pushflow ]] || { echo "update_plugin_readmes: no pushflow binary at $pushflow (build it, or set PUSHFLOW)" >&2; exit 1; }

if [[ $# -eq 0 ]]; then set -- "$root"/plugins/*/*/README.md; fi
status=0
for readme in "$@"; do
  grep -qxF "$begin" "$readme" || continue
  if ! grep -qxF "$end" "$readme"; then
    echo "update_plugin_readmes: $readme has the begin marker but no end marker" >&2
    status=1
    continue
  fi
  name=$(basename "$(dirname "$readme")")
  tables=$(mktemp)
  if ! "$pushflow" inspect "$name" --markdown > "$tables"; then
    echo "update_plugin_readmes: pushflow inspect $name --markdown failed ($readme left as it is)" >&2
    rm -f "$tables"
    status=1
    continue
  fi
  updated=$(mktemp)
  awk -v begin="$begin" -v end="$end" -v tables="$tables" '
    $0 == begin { print; while ((getline line < tables) > 0) print line; skipping = 1; next }
    $0 == end { skipping = 0 }
    !skipping { print }
  ' "$readme" > "$updated"
  if cmp -s "$updated" "$readme"; then
    rm -f "$updated"
  else
    cat "$updated" > "$readme"  # keeps the file's mode and owner
    rm -f "$updated"
    echo "updated $readme"
  fi
  rm -f "$tables"
done
exit $status
