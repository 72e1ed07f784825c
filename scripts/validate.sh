#!/usr/bin/env bash
# make validate: the long physics runs (dam breaks to rest) and their tables -> docs/validation.md
set -euo pipefail
talus=${1:-build/talus}
out=${2:-results/validate}
py=/usr/bin/python3
mkdir -p "$out"
"$talus" run cases/paper/fluid2.yaml --out "$out/fluid2" --force --end-time 30 --output-interval 0.02
"$talus" run cases/paper/fluid1.yaml --out "$out/fluid1" --force --end-time 15 --output-interval 0.02
"$talus" run cases/hydrostatic/case.yaml --out "$out/hydrostatic" --force --end-time 3
for c in solid1 solid2; do
  "$talus" run "cases/paper/$c.yaml" --out "$out/$c" --force --end-time 4
  "$talus" repose "$out/$c" > "$out/$c.repose.txt"
done
scripts/repose_sweep.sh "$talus" "$out/repose-sweep" > "$out/repose-sweep.md"
# The quasi-static test (issue 5): the gate, at the paper's l0 and at half of it.
MUS="0.2 0.4 0.6 0.8" scripts/repose_sweep.sh "$talus" "$out/gate-5mm" cases/repose-gate/case.yaml \
  > "$out/gate-5mm.md"
MUS="0.2 0.4 0.6 0.8" SPACING=0.0025 scripts/repose_sweep.sh "$talus" "$out/gate-2.5mm" \
  cases/repose-gate/case.yaml > "$out/gate-2.5mm.md"
for c in solid1 solid2; do
  "$talus" run "cases/paper/$c.yaml" --out "$out/$c-2.5mm" --force --end-time 4 \
    --set particle_spacing=0.0025
  "$talus" repose "$out/$c-2.5mm" > "$out/$c-2.5mm.repose.txt"
done
/usr/bin/python3 scripts/figures.py deposits --runs "$out/solid1" "$out/solid2" --labels Solid1 Solid2 \
  --out "$out/deposits.png"
doc=docs/validation.md
{
  echo "# Validation"
  echo
  echo "Written by \`make validate\` on $(date -u +%Y-%m-%d) ($(nproc) cores, $(uname -m))."
  echo "Method choices behind these numbers: [method-choices.md](method-choices.md)."
  echo
  echo "## Fluid2 dam break against Martin & Moyce (1952)"
  echo
  $py scripts/validate.py martin-moyce "$out/fluid2"
  echo "## Fluid1 dam break"
  echo
  $py scripts/validate.py martin-moyce "$out/fluid1"
  echo "## End states (free surface parallel to the floor once at rest)"
  echo
  $py scripts/validate.py surface "$out/fluid2"
  $py scripts/validate.py surface "$out/fluid1"
  echo "## Hydrostatic tank"
  echo
  $py scripts/validate.py surface "$out/hydrostatic"
  echo "## Solid collapses (talus repose on the last frame)"
  echo
  for c in solid1 solid2 solid1-2.5mm solid2-2.5mm; do
    echo '```'; cat "$out/$c.repose.txt"; echo '```'
  done
  echo
  echo "## Friction sweep of the collapse (solid2 geometry, mu = 0.1 .. 0.8)"
  echo
  cat "$out/repose-sweep.md"
  echo
  echo "## Quasi-static repose: the gate lifted at 0.05 m/s (cases/repose-gate), l0 = 5 mm"
  echo
  cat "$out/gate-5mm.md"
  echo
  echo "## The gate at l0 = 2.5 mm"
  echo
  cat "$out/gate-2.5mm.md"
  echo
  echo "Figures: \`$out/deposits.png\`, \`$out/repose-sweep/repose_sweep.png\`."
} > "$doc"
cat "$doc"
