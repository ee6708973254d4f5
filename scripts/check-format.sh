#!/bin/sh
# Checks the C++ lines a change touches against .clang-format (and, with --tidy, the touched files
# against .clang-tidy), without reformatting anything else:
#   scripts/check-format.sh [--tidy] [BASE]     # BASE: the commit to compare with (default HEAD~1)
# Exit 0 when clean, 1 with the diffs clang-format would make. Uses git clang-format's diff mode.
set -eu
tidy=0
if [ "${1:-}" = "--tidy" ]; then tidy=1; shift; fi
base=${1:-HEAD~1}
cd "$(git rev-parse --show-toplevel)"
files=$(git diff --name-only --diff-filter=ACMR "$base" -- '*.cpp' '*.hpp' | grep -v '^tests/fuzz/corpus' || true)
[ -n "$files" ] || { echo "check-format: no C++ file changed since $base"; exit 0; }
status=0
# git clang-format --diff prints what it would change in the touched lines only.
out=$(git clang-format --binary "$(command -v clang-format)" --diff "$base" -- $files 2>&1) || true
case "$out" in
  *"no modified files to format"*|*"clang-format did not modify any files"*|"") ;;
  *) printf '%s\n' "$out"; status=1 ;;
esac
if [ "$tidy" = 1 ]; then
  [ -f build/compile_commands.json ] || { echo "check-format: --tidy needs build/compile_commands.json (cmake -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)"; exit 2; }
  for f in $files; do
    case "$f" in *.cpp) clang-tidy -p build --quiet "$f" || status=1 ;; esac
  done
fi
[ "$status" = 0 ] && echo "check-format: the touched lines of $(echo "$files" | wc -l) file(s) follow .clang-format"
exit $status
