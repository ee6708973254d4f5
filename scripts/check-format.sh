#!/bin/sh
# Checks the C++ lines a change touches against .clang-format (and, with --tidy, the touched files
# against .clang-tidy), without reformatting anything else:
#   scripts/check-format.sh [--tidy] [--ctest] [BASE]   # BASE: the commit to compare with
# BASE defaults to the merge base with the branch main when HEAD is not main's commit (a branch's
# whole change), else HEAD~1 (the last commit; for a merge, everything it brought in).
# Exit 0 when clean, 1 with the diffs clang-format would make. Uses git clang-format's diff mode.
# --ctest (the ctest test format_touched_lines): exit 77, skipped with the reason, when git,
# clang-format or git-clang-format is missing, the source is not a git work tree, or the base
# commit is not there (a shallow clone).
set -eu
tidy=0
ctest=0
while [ $# -gt 0 ]; do
  case "$1" in
    --tidy) tidy=1; shift ;;
    --ctest) ctest=1; shift ;;
    *) break ;;
  esac
done
skip() {
  echo "check-format: skipped: $1"
  [ "$ctest" = 1 ] && exit 77
  exit 2
}
command -v git >/dev/null 2>&1 || skip "git is not installed"
command -v clang-format >/dev/null 2>&1 || skip "clang-format is not installed (scripts/install-deps.sh installs it)"
git clang-format -h >/dev/null 2>&1 || skip "git clang-format is not installed (Debian's clang-format package has it)"
top=$(git -C "$(dirname "$0")" rev-parse --show-toplevel 2>/dev/null) || skip "$(dirname "$0")/.. is not a git work tree"
cd "$top"
if [ $# -gt 0 ]; then
  base=$1
elif git rev-parse -q --verify main >/dev/null && [ "$(git rev-parse HEAD)" != "$(git rev-parse main)" ] &&
     mb=$(git merge-base HEAD main 2>/dev/null); then
  base=$mb
else
  base=HEAD~1
fi
git rev-parse -q --verify "$base^{commit}" >/dev/null || skip "the base commit $base is not in this clone"
echo "check-format: the C++ lines changed since $base ($(git rev-parse --short "$base"))"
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
