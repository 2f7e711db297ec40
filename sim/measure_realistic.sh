#!/bin/sh
# Every scenario on the ideal and the realistic plant, with a controller config (default: the shipped one),
# into OUT/<preset>/<scenario>/ (realistic: --seeds N, seed_<k>/ each). Tabulate with sim/realistic_table.py.
#   sim/measure_realistic.sh BUILD_DIR OUT [SEEDS] [SCENARIO_DIR]
# SCENARIO_DIR: a folder of scenario files to run instead of scenarios/ (e.g. copies that point at another
# controller config). One core: run it alone; the realistic pin insertion is the long one.
set -eu
build=$1
out=$2
seeds=${3:-3}
dir=${4:-scenarios}
root=$(cd "$(dirname "$0")/.." && pwd)
for f in "$dir"/*.yaml; do
  name=$(basename "$f" .yaml)
  case "$name" in *_realistic) continue ;; esac  # a realistic variant of a scenario already in the list
  "$build/compliant_sim" run "$f" --out "$out/ideal/$name" --preset ideal --no-plots --quiet --data-dir "$root"
  "$build/compliant_sim" run "$f" --out "$out/realistic/$name" --preset realistic --seeds "$seeds" --no-plots --quiet \
    --data-dir "$root"
  echo "$name done"
done
