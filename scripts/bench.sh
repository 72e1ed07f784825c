#!/usr/bin/env bash
# make bench: whole-case timings -> docs/performance.md (medians of several runs, with spread).
set -euo pipefail
build=${1:-build}
doc=${2:-docs/performance.md}
talus=$build/talus
py=/usr/bin/python3
reps=${REPS:-3}
notes=docs/performance-notes.md  # hand-written; appended to $doc at the end
[ -f "$notes" ] || { echo "bench.sh: $notes is missing (run from the project folder)" >&2; exit 1; }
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
      "$talus" run "$case" --out "$d" --force -q --end-time 1e9 --output-interval 1e9 "$@"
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
# How fast the two cores exchange signals at the start (the pool's loop over 3 138 values on two
# threads, median of 3): two-thread figures on a shared virtual machine depend on it.
pool_us() {
  "$build/bench/talus_bench" --benchmark_filter='^pool/2/0/' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null |
    $py -c 'import json, sys
b = [b for b in json.load(sys.stdin)["benchmarks"] if b.get("aggregate_name") == "median"][0]
print("%.2f" % b["real_time"])'
}
{
  echo "# Performance"
  echo
  echo "Written by \`make bench\` on $(date -u +%Y-%m-%d): $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), median of $reps runs (min-max in brackets)."
  echo
  echo "paper/fluid2 to t = 1 s with a fixed dt of 2e-4 s (5 000 steps), one output frame at the end;"
  echo "the label names the preconditioner (amg: multigrid with its levels kept between steps, which the default auto picks at this size since session 16; ic0: incomplete-cholesky, the pick before; mic0: modified-incomplete-cholesky)."
  echo "Reference: three open-source MPS codes need 76-130 s (15-26 ms per step) for this run on this machine (issue 2)."
  echo "The two-thread rows depend on the hour: the pool's loop on two threads (\`pool/2/0\`) took $(pool_us) us"
  echo "before these tables (0.5 us in a good hour, about 2 us in a slow one; docs/performance-notes.md, session 26)."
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
  row 1 fluid2-mic0 cases/paper/fluid2.yaml --end-time 1 --output-interval 1 --set numerics.dt_fixed=2e-4 \
    --set numerics.preconditioner=modified-incomplete-cholesky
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
  cat <<'MD'
## Profile of the paper/fluid2 step and what the perf2 optimisations bought

Measured by hand on 2026-12-15 (not regenerated by `make bench`; the commands are given). The
machine was shared with other users' simulations throughout (load average 2-6 on 2 cores), so
every figure is a median of interleaved runs and the spread is wide.

Profile: `OMP_NUM_THREADS=1 perf record build/talus run cases/paper/fluid2.yaml --out DIR --end-time
0.3 --output-interval 1 --set numerics.dt_fixed=2e-4` (1500 steps), self time per function:

| function | before perf2 | after perf2 |
|---|---|---|
| neighbour search (`NeighborSearch::build`) | 28.3 % | 17.4 % |
| IC(0) triangular sweeps (`apply_preconditioner`) | 20.4 % | 28.0 % |
| CG: A p, dot products, vector updates | 13.6 % (SpMV 9.9, dots 2.6, updates 1.1) | 20.1 % (fused) |
| IC(0) factorisation (`factor_ic0`) | 8.8 % | 10.0 % |
| PPE assembly (matrix and divergence) | 5.6 % | 8.0 % |
| corrector gradient | 2.9 % | 4.0 % |
| OpenMP runtime (loops below the parallel threshold) | 3.6 % | 0 % |
| malloc / free / memset (per-row vectors of the IC(0) factor) | 4.5 % | 0.8 % |

Phase shares of the whole run before perf2 (run.json, 5000 steps at fixed dt 2e-4 s): PPE
assemble + solve 55 %, neighbour lists (two per step) 34 %, corrector 4 %, viscosity and
predictor 3 %, number density and free surface 2 %, collisions 1 %.

| change (commit) | effect | measured with |
|---|---|---|
| neighbour search: each grid row of the 3 x 3 block is one contiguous run of a cell-sorted copy of the positions (c457e3a, first half) | neighbours 1.18 -> 0.91 ms/step; step 3.88 (3.74-4.34) -> 3.58 (3.48-3.62) ms | fluid2 to t = 0.3 s, fixed dt, 3 runs each |
| ... and candidates compacted without a branch, scratch kept between builds (c457e3a) | neighbours 0.91 -> 0.65 ms/step; step 3.58 -> 3.40 (3.32-3.89) ms | same |
| IC(0) factor without per-row allocations; CG fuses A p with p.q and the x, r update with r.r; loops below the threshold skip the OpenMP runtime (1c38024) | `ppe_setup/1/1` (IC(0) factor) 0.308 -> 0.137 ms; `ppe_setup_solve/1/1` 2.59 -> 1.99 ms (an earlier interleaved pair under a changing load: 2.35 -> 2.51, inconclusive for the fusion alone) | micro benchmarks, 5 repetitions, medians |
| one-thread neighbour search fills the list in place; list grows by an estimate, not by doubling; VTU file composed in one exactly sized buffer (f0ec16b, e2d13d4, c9a6e48, a166dad) | peak memory 2D (fluid2 at l0/16, 481 938 particles) 1370 -> 1214 bytes/particle; 3D (dam-break-3d, l0 = 2.5 mm, 299 228 particles) 2073 -> 1420 bytes/particle | `/usr/bin/time -f %M`, 2 steps, AMG |
| AMG: the PPE writes its rows as lower part, diagonal, upper part when AMG is used, and every coarse operator is reordered so, so that the Gauss-Seidel sweeps read each level in place instead of from a reordered copy; the Galerkin scratch (A P) is released after each setup (session 5) | peak memory 2D (fluid2 at l0/16) 1215 -> 946 bytes/particle, at l0/8 1222 -> 944; 3D (dam-break-3d, l0 = 2.5 mm) 1421 -> 1187; PPE at l0/4 23.7-25.0 -> 23.5-27.9 ms/step, at l0/8 125-127 -> 122-124 (the copy gone saves what re-allocating the scratch costs) | `/usr/bin/time -f %M`, 2 steps, AMG; PPE phase of the first 60 / 15 steps, 3 / 2 interleaved runs |
| IC(0) sweeps multiplying by a stored inverse diagonal (1fe999a, **reverted** in 0b53eec) | solve 1.6 -> 1.22 ms at 3k particles, but round-off changed the solid2 collapse enough to fail a verification test (docs/method-choices.md) | - |

All kept changes leave the IC(0) path bit for bit unchanged at a given thread count (VTU frames
of fluid2 after 500 steps compared with `cmp`). The in-place AMG layout changes AMG runs by
round-off only (the matrix rows are summed in another order); before it, AMG was unchanged too.

Whole run, before against after: paper/fluid2 to t = 1 s, fixed dt 2e-4 s (5000 steps), default
IC(0), 1 thread, 3 interleaved runs, load average 4.4-5.8: **5.19 ms/step (4.85-5.77) before,
3.34 ms/step (2.51-3.67) after**, 1.55 x; neighbours 1.64-1.94 -> 0.47-0.70 ms/step, PPE
2.70-3.24 -> 1.68-2.43 ms/step. The whole 5000-step run takes about 17 s: the target of 4 s
(0.8 ms/step) is **not met**; it is still 4.5-6 x faster than the open-source codes measured
(76-130 s).

## The floor: the least work a step must do

paper/fluid2 at l0: 3 138 particles, 33 200 directed neighbour pairs (10.6 a particle), a PPE of
~1 800-2 250 unknowns and ~20 000-25 000 nonzeros. At this size every array fits in the 512 KiB
L2 cache, so the floor is set by arithmetic and latency, not by memory traffic. Unit costs
measured here (micro benchmarks, CPU time): a pair pass of the simplest kind (number density)
1.3 ns per pair; the matrix-vector product ~0.6 ns per nonzero; a cell-grid candidate check ~2 ns.

| part | least work | cost at the unit costs | now |
|---|---|---|---|
| pair passes: density at x^n and x*, viscosity, collisions, PPE assembly + divergence, gradient + corrective matrix | 6 x 33 200 pairs | 0.26 ms | ~0.6-0.8 ms (9 passes, some with 2 x 2 matrices) |
| neighbour search | one build (a Verlet list with a skin could even amortise it), ~125 000 candidate checks | 0.13-0.25 ms | 0.47-0.70 ms (two builds) |
| PPE to 1e-8 | ~10 iterations of a multigrid-preconditioned CG, ~4 passes over the nonzeros each, + setup | ~0.5-0.6 ms | 1.7-2.4 ms (IC(0): 30 iterations, factor every step) |
| **step** | | **~0.9-1.1 ms** | **3.3 ms (2.5-3.7)** |

So the code is about 3 x above the floor of this algorithm at the paper size, and the 0.8 ms/step
target lies below the floor as estimated: it needs a cheaper pressure solve per step (fewer
iterations, e.g. a looser tolerance, which must first be shown to keep the Martin & Moyce
agreement; or a preconditioner hierarchy reused across steps), not only faster loops.
At 1e6 particles in 3D (~30 neighbours, ~27 nonzeros a row) memory traffic sets the floor: a pair
pass reads ~12 bytes a pair (index and r^2), 360 MB, and a matrix pass ~12 bytes a nonzero,
~320 MB; 6 pair passes and ~15 AMG iterations of ~5 matrix passes each are ~26 GB a step, 2.6 s
at the ~10 GB/s one core streams, ~1.5 s with both cores. The 1e6 step measured when this was
written was ~3 x above that.

Where the step stood in session 26 (2026-12-25, the tables `make bench` wrote that day): the paper-size
step took 1.30 ms on one thread (fluid2-amg at fixed dt, 8.5 PPE iterations a step), 1.2-1.4 x
the ~0.9-1.1 ms floor estimated above. The 4 s target (0.8 ms a step) lies below that floor on one
thread, so it needs 1.6 x or more from the second thread, which this host gives only in its good
hours (session 21: 4.23-4.30 s on two threads; that day's two-thread rows were taken with the
pool's loop, `pool/2/0`, at 1.7-1.9 us, against 0.5 us in a good hour). The 1e6-particle 3D step
took 1.83 s on one thread, less than the 2.6 s estimated above, so that traffic estimate is high.

MD
  echo
  echo "## Paper solid cases (issue 5)"
  echo
  echo "cases/paper/solid1.yaml and solid2.yaml run as shipped (adaptive dt; they stop once settled,"
  echo "else at the end time of 4 s), on 1 and 2 threads, one run each; shares of the summed phase times."
  echo "The two thread counts are two members of the collapse's ensemble (the sums and the friction's"
  echo "sweep order differ), so their step counts differ: compare ms/step."
  echo
  echo "| case | threads | particles | steps | end (s) | status | wall s | ms/step | friction share | overburden share | PPE share | neighbours share |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  for c in solid1 solid2; do
    for t in 1 2; do
      OMP_NUM_THREADS=$t "$talus" run "cases/paper/$c.yaml" --out "$out/$c-$t" --force -q
      $py - "$c" "$t" "$out/$c-$t/run.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[3]))
p = r["phase_times_s"]
tot = sum(p.values())
n = sum(r["particles"][k] for k in ("fluid", "solid", "wall", "dummy"))
share = lambda k: f"{100 * p.get(k, 0) / tot:.0f} %"
print(f"| {sys.argv[1]} | {sys.argv[2]} | {n} | {r['steps']} | {r['end_time_s']:.2f} | {r['status']} | "
      f"{r['wall_time_s']:.1f} | {r['ms_per_step']:.2f} | {share('friction')} | {share('overburden')} | "
      f"{share('ppe_assemble_solve')} | {share('neighbors')} |")
PY
    done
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
  echo "| case | threads | particles | steps K | ms/step | particle-steps/s | PPE it/step | peak RSS MiB | bytes/particle |"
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
  echo "From the initial state with 1 and 2 threads (60 steps; 200 where marked default), median of $reps runs; speedup ="
  echo "1-thread ms/step / 2-thread ms/step. Load average at the start: $(cut -d' ' -f1 /proc/loadavg)"
  echo "(other users' jobs, when there are any, compete with the second thread for its core)."
  echo "Rows marked default ran with the default wait policy (what a user gets: a waiting thread"
  echo "spins for about 0.1 ms, then sleeps; src/talus/core/parallel.cpp) for 200 steps, so that the first step, which allocates every"
  echo "array and sets up the multigrid from scratch, weighs 0.5 % instead of 1.7 %."
  echo "Rows marked passive ran with OMP_WAIT_POLICY=passive (a waiting thread sleeps at once: the"
  echo "least CPU time, and each loop pays a wake-up). When other jobs share the cores, give each"
  echo "run -j 1: a thread the other job has descheduled holds up every barrier (README)."
  echo
  echo "| case | threads | particles | steps K | ms/step | particle-steps/s | PPE it/step | peak RSS MiB | bytes/particle |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for pc in incomplete-cholesky amg; do
    for t in 1 2; do
      OMP_WAIT_POLICY=passive steprow "$t" "fluid2-s4-$pc-passive" cases/paper/fluid2.yaml 4 \
        --max-steps 60 --set particle_spacing=0.00125 --set numerics.preconditioner=$pc
    done
  done
  for t in 1 2; do
    (unset OMP_WAIT_POLICY; steprow "$t" fluid2-s4-amg-default cases/paper/fluid2.yaml 4 \
      --max-steps 200 --set particle_spacing=0.00125 --set numerics.preconditioner=amg)
  done
  echo
  echo "## Peak memory and the large cases (a few steps, one run each)"
  echo
  echo "Peak resident set (/usr/bin/time) over the particle count, setup and the initial output frame"
  echo "included: 2D, paper/fluid2 at l0/16; 3D, cases/dam-break-3d at l0 = 1.5 mm (about 1.06e6"
  echo "particles; AMG, the preconditioner for large cases, docs/method-choices.md). The 1e6 rows count the first"
  echo "step, which also allocates every array (page faults), in the mean over K steps."
  echo
  echo "| case | threads | particles | steps K | ms/step | particle-steps/s | PPE it/step | peak RSS MiB | bytes/particle |"
  echo "|---|---|---|---|---|---|---|---|---|"
  reps=1 steprow 1 fluid2-s16-amg cases/paper/fluid2.yaml 16 --max-steps 5 --set particle_spacing=0.0003125 \
    --set numerics.preconditioner=amg
  reps=1 steprow 1 dam-break-3d-1e6-amg cases/dam-break-3d/case.yaml 1 --max-steps 4 \
    --set particle_spacing=0.0015 --set numerics.preconditioner=amg
  OMP_WAIT_POLICY=passive reps=1 steprow 2 dam-break-3d-1e6-amg-passive cases/dam-break-3d/case.yaml 1 \
    --max-steps 4 --set particle_spacing=0.0015 --set numerics.preconditioner=amg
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
names = {0: "jacobi", 1: "incomplete-cholesky", 2: "amg", 3: "modified-incomplete-cholesky"}
print("| s | particles | unknowns | jacobi it warm / cold | ic0 it warm / cold | mic0 it warm / cold "
      "| amg it warm / cold | jacobi ms | ic0 setup ms | ic0 ms | mic0 setup ms | mic0 ms "
      "| amg setup ms | amg ms | amg levels, op. complexity | ic0 ms / amg ms |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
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
    print(f"| {s} | {solve[2]['N']:.0f} | {solve[2]['unknowns']:.0f} | {its(0)} | {its(1)} | {its(3)} "
          f"| {its(2)} | {ms(solve[0])} | {ms(setup[1])} | {ms(solve[1])} | {ms(setup[3])} "
          f"| {ms(solve[3])} | {ms(setup[2])} | {ms(solve[2])} "
          f"| {setup[2]['levels']:.0f}, {setup[2]['op_complexity']:.2f} | {ratio} |")
PY
  echo
  echo "Jacobi is not run at s = 16 (thousands of iterations)."
  echo
  echo "## Micro benchmarks (Google Benchmark, 1 thread, median of 3 repetitions)"
  echo
  echo "Scaled dam break: the paper's column and tank at l0 = 5 mm / s in 2D (10 mm / s in 3D); the"
  echo "first argument is s. whole_step: s, solids (0/1), preconditioner; ppe_setup and ppe_setup_solve:"
  echo "s, preconditioner (0 jacobi, 1 incomplete-cholesky, 2 amg, 3 modified-incomplete-cholesky)."
  echo "pool: the thread pool's cost, on the threads its first argument names (wall time): one loop"
  echo "over 3 138 values, or (second argument 1) one whose blocks meet at 16 barriers."
  echo
  echo '```'
  grep -v '^\*\*\*WARNING' "$out/bench.txt"
  echo '```'
  # The hand-written measurements and analysis, kept in their own file so that a rerun keeps them.
  echo
  sed '1s/^# Performance notes (hand-written)$/## Notes (docs\/performance-notes.md)/' "$notes"
} > "$out/performance.md"
mv "$out/performance.md" "$doc"
cat "$doc"
