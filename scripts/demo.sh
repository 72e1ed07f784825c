#!/usr/bin/env bash
# make demo: runs the paper's four cases (Fluid1, Fluid2, Solid1, Solid2; Kim, Yu & Ahn 2018
# table 1) to 2 s and writes their figures to the output folder.
set -euo pipefail
talus=${1:-build/talus}
out=${2:-results/demo}
py=/usr/bin/python3
mkdir -p "$out"
for c in fluid1 fluid2 solid1 solid2; do
  echo "== $c"
  "$talus" run "cases/paper/$c.yaml" --out "$out/$c" --force --end-time 2.0
done
for c in solid1 solid2; do "$talus" repose "$out/$c"; done
$py scripts/figures.py snapshots --runs "$out/fluid1" "$out/fluid2" "$out/solid1" "$out/solid2" \
  --labels "(a) Fluid1, nu = 1e-2 m²/s" "(b) Fluid2, nu = 1e-6 m²/s" "(c) Solid1, mu = 0.2" \
  "(d) Solid2, mu = 0.4" --times 0.1 0.2 0.4 0.8 2.0 --color speed --xlim -0.02 1.02 \
  --ylim -0.02 0.4 --out "$out/snapshots.png"
$py scripts/figures.py martin-moyce --runs "$out/fluid2" "$out/fluid1" --labels Fluid2 Fluid1 \
  --L 0.15 --H 0.30 --data ../shared/data --out "$out/martin_moyce.png"
$py scripts/figures.py deposits --runs "$out/solid1" "$out/solid2" --labels Solid1 Solid2 \
  --out "$out/deposits.png"
# Eq. 11 of the paper, tan(theta) = mu: the quasi-static gate test over the friction coefficient,
# to 9 s (2 s after the gate stops), two frictions at a time. The case's time step (2.5e-4 s, see
# cases/repose-gate/README.md) makes this the long part of the demo, about 20 minutes on 2 cores
# (an estimate: single 5 mm runs took about 10 minutes to 11 s on shared cores); GATE=0 leaves it
# out.
if [ "${GATE:-1}" != 0 ]; then
  echo "== repose-gate (mu 0.2, 0.4, 0.6, 0.8; about 20 minutes; GATE=0 skips it)"
  MUS="0.2 0.4 0.6 0.8" JOBS=2 END=9 scripts/repose_sweep.sh "$talus" "$out/repose-gate" \
    cases/repose-gate/case.yaml | tee "$out/repose-gate.md"
fi
echo
echo "figures: $out/snapshots.png (paper fig. 4 a-d), $out/martin_moyce.png, $out/deposits.png,"
echo "  $out/repose-gate/repose_sweep.png (tan(theta) against mu, the gate test)"
echo "open $out/<case>/particles.pvd in ParaView for the full time series"
