#!/usr/bin/env bash
# Runs one numbered example as a user runs it: from an empty working directory, which must stay empty (an
# example writes nothing, or only below an --out directory it is given), with exit status 0 and each
# PATTERN (grep -E) found in what it prints. Its output is shown either way (ctest --output-on-failure).
#   run_example.sh EXECUTABLE [PATTERN...]
set -euo pipefail
exe=$(realpath "$1")
shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
status=0
"$exe" > "$work.out" 2> "$work.err" || status=$?
out=$(cat "$work.out")
rm -f "$work.out" "$work.err"
echo "$out"
[ "$status" -eq 0 ] || { echo "run_example: exit status $status"; exit 1; }
if [ -n "$(ls -A "$work")" ]; then
  echo "run_example: the example wrote into its working directory:"; ls -A "$work"; exit 1
fi
for pattern in "$@"; do
  grep -Eq -- "$pattern" <<< "$out" || { echo "run_example: no line matches: $pattern"; exit 1; }
done
