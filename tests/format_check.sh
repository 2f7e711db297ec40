#!/usr/bin/env bash
# Fails, naming the files, when a tracked C++ file is not formatted by the root .clang-format
# (fix: clang-format -i <files>).
set -euo pipefail
cd "$1"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null || find . -name '*.cpp' -o -name '*.hpp')
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "not clang-formatted (${#bad[@]} files):"; printf '  %s\n' "${bad[@]}"; exit 1
fi
echo "${#files[@]} files formatted"
