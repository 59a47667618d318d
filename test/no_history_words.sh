#!/usr/bin/env bash
# The product speaks of the product: no tracked file (but CHANGELOG.md and binary files) tells the
# story of its making (work sessions, issue numbers, review rounds) or names a path of one machine.
# Prints file:line of each match; exits 1 if there is any.
set -euo pipefail
src="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
cd "$src"
# The pattern is assembled from pieces, so that this file does not match it.
s="sess""ion"; i="iss""ue"; sl="/"
words=(
  "$s [0-9]"
  "${s}s? [0-9]+-[0-9]+"
  "$i [0-9]"
  "part [0-9] of $i"
  "rev""iew mend"
  "${sl}work${sl}"
  "${sl}tmp${sl}[a-z0-9]+${sl}"
  "uncom""mitted"
  "loc""al patch"
)
pattern="$(IFS='|'; echo "${words[*]}")"
if ! git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  echo "$src is not a git work tree: the tracked files cannot be listed" >&2
  exit 1
fi
# Tracked files that exist (a deletion not yet committed is not text of the product), text only.
mapfile -d '' files < <(git ls-files -z -- . ':!:CHANGELOG.md' ':!:*.png' ':!:*.jpg' ':!:*.pdf' \
                          ':!:*.svg' ':!:*.gz')
present=()
for f in "${files[@]}"; do [ -f "$f" ] && present+=("$f"); done
# -I: binary files are skipped.
if matches="$(printf '%s\0' "${present[@]}" | xargs -0 grep -InEi -- "$pattern")"; then
  echo "$matches"
  echo
  echo "$(wc -l <<<"$matches") line(s) in $(cut -d: -f1 <<<"$matches" | sort -u | wc -l) file(s) speak of the making of the product rather than of the product: say what the code does."
  exit 1
fi
echo "no tracked file matches ($pattern)"
