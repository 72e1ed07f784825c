#!/usr/bin/env bash
# make validate: the long physics runs (dam breaks to rest, solids) and their tables ->
# docs/validation-generated.md (docs/validation.md is the curated page; it cites these runs)
set -euo pipefail
talus=${1:-build/talus}
out=${2:-results/validate}
py=/usr/bin/python3
# One thread, as the verification tests and the tables of docs/validation.md: on another thread
# count the sums and the friction's sweeps run in another order, and a chaotic run (a collapse)
# is then another member of its ensemble (docs/solid-model.md, session 20).
export OMP_NUM_THREADS=1
mkdir -p "$out"
# Front and height against Martin & Moyce: the first 0.4 s, finely sampled ...
"$talus" run cases/paper/fluid2.yaml --out "$out/fluid2" --force --end-time 0.4 --output-interval 0.005
"$talus" run cases/paper/fluid1.yaml --out "$out/fluid1" --force --end-time 0.4 --output-interval 0.005
# ... and the end states, a frame a second (fluid1 is at rest from about 12 s, fluid2 still
# sloshes at 60 s: docs/validation.md).
"$talus" run cases/paper/fluid2.yaml --out "$out/fluid2-rest" --force --end-time 60 --output-interval 1
"$talus" run cases/paper/fluid1.yaml --out "$out/fluid1-rest" --force --end-time 40 --output-interval 1
"$talus" run cases/hydrostatic/case.yaml --out "$out/hydrostatic" --force --end-time 3
# The collapses are chaotic (docs/validation.md, session 16): each is run as three members moved
# by a round-off-sized jitter (0, 1e-6, 2e-6 l0) and `talus repose` prints each and the medians.
collapse() {  # collapse CASE SUFFIX [--set ...]: members in $out/CASE$SUFFIX[-jJ]
  local c=$1 sfx=$2 dirs=() j d
  shift 2
  for j in 0 1e-6 2e-6; do
    d="$out/$c$sfx"
    [ "$j" = 0 ] || d="$out/$c$sfx-j$j"
    "$talus" run "cases/paper/$c.yaml" --out "$d" --force --end-time 4 \
      --set geometry.blocks.0.jitter=$j "$@"
    dirs+=("$d")
  done
  "$talus" repose "${dirs[@]}" > "$out/$c$sfx.repose.txt"
}
for c in solid1 solid2; do collapse "$c" ""; done
scripts/repose_sweep.sh "$talus" "$out/repose-sweep" > "$out/repose-sweep.md"
# The quasi-static test (issue 5): the gate, at the paper's l0 and at half of it, two frictions
# at a time. The step is halved with l0 (the friction's time-step error at rest shrinks with
# dt / l0: at 2.5 mm the case's 2.5e-4 s lets the mu = 0.4 heap creep to 0.72 mu, 1.25e-4 s
# holds it at 0.79 mu; docs/solid-model.md, session 24). A 5 mm run takes about 7-10 minutes on
# one core and a 2.5 mm run 1-1.5 hours: this is most of the hours of `make validate`.
MUS="0.2 0.4 0.6 0.8" JOBS=2 scripts/repose_sweep.sh "$talus" "$out/gate-5mm" \
  cases/repose-gate/case.yaml > "$out/gate-5mm.md"
MUS="0.2 0.4 0.6 0.8" JOBS=2 SPACING=0.0025 SETS="numerics.dt_max=1.25e-4" \
  scripts/repose_sweep.sh "$talus" "$out/gate-2.5mm" cases/repose-gate/case.yaml > "$out/gate-2.5mm.md"
for c in solid1 solid2; do collapse "$c" -2.5mm --set particle_spacing=0.0025; done
/usr/bin/python3 scripts/figures.py deposits --runs "$out/solid1" "$out/solid2" --labels Solid1 Solid2 \
  --out "$out/deposits.png"
doc=docs/validation-generated.md
{
  echo "# Validation runs (generated)"
  echo
  echo "The tables of the last \`make validate\`; the curated page with the analysis is"
  echo "[validation.md](validation.md)."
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
  $py scripts/validate.py surface "$out/fluid2-rest"
  $py scripts/validate.py surface "$out/fluid1-rest"
  echo "## Hydrostatic tank"
  echo
  $py scripts/validate.py surface "$out/hydrostatic"
  echo "## Solid collapses (three members each, jitter 0 / 1e-6 / 2e-6 l0: talus repose on their last frames, then the medians)"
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
  echo "## The gate at l0 = 2.5 mm (dt_max 1.25e-4 s: the case's step halved with l0)"
  echo
  cat "$out/gate-2.5mm.md"
  echo
  echo "Figures: \`$out/deposits.png\`, \`$out/repose-sweep/repose_sweep.png\`."
} > "$doc"
cat "$doc"
