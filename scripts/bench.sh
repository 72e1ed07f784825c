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
# steprow threads label case scale extra-args...: K steps, per-step cost from the phase times,
# peak RSS from /usr/bin/time; median over $reps runs.
steprow() {
  local threads=$1 label=$2 case=$3; shift 4
  local files=()
  for r in $(seq "$reps"); do
    local d="$out/$label-$threads-$r"
    mkdir -p "$d"
    OMP_NUM_THREADS=$threads /usr/bin/time -f "%M" -o "$out/$label-$threads-$r.rss" \
      "$talus" run "$case" --out "$d" --force -q --output-interval 1e9 "$@"
    files+=("$d/run.json")
  done
  $py - "$label" "$threads" "${files[@]}" <<'PY'
import json, statistics, sys
label, threads, files = sys.argv[1], sys.argv[2], sys.argv[3:]
runs = [json.load(open(f)) for f in files]
rss = [int(open(f[:-len("/run.json")] + ".rss").read().split()[-1]) for f in files]
n = sum(runs[0]["particles"][k] for k in ("fluid", "solid", "wall", "dummy"))
steps = runs[0]["steps"]
ms = [1e3 * sum(r["phase_times_s"].values()) / r["steps"] for r in runs]
med = statistics.median(ms)
rng = f" ({min(ms):.3g}-{max(ms):.3g})" if len(ms) > 1 else ""
mem = max(rss) * 1024
print(f"| {label} | {threads} | {n} | {steps} | {med:.3g}{rng} | {n / (med * 1e-3):.3g} | "
      f"{runs[0]['ppe_iterations_per_step']:.1f} | {mem / 2**20:.0f} | {mem / n:.0f} |")
PY
}
{
  echo "# Performance"
  echo
  echo "Written by \`make bench\` on $(date -u +%Y-%m-%d): $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), median of $reps runs (min-max in brackets)."
  echo
  echo "paper/fluid2 to t = 1 s with a fixed dt of 2e-4 s (5 000 steps), one output frame at the end;"
  echo "the label names the preconditioner (ic0: incomplete-cholesky, the default)."
  echo "Reference: three open-source MPS codes need 76-130 s (15-26 ms per step) for this run on this machine (issue 2)."
  echo
  echo "| case | threads | particles | steps | wall s | ms/step | particle-steps/s | PPE it/step | PPE share |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for t in 1 2; do
    row "$t" fluid2-amg cases/paper/fluid2.yaml --end-time 1 --output-interval 1 --set numerics.dt_fixed=2e-4 \
      --set numerics.preconditioner=amg
  done
  row 1 fluid2-jacobi cases/paper/fluid2.yaml --end-time 1 --output-interval 1 --set numerics.dt_fixed=2e-4 \
    --set numerics.preconditioner=jacobi
  row 1 fluid2-ic0 cases/paper/fluid2.yaml --end-time 1 --output-interval 1 --set numerics.dt_fixed=2e-4 \
    --set numerics.preconditioner=incomplete-cholesky
  echo
  echo "paper/fluid2 to t = 1 s with the adaptive time step (Courant 0.2, dt_max 1e-3 s):"
  echo
  echo "| case | threads | particles | steps | wall s | ms/step | particle-steps/s | PPE it/step | PPE share |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for t in 1 2; do
    row "$t" fluid2-adaptive-amg cases/paper/fluid2.yaml --end-time 1 --output-interval 1 \
      --set numerics.preconditioner=amg
  done
  row 1 fluid2-adaptive-ic0 cases/paper/fluid2.yaml --end-time 1 --output-interval 1 \
    --set numerics.preconditioner=incomplete-cholesky
  echo
  echo "## Paper solid cases (issue 5)"
  echo
  echo "cases/paper/solid1.yaml and solid2.yaml run as shipped (adaptive dt; they stop once settled,"
  echo "else at the end time of 4 s), 1 thread, one run each; shares of the summed phase times."
  echo
  echo "| case | particles | steps | end (s) | status | wall s | ms/step | friction share | overburden share | PPE share | neighbours share |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  for c in solid1 solid2; do
    OMP_NUM_THREADS=1 "$talus" run "cases/paper/$c.yaml" --out "$out/$c" --force -q
    $py - "$c" "$out/$c/run.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[2]))
p = r["phase_times_s"]
tot = sum(p.values())
n = sum(r["particles"][k] for k in ("fluid", "solid", "wall", "dummy"))
share = lambda k: f"{100 * p.get(k, 0) / tot:.0f} %"
print(f"| {sys.argv[1]} | {n} | {r['steps']} | {r['end_time_s']:.2f} | {r['status']} | "
      f"{r['wall_time_s']:.1f} | {r['ms_per_step']:.2f} | {share('friction')} | {share('overburden')} | "
      f"{share('ppe_assemble_solve')} | {share('neighbors')} |")
PY
  done
  # Whole-case throughput against resolution, thread scaling, peak memory, the 1e6-particle 3D
  # dam break. A few steps from the initial state give the per-step cost at the finer
  # resolutions (a whole run to t = 1 s at l0/8 would take hours); the cost per step is the sum
  # of the phase times over the steps (setup and the initial output frame excluded).
  echo
  echo "## Whole-case throughput against resolution (1 thread)"
  echo
  echo "paper/fluid2 and paper/solid1 with l0 = 5 mm / s, as shipped (adaptive dt; preconditioner named in the label),"
  echo "the first K steps from the initial state, median of $reps runs (min-max), /usr/bin/time for peak"
  echo "memory. ms/step is the sum of the step's phase times (setup and output excluded)."
  echo
  echo "| case | s | particles | steps K | ms/step | particle-steps/s | PPE it/step | peak RSS MiB | bytes/particle |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for c in fluid2 solid1; do
    for s in 1 2 4 8; do
      k=$((s == 1 ? 400 : s == 2 ? 200 : s == 4 ? 60 : 20))
      steprow "1" "$c-s$s-amg" "cases/paper/$c.yaml" "$s" --max-steps "$k" \
        --set particle_spacing="$($py -c "print(0.005 / $s)")" --set numerics.preconditioner=amg
    done
  done
  echo
  echo "## Thread scaling (paper/fluid2 at l0/4, 34 098 particles)"
  echo
  echo "The first 60 steps from the initial state with 1 and 2 threads, median of $reps runs; speedup ="
  echo "1-thread ms/step / 2-thread ms/step. Another user's single-threaded job shared the machine"
  echo "(load average at the start: $(cut -d' ' -f1 /proc/loadavg)), so two threads compete with it for the second core."
  echo
  echo "| case | threads | particles | steps K | ms/step | particle-steps/s | PPE it/step | peak RSS MiB | bytes/particle |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for pc in incomplete-cholesky amg jacobi; do
    for t in 1 2; do
      steprow "$t" "fluid2-s4-$pc" cases/paper/fluid2.yaml 4 --max-steps 60 \
        --set particle_spacing=0.00125 --set numerics.preconditioner=$pc
    done
  done
  echo
  echo "## Peak memory and the large cases (1 thread, a few steps, one run each)"
  echo
  echo "Peak resident set (/usr/bin/time) over the particle count, setup and the initial output frame"
  echo "included: 2D, paper/fluid2 at l0/16; 3D, cases/dam-break-3d at l0 = 1.5 mm (about 1.06e6"
  echo "particles)."
  echo
  echo "| case | threads | particles | steps K | ms/step | particle-steps/s | PPE it/step | peak RSS MiB | bytes/particle |"
  echo "|---|---|---|---|---|---|---|---|---|"
  reps=1 steprow 1 fluid2-s16-amg cases/paper/fluid2.yaml 16 --max-steps 5 --set particle_spacing=0.0003125 \
    --set numerics.preconditioner=amg
  for pc in amg incomplete-cholesky; do
    reps=1 steprow 1 "dam-break-3d-1e6-$pc" cases/dam-break-3d/case.yaml 1 --max-steps 3 \
      --set particle_spacing=0.0015 --set numerics.preconditioner=$pc
  done
  OMP_NUM_THREADS=1 "$build/bench/talus_bench" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
    --benchmark_out="$out/bench.json" --benchmark_out_format=json > "$out/bench.txt" 2>&1
  echo
  echo "## Pressure solve against N (scaled 2D dam break, 1 thread)"
  echo
  echo "The PPE of the 21st step of the 2D fluid dam break at l0 = 5 mm / s, assembled once per s and"
  echo "solved to the default tolerance (1e-8) by \`ppe_setup_solve\`; preconditioner setup alone by"
  echo "\`ppe_setup\`. Iterations are deterministic: *warm* from P^n as in the run, *cold* from 0 (the"
  echo "warm start gets better with s because the stabilising viscosity limits dt to ~l0^2, so the cold"
  echo "count is the one that shows the preconditioner). Times: median of 3 repetitions on a shared"
  echo "machine; the solve is setup + iterations."
  echo
  $py - "$out/bench.json" <<'PY'
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
med = {r["run_name"]: r for r in runs if r.get("aggregate_name") == "median"}
names = {0: "jacobi", 1: "incomplete-cholesky", 2: "amg"}
print("| s | particles | unknowns | jacobi it warm / cold | ic0 it warm / cold | amg it warm / cold "
      "| jacobi ms | ic0 setup ms | ic0 ms | amg setup ms | amg ms | amg levels, op. complexity "
      "| ic0 ms / amg ms |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for s in (1, 2, 4, 8, 16):
    solve = {pc: med.get(f"ppe_setup_solve/{s}/{pc}") for pc in names}
    setup = {pc: med.get(f"ppe_setup/{s}/{pc}") for pc in names}
    if solve[2] is None:
        continue
    def its(pc):
        r = solve[pc]
        return "-" if r is None else f"{r['iterations']:.0f} / {r['cold_iterations']:.0f}"
    def ms(r):
        return "-" if r is None else f"{r['real_time']:.3g}"
    ratio = (f"{solve[1]['real_time'] / solve[2]['real_time']:.2f}"
             if solve[1] is not None else "-")
    print(f"| {s} | {solve[2]['N']:.0f} | {solve[2]['unknowns']:.0f} | {its(0)} | {its(1)} | {its(2)} "
          f"| {ms(solve[0])} | {ms(setup[1])} | {ms(solve[1])} | {ms(setup[2])} | {ms(solve[2])} "
          f"| {setup[2]['levels']:.0f}, {setup[2]['op_complexity']:.2f} | {ratio} |")
PY
  echo
  echo "Jacobi is not run at s = 16 (thousands of iterations)."
  echo
  echo "## Micro benchmarks (Google Benchmark, 1 thread, median of 3 repetitions)"
  echo
  echo "Scaled dam break: the paper's column and tank at l0 = 5 mm / s in 2D (10 mm / s in 3D); the"
  echo "first argument is s. whole_step: s, solids (0/1), preconditioner; ppe_setup and ppe_setup_solve:"
  echo "s, preconditioner (0 jacobi, 1 incomplete-cholesky, 2 amg)."
  echo
  echo '```'
  grep -v '^\*\*\*WARNING' "$out/bench.txt"
  echo '```'
} > "$doc"
cat "$doc"
