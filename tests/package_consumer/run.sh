#!/usr/bin/env bash
# Installs the build and builds + runs an outside project against it, with the README's lines verbatim
# (the blocks after <!-- package-consumer:shell --> and <!-- package-consumer:cmake -->) and a PATH like a
# user's: the caller's PATH before the Makefile put /usr/bin first, plus a non-Debian python3 in front of
# everything (a stand-in for the pyenv one on this machine), which must not be needed.
set -euo pipefail
build=$(realpath "$1")
source_dir=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

block() {  # the fenced block after the marker $1 in the README
  awk -v marker="<!-- package-consumer:$1 -->" '
    $0 == marker { found = 1; next }
    found && /^```/ { if (inside) exit; inside = 1; next }
    inside { print }' "$source_dir/README.md"
}
block cmake > "$work/CMakeLists.txt.in"
block shell > "$work/commands.sh"
[ -s "$work/CMakeLists.txt.in" ] && [ -s "$work/commands.sh" ] || { echo "README blocks not found"; exit 1; }

mkdir -p "$work/home/my_project" "$work/bin"
cp "$work/CMakeLists.txt.in" "$work/home/my_project/CMakeLists.txt"
cp "$source_dir/tests/package_consumer/consumer.cpp" "$work/home/my_project/main.cpp"
ln -s "$build" "$work/home/build"
cat > "$work/bin/python3" <<'PY'
#!/bin/sh
echo "a non-Debian python3 was run: $0 $*" >&2
exit 1
PY
chmod +x "$work/bin/python3"

cd "$work/home"
PATH="$work/bin:${COMPLIANT_CALLER_PATH:-$PATH}" HOME="$work/home" bash -euo pipefail "$work/commands.sh" > "$work/log" 2>&1 ||
  { cat "$work/log"; exit 1; }
if grep -q "non-Debian python3 was run" "$work/log"; then cat "$work/log"; exit 1; fi
# Relocatable: nothing installed refers to the source or the build tree.
if grep -rIl -e "$source_dir" -e "$build" "$work/home/compliant" | grep -q .; then
  echo "installed files name the source or build tree:"; grep -rIl -e "$source_dir" -e "$build" "$work/home/compliant"
  exit 1
fi
if grep -rl -e "$source_dir" "$work/home/compliant/bin" "$work/home/compliant/lib" 2>/dev/null | grep -q .; then
  echo "installed binaries embed the source path"; exit 1
fi
# The exported link interface names no ROS library (kdl_parser is linked as one library, not its catkin set).
if grep -E -l "roscpp|rosconsole|log4cxx" "$work/home/compliant/lib"*/cmake/compliant_control/compliant_controlTargets*.cmake; then
  echo "the exported CMake package names ROS libraries"; exit 1
fi
# pkg-config sees the same package.
PKG_CONFIG_PATH=$(dirname "$(find "$work/home/compliant" -name compliant_control.pc)") \
  pkg-config --cflags --libs compliant_control > /dev/null
"$work/home/my_project/build/my_arm" "$work/home/compliant/share/compliant_control/config/gen3.yaml"
