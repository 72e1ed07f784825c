#!/usr/bin/env bash
# make demo: runs the paper's fluid cases (Fluid1, Fluid2) to 2 s and writes their figures.
set -euo pipefail
talus=${1:-build/talus}
out=${2:-results/demo}
py=/usr/bin/python3
mkdir -p "$out"
for c in fluid1 fluid2; do
  echo "== $c"
  "$talus" run "cases/paper/$c.yaml" --out "$out/$c" --force --end-time 2.0
done
$py scripts/figures.py snapshots --runs "$out/fluid1" "$out/fluid2" --labels "Fluid1 (nu = 1e-2 m²/s)" \
  "Fluid2 (nu = 1e-6 m²/s)" --times 0.1 0.2 0.4 0.8 --color speed --out "$out/snapshots_fluid.png"
$py scripts/figures.py martin-moyce --runs "$out/fluid2" "$out/fluid1" --labels Fluid2 Fluid1 \
  --L 0.15 --H 0.30 --data ../shared/data --out "$out/martin_moyce.png"
echo "figures: $out/snapshots_fluid.png $out/martin_moyce.png"
echo "open $out/fluid2/particles.pvd in ParaView for the full time series"
