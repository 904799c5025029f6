#!/usr/bin/env bash
# scripts/check_format.sh on a small tree of its own (not a git clone: its find branch): clean
# files pass, an unformatted one fails the check by name, --fix formats it, and the check passes
# again. Usage: check_format_test.sh SOURCE_DIR
set -euo pipefail
src=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$src/.clang-format" "$work/"
mkdir -p "$work/a b"
printf 'int Good() { return 0; }\n' > "$work/good.cc"
printf 'int  Bad( ){return 0;}\n' > "$work/a b/bad.h"
if out=$(bash "$src/scripts/check_format.sh" "$work" 2>&1); then
  echo "FAIL: the check passed a tree with an unformatted file:"; echo "$out"; exit 1
fi
grep -q "1 of 2 files are not clang-format clean" <<<"$out" || { echo "FAIL: $out"; exit 1; }
grep -q "  ./a b/bad.h\|  a b/bad.h" <<<"$out" || { echo "FAIL: the file is not named: $out"; exit 1; }
grep -q "good.cc" <<<"$out" && { echo "FAIL: a clean file named: $out"; exit 1; }
bash "$src/scripts/check_format.sh" --fix "$work" >/dev/null
bash "$src/scripts/check_format.sh" "$work" >/dev/null || { echo "FAIL: still unclean after --fix"; exit 1; }
grep -q "int Bad() { return 0; }" "$work/a b/bad.h" || { echo "FAIL: --fix did not format"; exit 1; }
echo "check_format_test: passed"
