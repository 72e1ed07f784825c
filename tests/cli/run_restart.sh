#!/usr/bin/env bash
# Restart through the command line (issue 3): a run stopped at step 60 and continued with
# --restart ends with the same final frame, byte for byte, as an uninterrupted run of 120 steps;
# its particles.pvd and series.csv have strictly increasing times (none duplicated).
set -u
talus=$1
case_file=$2
source "$(dirname "$0")/check_lib.sh"

"$talus" run "$case_file" --out "$tmp/a" --force -q --max-steps 60 --checkpoint-every 30 -j 1
check "first part exits 0" "[ $? -eq 0 ]"
check "checkpoint written" "ls $tmp/a/checkpoints/checkpoint_000000060.bin >/dev/null 2>&1"
"$talus" run "$case_file" --out "$tmp/a" -q --max-steps 120 --restart -j 1
check "restart exits 0" "[ $? -eq 0 ]"
"$talus" run "$case_file" --out "$tmp/b" --force -q --max-steps 120 -j 1
last() { grep -o 'file="[^"]*"' "$1/particles.pvd" | tail -n 1 | cut -d'"' -f2; }
check "same final frame bytes" "cmp -s $tmp/a/$(last "$tmp/a") $tmp/b/$(last "$tmp/b")"
increasing() { awk -F, 'NR > 1 { if ($1 + 0 <= prev && NR > 2) bad = 1; prev = $1 + 0 } END { exit bad }' "$1"; }
check "series.csv times strictly increasing" "increasing $tmp/a/series.csv"
pvd_times() { grep -o 'timestep="[^"]*"' "$1/particles.pvd" | cut -d'"' -f2 | awk 'NR > 1 && $1 + 0 <= prev { bad = 1 } { prev = $1 + 0 } END { exit bad }'; }
check "particles.pvd times strictly increasing" "pvd_times $tmp/a"
# The interval from the case (time.checkpoint_every, steps), and the command line winning over it.
ck() { ls "$1"/checkpoints/ 2>/dev/null | tr '\n' ' '; }
"$talus" run "$case_file" --out "$tmp/k" --force -q --max-steps 60 -j 1 --set time.checkpoint_every=25
check "time.checkpoint_every=25: checkpoints at 50 and the end (60), got: $(ck "$tmp/k")" \
  "[ \"\$(ck $tmp/k)\" = 'checkpoint_000000050.bin checkpoint_000000060.bin ' ]"
check "time.checkpoint_every is in case.resolved.yaml" "grep -q '^  checkpoint_every: 25$' $tmp/k/case.resolved.yaml"
"$talus" run "$case_file" --out "$tmp/k" -q --max-steps 80 --restart -j 1 --set time.checkpoint_every=25
check "a restart keeps the case's interval (75 and the end, 80), got: $(ck "$tmp/k")" \
  "[ \"\$(ck $tmp/k)\" = 'checkpoint_000000075.bin checkpoint_000000080.bin ' ]"
"$talus" run "$case_file" --out "$tmp/k2" --force -q --max-steps 50 -j 1 --set time.checkpoint_every=25 \
  --checkpoint-every 20
check "--checkpoint-every 20 wins over the case's 25 (40 and the end, 50), got: $(ck "$tmp/k2")" \
  "[ \"\$(ck $tmp/k2)\" = 'checkpoint_000000040.bin checkpoint_000000050.bin ' ]"
check "the command line's interval is in case.resolved.yaml" "grep -q '^  checkpoint_every: 20$' $tmp/k2/case.resolved.yaml"
"$talus" run "$case_file" --out "$tmp/k3" --force -q --max-steps 30 -j 1 --set time.checkpoint_every=10 \
  --checkpoint-every 0
check "--checkpoint-every 0 turns the case's checkpoints off" "[ ! -e $tmp/k3/checkpoints ] && [ -f $tmp/k3/run.json ]"
"$talus" run "$case_file" --out "$tmp/k4" --force -q --max-steps 3 -j 1 --checkpoint-every -5 2> "$tmp/k4.err"
check "--checkpoint-every -5 is a usage error (exit 1)" "[ $? -eq 1 ] && grep -qi 'checkpoint-every' $tmp/k4.err"
# With multigrid the solver keeps a hierarchy's coarse levels between steps; each checkpoint
# drops them, so a restart ends byte for byte like a run that wrote the same checkpoints (step
# 67 is off the schedule of new hierarchies, 1, 11, ..., so the test fails without the drop).
amg=(--set numerics.preconditioner=amg --set numerics.amg_setup_interval=10 -j 1)
"$talus" run "$case_file" --out "$tmp/m" --force -q --max-steps 67 --checkpoint-every 67 "${amg[@]}"
"$talus" run "$case_file" --out "$tmp/m" -q --max-steps 120 --restart --checkpoint-every 67 "${amg[@]}"
check "multigrid restart exits 0" "[ $? -eq 0 ]"
"$talus" run "$case_file" --out "$tmp/n" --force -q --max-steps 120 --checkpoint-every 67 "${amg[@]}"
check "multigrid: same final frame bytes as the run with the same checkpoints" \
  "cmp -s $tmp/m/$(last "$tmp/m") $tmp/n/$(last "$tmp/n")"
# A corrupted newest checkpoint is skipped with a warning naming it; with none valid, exit 3.
cp -r "$tmp/a" "$tmp/c"
for f in "$tmp"/c/checkpoints/*.bin; do printf 'garbage' > "$f"; done
"$talus" run "$case_file" --out "$tmp/c" -q --max-steps 130 --restart -j 1 2> "$tmp/c.err"
code=$?
check "all checkpoints broken: exit 3" "[ $code -eq 3 ]"
check "message names the checkpoint" "grep -q 'checkpoint_' $tmp/c.err"
finish
