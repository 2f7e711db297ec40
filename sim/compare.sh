#!/bin/sh
# Every scenario with three controllers-and-plants, into OUT/<column>/<scenario>/ (tabulate with
# sim/compare_table.py OUT):
#   ours       the shipped config on the realistic plant, --seeds N (seed_<k>/ each)
#   paper      config/paper_code.yaml (the paper's published controller) on the same N robots
#   ideal      the shipped config on the ideal plant (the controller's own model), one run
#   sim/compare.sh BUILD_DIR OUT [SEEDS] [SCENARIO ...]      (default: 20 seeds, every scenario)
# PRESET=NAME runs ours and paper on that plant preset instead of the scenario's (a stress preset: sim/README.md)
# and leaves the ideal column out. The paper's config runs as published (config/paper_code.yaml: as_published).
# One core, about 45 min for 20 seeds; run it alone.
set -eu
build=$1
out=$2
seeds=${3:-20}
shift $(($# < 3 ? $# : 3))
root=$(cd "$(dirname "$0")/.." && pwd)
names=${*:-$(cd "$root/scenarios" && ls *.yaml | sed 's/\.yaml$//')}
sim() {
  scenario=$1 dir=$2
  shift 2
  "$build/compliant_sim" run "$root/scenarios/$scenario.yaml" --no-plots --quiet --data-dir "$root" --out "$dir" "$@"
}
preset=${PRESET:+--preset $PRESET}
for name in $names; do
  # shellcheck disable=SC2086
  sim "$name" "$out/ours/$name" --seeds "$seeds" $preset
  # shellcheck disable=SC2086
  sim "$name" "$out/paper/$name" --seeds "$seeds" --config config/paper_code.yaml $preset
  [ -n "${PRESET:-}" ] || sim "$name" "$out/ideal/$name" --preset ideal
  echo "$name done"
done
