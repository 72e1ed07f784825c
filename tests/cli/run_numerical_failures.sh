#!/usr/bin/env bash
# Numerical trouble stops the run with a reason (issue 3): each case below is provoked on
# purpose; each must exit 4, name the cause, step and time, and leave the failure state, the
# series written so far and run.json (status "failed") in the output folder.
set -u
talus=$1
case_file=$2
source "$(dirname "$0")/check_lib.sh"
provoke() {  # name, expected message part, overrides...
  local name=$1 want=$2; shift 2
  local d="$tmp/$name"
  "$talus" run "$case_file" --out "$d" --force -q -j 1 --end-time 0.5 "$@" 2> "$d.err"
  local code=$?
  check "$name: exit 4" "[ $code -eq 4 ]"
  check "$name: message names the cause" "grep -q '$want' $d.err"
  check "$name: message names the step and time" "grep -q 'at step [0-9]*, t = ' $d.err"
  check "$name: failure state written" "[ -s $d/failure_state.vtu ]"
  check "$name: run.json says failed" "grep -q '\"status\": \"failed\"' $d/run.json"
  check "$name: the PVD still opens (closing tag)" "grep -q '</VTKFile>' $d/particles.pvd"
}
provoke ppe-not-converged "did not converge" --set numerics.ppe_max_iterations=1
provoke courant-too-high "Courant number" --set numerics.dt_fixed=0.01
check "courant-too-high: offending particles written" "[ -s $tmp/courant-too-high/failure_particles.vtu ]"
provoke time-step-collapse "fell below dt_min" --set numerics.dt_min=9e-4
# Particles leaving the domain (gravity turned upwards, the domain cut above the open tank):
# stop by default, warn when asked.
provoke lost-particles "have left the domain" --set domain.max=[1.05,0.62] --set gravity=[0,9.81] --set time.end=0.5
d="$tmp/lost-warn"
"$talus" run "$case_file" --out "$d" --force -q -j 1 --end-time 0.5 --set domain.max=[1.05,0.62] --set gravity=[0,9.81] \
  --set numerics.on_lost_particles=warn 2> "$d.err"
code=$?
check "lost-particles warn: exit 0" "[ $code -eq 0 ]"
check "lost-particles warn: one warning" "[ \$(grep -c 'left the domain' $d.err) -eq 1 ]"
check "lost-particles warn: run.json lists it" "grep -q 'left the domain' $d/run.json"
finish
