#!/usr/bin/env bash
# make lint: fails, naming the files, when a tracked C++ file is not formatted by the root .clang-format
# (fix: clang-format -i <files>). One clang-format process for every file.
set -euo pipefail
cd "$1"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null || find . -name '*.cpp' -o -name '*.hpp')
if ! out=$(clang-format --dry-run --Werror "${files[@]}" 2>&1); then
  echo "not clang-formatted:"
  grep -oE '^[^:]+\.(cpp|hpp|h):' <<<"$out" | sort -u | sed 's/:$//; s/^/  /'
  exit 1
fi
echo "${#files[@]} C++ files formatted"
