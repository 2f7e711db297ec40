#!/usr/bin/env bash
# Installs the build into a scratch prefix and builds + runs tests/package_consumer against it.
set -euo pipefail
build=$1
source_dir=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix/install" > /dev/null
cmake -S "$source_dir/tests/package_consumer" -B "$prefix/build" -DCMAKE_PREFIX_PATH="$prefix/install" \
  -DPython3_EXECUTABLE=/usr/bin/python3 > /dev/null
cmake --build "$prefix/build" > /dev/null
"$prefix/build/consumer" "$prefix/install/share/compliant_control/config/gen3.yaml"
