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
existing=()
for f in "${files[@]}"; do [ -f "$f" ] && existing+=("$f"); done
# One clang-format process per 100 files, not one per file: its start-up was nearly all of the
# check's time (about 60 s for 230 files in each CI stage; 2 s now).
bad=()
if [ ${#existing[@]} -gt 0 ]; then
  if [ $fix -eq 1 ]; then
    printf '%s\0' "${existing[@]}" | xargs -0 -n 100 clang-format -i
  else
    rc=0
    err=$(printf '%s\0' "${existing[@]}" | xargs -0 -n 100 clang-format --dry-run -Werror 2>&1 >/dev/null) || rc=$?
    # A violation reads "FILE:LINE:COL: error: code should be clang-formatted [...]".
    mapfile -t bad < <(printf '%s\n' "$err" | sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: .*clang-format.*/\1/p' | sort -u)
    if [ $rc -ne 0 ] && [ ${#bad[@]} -eq 0 ]; then
      echo "check_format: clang-format failed (exit $rc) without naming a file:" >&2
      printf '%s\n' "$err" | head -20 >&2
      exit 1
    fi
  fi
fi
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: ${#bad[@]} of ${#files[@]} files are not clang-format clean:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "fix with: bash scripts/check_format.sh --fix" >&2
  exit 1
fi
[ $fix -eq 1 ] && echo "check_format: formatted ${#files[@]} files" || echo "check_format: ${#files[@]} files clean"
