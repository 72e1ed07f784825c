#!/usr/bin/env bash
# make bench: whole-case timings -> docs/performance.md (medians of several runs, with spread).
set -euo pipefail
build=${1:-build}
doc=${2:-docs/performance.md}
talus=$build/talus
py=/usr/bin/python3
reps=${REPS:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
row() {  # threads label case extra-args...
  local threads=$1 label=$2 case=$3; shift 3
  local files=()
  for r in $(seq "$reps"); do
    OMP_NUM_THREADS=$threads "$talus" run "$case" --out "$out/$label-$threads-$r" --force -q "$@"
    files+=("$out/$label-$threads-$r/run.json")
  done
  $py - "$label" "$threads" "${files[@]}" <<'PY'
import json, statistics, sys
label, threads, files = sys.argv[1], sys.argv[2], sys.argv[3:]
runs = [json.load(open(f)) for f in files]
wall = [r["wall_time_s"] for r in runs]
n = sum(r["particles"][k] for k in ("fluid", "solid", "wall", "dummy") for r in runs[:1])
steps = runs[0]["steps"]
med = statistics.median(wall)
ppe = runs[0]["phase_times_s"]["ppe_assemble_solve"]
print(f"| {label} | {threads} | {n} | {steps} | {med:.2f} ({min(wall):.2f}-{max(wall):.2f}) | "
      f"{1e3 * med / steps:.3f} | {n * steps / med:.3g} | {runs[0]['ppe_iterations_per_step']:.1f} | "
      f"{100 * ppe / runs[0]['wall_time_s']:.0f} % |")
PY
}
{
  echo "# Performance"
  echo
  echo "Written by \`make bench\` on $(date -u +%Y-%m-%d): $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), median of $reps runs (min-max in brackets)."
  echo
  echo "paper/fluid2 to t = 1 s with a fixed dt of 2e-4 s (5 000 steps), one output frame at the end."
  echo "Reference: three open-source MPS codes need 76-130 s (15-26 ms per step) for this run on this machine (issue 2)."
  echo
  echo "| case | threads | particles | steps | wall s | ms/step | particle-steps/s | PPE it/step | PPE share |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for t in 1 2; do
    row "$t" fluid2 cases/paper/fluid2.yaml --end-time 1 --output-interval 1 --set numerics.dt_fixed=2e-4
  done
  echo
  echo "paper/fluid2 to t = 1 s with the adaptive time step (Courant 0.2, dt_max 1e-3 s):"
  echo
  echo "| case | threads | particles | steps | wall s | ms/step | particle-steps/s | PPE it/step | PPE share |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for t in 1 2; do
    row "$t" fluid2-adaptive cases/paper/fluid2.yaml --end-time 1 --output-interval 1
  done
  echo
  echo "## Micro benchmarks (Google Benchmark, 1 thread, median of 3 repetitions)"
  echo
  echo "Scaled dam break: the paper's column and tank at l0 = 5 mm / s in 2D (10 mm / s in 3D); the argument is s (and 1 for solids in whole_step)."
  echo
  echo '```'
  OMP_NUM_THREADS=1 "$build/bench/talus_bench" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 2>&1 | grep -v '^\*\*\*WARNING'
  echo '```'
} > "$doc"
cat "$doc"
