#!/usr/bin/env bash
# compliant_replay end to end: a synthetic 7-joint recording in, one output row per input row out, with
# every term; a malformed row is an error naming its line; a headerless file keeps its first row (a bad cell
# in it is an error, not a "header"); an output that cannot be written is an error naming file and reason.
set -euo pipefail
replay=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
home="0 0.2618 3.1416 -2.2689 0 0.9599 1.5708"
{
  echo "time,q_des...,dq_des...,q...,dq...,tau_J..."
  for k in $(seq 0 99); do
    awk -v k="$k" -v home="$home" 'BEGIN {
      n = split(home, h, " "); t = k * 0.001; row = sprintf("%.3f", t)
      for (i = 1; i <= n; i++) row = row "," h[i] + 0.01 * sin(t)        # q_des
      for (i = 1; i <= n; i++) row = row "," 0.01 * cos(t)               # dq_des
      for (i = 1; i <= n; i++) row = row "," h[i]                        # q
      for (i = 1; i <= n; i++) row = row ",0"                            # dq
      for (i = 1; i <= n; i++) row = row ",-1.0"                         # tau_J (Kinova sign)
      print row }'
  done
} > "$work/states.csv"
"$replay" --config "$root/config/gen3.yaml" --input "$work/states.csv" --output "$work/torques.csv"
rows=$(($(wc -l < "$work/torques.csv") - 1))
[ "$rows" -eq 100 ] || { echo "expected 100 output rows, got $rows"; exit 1; }
head -1 "$work/torques.csv" | grep -q "tau_friction_7,gravity_1" || { echo "header lacks the terms"; exit 1; }
if grep -qi "nan" "$work/torques.csv"; then echo "NaN in the output"; exit 1; fi
# A short row on line 4 must be rejected with its line number.
sed '4s/,-1.0$//' "$work/states.csv" > "$work/bad.csv"
if "$replay" --config "$root/config/gen3.yaml" --input "$work/bad.csv" --output "$work/out.csv" 2> "$work/err"; then
  echo "a malformed row was accepted"; exit 1
fi
grep -q "bad.csv:4: expected 36 columns" "$work/err" || { echo "unexpected error: $(cat "$work/err")"; exit 1; }
# Headerless input: the first row is data (100 rows out), and a bad cell in it is reported, not skipped.
tail -n +2 "$work/states.csv" > "$work/noheader.csv"
"$replay" --config "$root/config/gen3.yaml" --input "$work/noheader.csv" --output "$work/noheader_out.csv"
rows=$(($(wc -l < "$work/noheader_out.csv") - 1))
[ "$rows" -eq 100 ] || { echo "headerless input: expected 100 output rows, got $rows"; exit 1; }
sed '1s/^\([^,]*\),[^,]*,/\1,oops,/' "$work/noheader.csv" > "$work/badfirst.csv"
if "$replay" --config "$root/config/gen3.yaml" --input "$work/badfirst.csv" --output "$work/out.csv" 2> "$work/err"; then
  echo "a bad first data row was taken for a header"; exit 1
fi
grep -q "badfirst.csv:1: column 2 is not a number: 'oops'" "$work/err" || { echo "unexpected error: $(cat "$work/err")"; exit 1; }
# An output that cannot be written: non-zero exit, the file and errno named.
if [ -w /dev/full ]; then
  if "$replay" --config "$root/config/gen3.yaml" --input "$work/states.csv" --output /dev/full > "$work/stdout" 2> "$work/err"; then
    echo "writing to /dev/full reported success: $(cat "$work/stdout")"; exit 1
  fi
  grep -q "cannot write output '/dev/full': No space left on device (errno 28)" "$work/err" ||
    { echo "unexpected error for /dev/full: $(cat "$work/err")"; exit 1; }
else
  echo "note: no writable /dev/full here; the full-disk case was not checked"
fi
if "$replay" --config "$root/config/gen3.yaml" --input "$work/states.csv" --output "$work/no/such/dir/out.csv" 2> "$work/err"; then
  echo "writing into a missing directory reported success"; exit 1
fi
grep -q "cannot write output '$work/no/such/dir/out.csv': No such file or directory" "$work/err" ||
  { echo "unexpected error for a missing directory: $(cat "$work/err")"; exit 1; }
echo "replay ok"
