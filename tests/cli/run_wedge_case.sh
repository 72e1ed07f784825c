#!/usr/bin/env bash
# scripts/wedge_case.py writes the wedge it is asked for: a staircase at tan(theta) = ratio x mu
# that `talus check` accepts and whose slope `talus repose` measures (l0 = 10 mm, after one
# step: within 1 degree, the staircase's own error), with every block jittered when asked;
# impossible requests are refused with a message instead of a case.
set -u
talus=$1
script=$2
source "$(dirname "$0")/check_lib.sh"
py=/usr/bin/python3

"$py" "$script" --mu 0.4 --ratio 1.25 --spacing 0.01 > "$tmp/w.yaml"
check "writes a case (exit 0)" "[ $? -eq 0 ] && [ -s $tmp/w.yaml ]"
"$talus" check "$tmp/w.yaml" > "$tmp/check.txt" 2>&1
check "talus check accepts it" "[ $? -eq 0 ]"
"$talus" run "$tmp/w.yaml" --out "$tmp/w" --force -q --max-steps 1 -j 1
check "it runs" "[ $? -eq 0 ]"
"$talus" repose "$tmp/w" > "$tmp/repose.txt" 2>&1
a=$(awk '/^  angle  / { print $2; exit }' "$tmp/repose.txt")
check "slope atan(0.5) = 26.57 +- 1 degree (got $a)" \
  "awk -v a=$a 'BEGIN { exit !(a > 25.57 && a < 27.57) }'"
mu=$(awk '/friction_coefficient:/ { print $2; exit }' "$tmp/w.yaml")
check "the soil's friction coefficient is 0.4 (got $mu)" "[ \"$mu\" = 0.4 ]"

"$py" "$script" --mu 0.4 --ratio 1.25 --spacing 0.01 --jitter 0.1 > "$tmp/j.yaml"
blocks=$(grep -c -- '- material: soil' "$tmp/j.yaml")
jittered=$(grep -c 'jitter: 0.1' "$tmp/j.yaml")
check "every block jittered ($jittered of $blocks)" \
  "[ $blocks -gt 10 ] && [ $jittered -eq $blocks ]"
"$talus" check "$tmp/j.yaml" > /dev/null 2>&1
check "talus check accepts the jittered one" "[ $? -eq 0 ]"

"$py" "$script" --mu 0.1 --ratio 1.0 > "$tmp/long.yaml" 2> "$tmp/long.err"
check "a wedge longer than the tank: exit 2" "[ $? -eq 2 ]"
check "... saying so" "grep -q 'longer than the 1.5 m tank' $tmp/long.err"
"$py" "$script" --mu -0.4 --ratio 1.0 > /dev/null 2> "$tmp/neg.err"
check "a negative friction coefficient: exit 2" "[ $? -eq 2 ] && grep -q 'positive' $tmp/neg.err"
"$py" "$script" --mu 0.4 --ratio 1.0 --jitter 0.3 > /dev/null 2> "$tmp/jit.err"
check "a jitter of 0.3 l0 (talus takes up to 0.25): exit 2" \
  "[ $? -eq 2 ] && grep -q 'jitter' $tmp/jit.err"
"$py" "$script" --mu 0.4 --ratio 1.0 --jitter nan > /dev/null 2> "$tmp/nan.err"
check "a jitter of nan: exit 2" "[ $? -eq 2 ] && grep -q 'jitter' $tmp/nan.err"
"$py" "$script" --mu 10 --ratio 10 > /dev/null 2> "$tmp/short.err"
check "a wedge shorter than l0: exit 2" "[ $? -eq 2 ] && grep -q 'shorter' $tmp/short.err"
"$py" "$script" --mu 0.4 --ratio 1.25 --spacing 0.02 > "$tmp/coarse.yaml"
"$talus" check "$tmp/coarse.yaml" > /dev/null 2>&1
check "l0 = 20 mm: talus check accepts it (the walls inside the domain)" "[ $? -eq 0 ]"
finish
