#!/usr/bin/env bash
# Friction sweep of a solid case (default: the paper's collapse, cases/paper/solid2.yaml; the
# quasi-static test is cases/repose-gate/case.yaml): runs it for each friction coefficient in MUS
# (default 0.1 .. 0.8) to settling or END seconds (default: the case's end time) at particle
# spacing SPACING (m, default: the case's), measures the angle with `talus repose`, writes a
# Markdown table to stdout and the plot tan(theta) against mu to OUT/repose_sweep.png. JOBS
# (default 1) runs that many frictions side by side, each on one OpenMP thread. SETS (default
# none) passes more case settings, KEY=VALUE separated by spaces, to every run.
#   scripts/repose_sweep.sh TALUS OUT [CASE]
set -euo pipefail
talus=${1:-build/talus}
out=${2:-results/repose-sweep}
case_file=${3:-cases/paper/solid2.yaml}
mus=${MUS:-0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8}
py=/usr/bin/python3
mkdir -p "$out"
extra=()
[ -n "${END:-}" ] && extra+=(--end-time "$END")
[ -n "${SPACING:-}" ] && extra+=(--set "particle_spacing=$SPACING")
for kv in ${SETS:-}; do extra+=(--set "$kv"); done
jobs=${JOBS:-1}
run_one() {  # mu
  local d="$out/mu-$1"
  # A run that stops on a numerical failure still leaves its frames; the table says so.
  if ! "$talus" run "$case_file" --out "$d" --force -q "${extra[@]}" \
    --set "materials.soil.friction_coefficient=$1" 2> "$d.stderr"; then
    echo "warning: mu = $1 stopped early: $(head -c 300 "$d.stderr")" >&2
  fi
  "$talus" repose "$d" > /dev/null
}
runs=()
pids=()
for mu in $mus; do
  runs+=("$out/mu-$mu")
  if [ "$jobs" -le 1 ]; then
    run_one "$mu"
    continue
  fi
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  OMP_NUM_THREADS=1 run_one "$mu" &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || true; done
$py - "${runs[@]}" <<'PY'
import json, math, sys
print("| mu | t (s) | angle (deg) | atan(mu) (deg) | tan(theta)/mu | upper / lower half (deg) | runout (Lf-L0)/L0 | height / L0 | wedge | largest solid speed (m/s) |")
print("|---|---|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    r = json.load(open(d + "/repose.json"))
    mu = r["friction_coefficient"]
    ratio = r["tan_theta_over_mu"]  # null for a standing face
    print(f"| {mu:.1f} | {r['time_s']:.2f} | {r['angle_deg']:.1f} | {math.degrees(math.atan(mu)):.1f} | {'-' if ratio is None else f'{ratio:.2f}'} | "
          f"{r['upper_angle_deg']:.1f} / {r['lower_angle_deg']:.1f} | {r['runout']:.2f} | {r['height_over_L0']:.2f} | "
          f"{'yes' if r['wedge'] else 'no'} | {r['max_solid_speed_m_s']:.2g} |")
PY
$py scripts/figures.py repose-sweep --runs "${runs[@]}" --out "$out/repose_sweep.png" \
  --title "Angle of repose: $(basename "$(dirname "$case_file")")/$(basename "$case_file")" >&2
