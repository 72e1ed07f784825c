#!/usr/bin/env bash
# `talus repose` on one and on several output folders: two staircase wedges of soil (lattice
# columns l0 = 10 mm wide, 0.20 m high at the wall, scripts/wedge_case.py) at slopes of 1 and
# 1/2 (45 and 26.6 degrees) measured after one step; with both folders it also prints their
# median (for two runs the mean of the two angles) and range, and a missing folder among
# several is an error.
set -u
talus=$1
script=$2
source "$(dirname "$0")/check_lib.sh"

# scripts/wedge_case.py: one column of l0 = 10 mm every l0, tan(theta) = ratio x mu.
/usr/bin/python3 "$script" --mu 0.8 --ratio 1.25 --spacing 0.01 --end 1 > "$tmp/steep.yaml"
/usr/bin/python3 "$script" --mu 0.8 --ratio 0.625 --spacing 0.01 --end 1 > "$tmp/gentle.yaml"
"$talus" run "$tmp/steep.yaml" --out "$tmp/steep" --force -q --max-steps 1 -j 1
check "steep wedge runs" "[ $? -eq 0 ]"
"$talus" run "$tmp/gentle.yaml" --out "$tmp/gentle" --force -q --max-steps 1 -j 1
check "gentle wedge runs" "[ $? -eq 0 ]"

"$talus" repose "$tmp/steep" > "$tmp/one.txt" 2>&1
check "one folder: exit 0" "[ $? -eq 0 ]"
angle() { awk '/^  angle  / { print $2; exit }' "$1"; }
a1=$(angle "$tmp/one.txt")
check "steep wedge at 45 +- 3 degrees (got $a1)" "awk -v a=$a1 'BEGIN { exit !(a > 42 && a < 48) }'"
check "one folder prints no ensemble" "! grep -q '^ensemble' $tmp/one.txt"
check "repose.json written" "[ -s $tmp/steep/repose.json ]"

"$talus" repose "$tmp/steep" "$tmp/gentle" > "$tmp/two.txt" 2>&1
check "two folders: exit 0" "[ $? -eq 0 ]"
a2=$(awk '/^  angle  / { n++; if (n == 2) { print $2; exit } }' "$tmp/two.txt")
check "gentle wedge at 26.6 +- 3 degrees (got $a2)" "awk -v a=$a2 'BEGIN { exit !(a > 23.6 && a < 29.6) }'"
check "two folders: an ensemble of 2" "grep -q '^ensemble of 2 runs' $tmp/two.txt"
med=$(awk '/^  angle \(deg\)/ { print $3; exit }' "$tmp/two.txt")
check "median of two is their mean ($a1, $a2 -> $med)" \
  "awk -v m=$med -v a=$a1 -v b=$a2 'BEGIN { d = m - (a + b) / 2; exit !(d < 0.011 && d > -0.011) }'"
check "range is smallest - largest" "grep -q \"^  angle (deg) .*($a2 - $a1)\" $tmp/two.txt"
check "both are straight wedges" "grep -q '^  straight wedge   2 of 2' $tmp/two.txt"
check "repose.json written for each folder" "[ -s $tmp/gentle/repose.json ]"

"$talus" repose "$tmp/steep" "$tmp/missing" > "$tmp/bad.txt" 2>&1
check "a missing folder among several is an I/O error (exit 3)" "[ $? -eq 3 ] && grep -q 'missing' $tmp/bad.txt"
check "... after the folders before it were measured" "grep -q \"^repose of '$tmp/steep'\" $tmp/bad.txt"
check "... and with no ensemble" "! grep -q '^ensemble' $tmp/bad.txt"
finish
