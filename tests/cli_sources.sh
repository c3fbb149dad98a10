#!/bin/bash
# cli_sources.sh CDPR SOURCE_DIR — the tracked text files hold no merge-conflict markers (a line that is
# exactly "=======" or starts with "<<<<<<< " or ">>>>>>> "): a conflict resolved badly once left them in
# docs/paper.md, where nothing else would have noticed.
set -u
src=$2
if git -C "$src" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  files=$(git -C "$src" ls-files -- '*.c' '*.h' '*.md' '*.sh' '*.py' '*.yaml' '*.txt' '*.cmake' '*.html' '*.js' '*.in')
else
  files=$(cd "$src" && find . -path ./build -prune -o -type f \( -name '*.c' -o -name '*.h' -o -name '*.md' -o -name '*.sh' \
          -o -name '*.py' -o -name '*.yaml' -o -name '*.txt' -o -name '*.cmake' -o -name '*.html' -o -name '*.js' \) -print)
fi
[ -n "$files" ] || { echo "FAIL: no source files found under $src"; exit 1; }
n=0 fail=0
while IFS= read -r f; do
  n=$((n + 1))
  hits=$(grep -nE '^(<<<<<<< |>>>>>>> |=======$)' "$src/$f" 2>/dev/null)
  [ -z "$hits" ] || { echo "FAIL: $f holds merge-conflict markers:"; echo "$hits" | head -5; fail=1; }
done <<<"$files"
[ $fail = 0 ] && echo "cli_sources: $n files, no merge-conflict markers"
exit $fail
