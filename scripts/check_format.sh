#!/usr/bin/env bash
# Checks that every C++ file of the tree is clang-format clean (.clang-format, Debian's
# clang-format 14). Usage: scripts/check_format.sh [--fix] [SOURCE_DIR]
#   without --fix: lists the files that differ and exits 1 if there are any (CI runs this through
#   the ctest test format.ClangFormat);
#   with --fix: formats them in place.
set -euo pipefail
fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; shift; fi
src=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$src"
command -v clang-format >/dev/null || { echo "check_format: clang-format not found (scripts/setup.sh installs it)" >&2; exit 1; }
# The files: git's list when this is a clone, else every .h/.cc outside build trees.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.h' '*.cc')
else
  mapfile -t files < <(find . -path ./build -prune -o \( -name '*.h' -o -name '*.cc' \) -print | sed 's|^\./||' | sort)
fi
bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  if [ $fix -eq 1 ]; then
    clang-format -i "$f"
  elif ! clang-format --dry-run -Werror "$f" >/dev/null 2>&1; then
    bad+=("$f")
  fi
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: ${#bad[@]} of ${#files[@]} files are not clang-format clean:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "fix with: bash scripts/check_format.sh --fix" >&2
  exit 1
fi
[ $fix -eq 1 ] && echo "check_format: formatted ${#files[@]} files" || echo "check_format: ${#files[@]} files clean"
