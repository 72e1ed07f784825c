#!/usr/bin/env bash
# Friction sweep of the paper's solid collapse (cases/paper/solid2.yaml with mu = 0.1 .. 0.8):
# runs each to settling (or END seconds), measures the angle with `talus repose`, writes a
# Markdown table to stdout and the plot tan(theta) against mu to OUT/repose_sweep.png.
set -euo pipefail
talus=${1:-build/talus}
out=${2:-results/repose-sweep}
end=${END:-3.0}
py=/usr/bin/python3
mkdir -p "$out"
runs=()
for mu in 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8; do
  d="$out/mu-$mu"
  "$talus" run cases/paper/solid2.yaml --out "$d" --force -q --end-time "$end" \
    --set "materials.soil.friction_coefficient=$mu"
  "$talus" repose "$d" > /dev/null
  runs+=("$d")
done
$py - "${runs[@]}" <<'PY'
import json, math, sys
print("| mu | angle (deg) | atan(mu) (deg) | tan(theta)/mu | upper / lower half (deg) | runout (Lf-L0)/L0 | height / L0 | wedge | largest solid speed (m/s) |")
print("|---|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    r = json.load(open(d + "/repose.json"))
    mu = r["friction_coefficient"]
    print(f"| {mu:.1f} | {r['angle_deg']:.1f} | {math.degrees(math.atan(mu)):.1f} | {r['tan_theta_over_mu']:.2f} | "
          f"{r['upper_angle_deg']:.1f} / {r['lower_angle_deg']:.1f} | {r['runout']:.2f} | {r['height_over_L0']:.2f} | "
          f"{'yes' if r['wedge'] else 'no'} | {r['max_solid_speed_m_s']:.2g} |")
PY
$py scripts/figures.py repose-sweep --runs "${runs[@]}" --out "$out/repose_sweep.png" >&2
