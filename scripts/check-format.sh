#!/bin/sh
# Checks the C++ lines a change touches against .clang-format (and, with --tidy, the touched .cpp
# files against .clang-tidy; --tidy-only: only that), without reformatting anything else:
#   scripts/check-format.sh [--tidy | --tidy-only] [--ctest] [BASE]   # BASE: the commit to compare with
# BASE defaults to the merge base with the branch main when HEAD is not main's commit (a branch's
# whole change), else HEAD~1 (the last commit; for a merge, everything it brought in).
# Exit 0 when clean, 1 with the diffs clang-format would make. Uses git clang-format's diff mode.
# --ctest (the ctest tests format_touched_lines and tidy_touched_files): exit 77, skipped with the
# reason, when git, clang-format, git-clang-format or (for the tidy) clang-tidy or the build's
# compile_commands.json is missing, the source is not a git work tree, or the base commit is not
# there (a shallow clone). clang-tidy takes about 15 s of CPU per file.
set -eu
tidy=0
format=1
ctest=0
build=build
while [ $# -gt 0 ]; do
  case "$1" in
    --tidy) tidy=1; shift ;;
    --tidy-only) tidy=1; format=0; shift ;;
    --build) build=$2; shift 2 ;;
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
[ "$tidy" = 0 ] || command -v clang-tidy >/dev/null 2>&1 || skip "clang-tidy is not installed (scripts/install-deps.sh installs it)"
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
if [ "$format" = 1 ]; then
  out=$(git clang-format --binary "$(command -v clang-format)" --diff "$base" -- $files 2>&1) || true
  case "$out" in
    *"no modified files to format"*|*"clang-format did not modify any files"*|"") ;;
    *) printf '%s\n' "$out"; status=1 ;;
  esac
  [ "$status" = 0 ] && echo "check-format: the touched lines of $(echo "$files" | wc -l) file(s) follow .clang-format"
fi
if [ "$tidy" = 1 ]; then
  [ -f "$build/compile_commands.json" ] || skip "--tidy needs $build/compile_commands.json (configure with cmake first)"
  n=0
  for f in $files; do
    case "$f" in *.cpp) n=$((n + 1)); clang-tidy -p "$build" --quiet "$f" 2>/dev/null || status=1 ;; esac
  done
  [ "$status" = 0 ] && echo "check-format: $n touched .cpp file(s) pass .clang-tidy"
fi
exit $status
