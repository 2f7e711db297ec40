#!/usr/bin/env bash
# compliant_sim with a hostile scenario name and a hostile --out path (quotes, ';', $(...), backquotes,
# spaces): nothing in them is executed, the output goes to exactly that directory, and the run (plots
# included) works. No user string may reach a shell: the output directory is made with std::filesystem and
# tools/plot_run.py runs through posix_spawn with an argument vector. Also checks that no tracked C++ file
# of the project calls std::system or popen.
#   sim_hostile_names_test.sh COMPLIANT_SIM SOURCE_DIR
set -euo pipefail
sim=$(realpath "$1")
root=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/cwd"

# Every injection attempt would create a file named pwned* in the working directory (relative) or in $work
# (absolute).
name="x'; touch pwned_1; touch $work/pwned_2; echo \"\$(touch pwned_3)\" \`touch pwned_4\` ; y"
cat > "$work/hostile.yaml" <<EOF
# A held pose for 0.3 s, just long enough to write a log and plot it.
name: '${name//\'/\'\'}'
description: hostile name
duration: 0.3
controller:
  config: config/frank.yaml
  profile: combined
plant:
  model: models/frank.xml
initial: {keyframe: home}
arms:
  left:  {target: hold}
  right: {target: hold}
metrics: [joint_rmse_rad]
EOF
out="$work/out dir'; touch pwned_5; \"\$(touch pwned_7)\" \`touch pwned_8\`; z"

cd "$work/cwd"
if ! "$sim" run "$work/hostile.yaml" --out "$out" --data-dir "$root" > "$work/stdout" 2> "$work/stderr"; then
  echo "compliant_sim failed:"; cat "$work/stdout" "$work/stderr"; exit 1
fi
cd "$work"

pwned=$(find "$work" -name 'pwned_[0-9]' -print)
if [ -n "$pwned" ]; then
  echo "a hostile string was executed by a shell; it created: $pwned"; exit 1
fi
[ -f "$out/notes.txt" ] || { echo "missing notes.txt in the --out directory '$out'"; exit 1; }
for f in metrics.json log.csv; do
  [ -s "$out/$f" ] || { echo "missing $f in the --out directory '$out'"; ls -laR "$work"; exit 1; }
done
# Only the one output directory was created beside the scenario (no split at a space or quote).
extra=$(find "$work" -mindepth 1 -maxdepth 1 ! -name cwd ! -name hostile.yaml ! -name stdout ! -name stderr \
  ! -path "$out" -print)
[ -z "$extra" ] || { echo "unexpected files beside the output directory: $extra"; exit 1; }
[ -z "$(ls -A "$work/cwd")" ] || { echo "files created in the working directory: $(ls -A "$work/cwd")"; exit 1; }
grep -qF "$name:" "$work/stdout" || { echo "the scenario's name is not printed as given:"; cat "$work/stdout"; exit 1; }

# The plotter got the hostile directory and title as plain arguments (when matplotlib is there to plot).
if /usr/bin/python3 -c "import matplotlib" 2> /dev/null; then
  [ -s "$out/tool_error.png" ] || { echo "no plots in '$out':"; cat "$work/stdout" "$work/stderr"; exit 1; }
else
  echo "note: no matplotlib for /usr/bin/python3; the plots were not checked"
fi

# No shell in the project's C++ at all.
if git -C "$root" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  files=$(git -C "$root" ls-files '*.cpp' '*.hpp' '*.h' '*.cc')
else
  files=$(cd "$root" && find . -name build\* -prune -o \( -name '*.cpp' -o -name '*.hpp' \) -print)
fi
shell_calls=$(cd "$root" && echo "$files" | xargs grep -nE '(\bstd::system|[^_a-zA-Z.>]system|\bpopen)\(' \
  2> /dev/null || true)
[ -z "$shell_calls" ] || { echo "shell calls in the C++ sources:"; echo "$shell_calls"; exit 1; }
echo "sim hostile names ok"
