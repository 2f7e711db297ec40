#!/bin/sh
# The shipped config on Gen3s of one joint stiffness each (issue 20 item 4), N robots per stiffness:
# OUT/<scenario>/K<value>/ (K0 = rigid joints), the calibrated plant otherwise. Tabulate with
# sim/stiffness_table.py OUT.
#   sim/stiffness_sweep.sh BUILD_DIR OUT [SEEDS] [SCENARIO ...]   (default: 20 seeds, pin_insertion tracking)
set -eu
build=$1
out=$2
seeds=${3:-20}
shift $(($# < 3 ? $# : 3))
root=$(cd "$(dirname "$0")/.." && pwd)
names=${*:-pin_insertion tracking}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for name in $names; do
  for k in 2000 4000 16000 64000 256000 0; do
    # The scenario with its plant block's K_s fixed (0: rigid joints), written beside a copy of the rest.
    if [ "$k" = 0 ]; then
      keys="  elastic_joints: false"
    else
      keys="  joint_stiffness_high: 0
  joint_stiffness_variation: 0
  joint_stiffness: [$k, $k, $k, $k, $k, $k, $k]"
    fi
    awk -v keys="$keys" '{ print } /^plant:/ { print keys }' "$root/scenarios/$name.yaml" > "$tmp/$name.yaml"
    "$build/compliant_sim" run "$tmp/$name.yaml" --no-plots --quiet --data-dir "$root" --seeds "$seeds" \
      --out "$out/$name/K$k"
    echo "$name K_s $k done"
  done
done
