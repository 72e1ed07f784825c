// Micro benchmarks of the phases of a step on a scaled dam break: the paper's column and tank
// with l0 = 5 mm / s in 2D (s = 1 .. 24), 10 mm / s in 3D (s = 1 .. 4), so N grows as s^2 (s^3).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>

#include "talus/core/parallel.hpp"
#include "talus/geometry/build.hpp"
#include "talus/models/friction.hpp"
#include "talus/neighbors/neighbor_list.hpp"
#include "talus/operators/mps.hpp"
#include "talus/pressure/ppe.hpp"
#include "talus/solver/simulation.hpp"

using namespace talus;

namespace {
config::Case dam_break(int dim, int scale, config::Kind kind) {
  config::Case c;
  c.dimension = dim;
  c.l0 = (dim == 2 ? 0.005 : 0.01) / scale;
  c.gravity = dim == 2 ? std::array<double, 3>{0, -9.81, 0} : std::array<double, 3>{0, 0, -9.81};
  c.materials.push_back({"m", kind, 1000.0, kind == config::Kind::Fluid ? 1e-6 : 0.0,
                         kind == config::Kind::Solid ? 0.4 : 0.0});
  c.materials.push_back({"tank", config::Kind::Wall, 1000.0, 0.0, 0.0});
  if (dim == 2) {
    c.domain_min = {-0.05, -0.05, 0};
    c.domain_max = {1.05, 1.2, 0};
    c.tanks.push_back({"tank", {0, 0, 0}, {1.0, 0.6, 0}, 1, 2});
    c.blocks.push_back({"m", {0, 0, 0}, {0.15, 0.3, 0}, {}});
  } else {
    c.domain_min = {-0.05, -0.05, -0.05};
    c.domain_max = {0.45, 0.15, 0.6};
    c.tanks.push_back({"tank", {0, 0, 0}, {0.4, 0.1, 0.3}, 1, 2});
    c.blocks.push_back({"m", {0, 0, 0}, {0.1, 0.1, 0.2}, {}});
  }
  c.numerics.stabilising_viscosity = 1e-3;
  return c;
}

template <int D>
void neighbor_build(benchmark::State& st) {
  const auto c = dam_break(D, static_cast<int>(st.range(0)), config::Kind::Fluid);
  const auto ps = geometry::build_particles<D>(c);
  NeighborSearch<D> s;
  NeighborList nl;
  s.build(ps.x, 2.1 * c.l0, nl);  // (the first build allocates the list: a step reuses it)
  for (auto _ : st) s.build(ps.x, 2.1 * c.l0, nl);
  st.counters["N"] = ps.size();
  st.counters["pairs/particle"] = static_cast<double>(nl.pairs()) / ps.size();
  st.SetItemsProcessed(st.iterations() * ps.size());
}

// A scaled dam break's particles and neighbour list, with the fields the operators read: a
// hydrostatic pressure and a shear velocity (both smooth, so every pair does its arithmetic).
template <int D>
struct Lattice {
  config::Case c;
  ParticleSet<D> ps;
  NeighborList nl;
  kernel::Reference ref;
  std::vector<Real> p, n;
  std::vector<Vec<D>> u;
  Lattice(int scale, config::Kind kind) : c(dam_break(D, scale, kind)) {
    ps = geometry::build_particles<D>(c);
    NeighborSearch<D>().build(ps.x, 2.1 * c.l0, nl);
    ref = kernel::lattice_reference<D>(c.l0, 2.1 * c.l0);
    p.resize(static_cast<size_t>(ps.size()));
    n.resize(p.size());
    u.resize(p.size());
    for (Index i = 0; i < ps.size(); ++i) {
      p[i] = 1000.0 * 9.81 * std::max(0.0, 0.3 - ps.x[i][D - 1]);
      u[i] = Vec<D>::Zero();
      u[i][0] = ps.x[i][D - 1];
    }
    const auto s = support();
    for (Index i = 0; i < ps.size(); ++i)
      n[i] = ops::number_density(s, i, [](Index) { return true; });
  }
  ops::Support<D> support() const {
    const Real re = 2.1 * c.l0;
    return ops::Support<D>{ps.x, nl, re * re, ref.n0, ref.lambda};
  }
};

template <int D>
void number_density(benchmark::State& st) {
  const Lattice<D> l(static_cast<int>(st.range(0)), config::Kind::Fluid);
  const auto sup = l.support();
  std::vector<Real> n(static_cast<size_t>(l.ps.size()));
  for (auto _ : st) {
    for (Index i = 0; i < l.ps.size(); ++i)
      n[i] = ops::number_density(sup, i, [](Index) { return true; });
    benchmark::DoNotOptimize(n.data());
  }
  st.counters["N"] = l.ps.size();
  st.SetItemsProcessed(st.iterations() * l.ps.size());
}

// One MPS operator over the fluid particles (as a step evaluates them; walls lend their
// support): 0 the gradient of the pressure correction as the corrector takes it (corrected, the
// weighted minimum-pressure reference and the floor of the case's defaults, dummies left out),
// 1 the divergence of the velocity, 2 the Laplacian of the velocity (viscosity).
template <int D>
void operators(benchmark::State& st) {
  const Lattice<D> l(static_cast<int>(st.range(0)), config::Kind::Fluid);
  const auto s = l.support();
  std::vector<Index> fluid;
  for (Index i = 0; i < l.ps.size(); ++i)
    if (l.ps.kind[i] == config::Kind::Fluid) fluid.push_back(i);
  std::vector<Vec<D>> out(static_cast<size_t>(l.ps.size()));
  std::vector<Real> div(out.size());
  auto all = [](Index) { return true; };
  auto uses_pressure = [&](Index j) { return l.ps.kind[j] != config::Kind::Dummy; };
  const auto& num = l.c.numerics;
  for (auto _ : st) {
    switch (st.range(1)) {
      case 0:
        for (const Index i : fluid) {
          Real pmin = l.p[i];
          for (Index k = l.nl.begin(i); k < l.nl.end(i); ++k)
            if (uses_pressure(l.nl.index[k])) pmin = std::min(pmin, l.p[l.nl.index[k]]);
          const Real pref = l.p[i] - num.pmin_weight * (l.p[i] - pmin);
          out[i] = ops::gradient<D>(s, l.p, pref, i, true, uses_pressure, num.gradient_floor);
        }
        break;
      case 1:
        for (const Index i : fluid)
          div[i] = ops::divergence<D>(s, l.u, i, [](Index) { return 1.0; });
        break;
      default:
        for (const Index i : fluid) out[i] = ops::laplacian<D>(s, l.u, i, all);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(div.data());
  }
  st.counters["N"] = l.ps.size();
  st.counters["fluid"] = static_cast<double>(fluid.size());
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(fluid.size()));
}

// The PPE's assembly alone (unknowns, matrix, right-hand side), without the solve: the fluid dam
// break's initial lattice with the Lattice's shear velocity as u*, free surface detected as in a
// step, dt 1e-4 s.
template <int D>
void ppe_assemble(benchmark::State& st) {
  const Lattice<D> l(static_cast<int>(st.range(0)), config::Kind::Fluid);
  const auto s = l.support();
  Vec<D> up = Vec<D>::Zero();
  up[D - 1] = 1.0;
  std::vector<std::uint8_t> surface;
  pressure::detect_free_surface<D>(s, l.ps.kind, l.n, l.ref.n0, l.ref.count, l.c.numerics, up,
                                   l.c.l0, surface);
  std::vector<Real> rho(static_cast<size_t>(l.ps.size()), 1000.0);
  const pressure::PpeInput<D> in{s, l.ps.kind, l.u, rho, l.n, l.n, surface, l.c.numerics, 1e-4};
  pressure::PressureSolver<D> ppe;
  ppe.assemble(in, l.p);  // (the first call allocates the system: a step reuses it)
  for (auto _ : st) ppe.assemble(in, l.p);
  st.counters["N"] = l.ps.size();
  st.counters["unknowns"] = ppe.matrix().n;
  st.SetItemsProcessed(st.iterations() * l.ps.size());
}

// The friction of one step (eqs. 6-10, the projected Gauss-Seidel sweeps) on the solid dam break
// 40 steps into its collapse, this step's gravity increment on its velocities, the inertia part
// from the last step's accelerations. Second argument 0: no remembered forces, so all of the
// sweeps (20) run, as they do on every step of the paper's collapses (their 1 nm/s stop is not
// reached); 1: warm-started from the forces of the same step at the same state (memory copied in
// each iteration), which times the merge with the memory too. Either way the pairs' keys are
// sorted and their forces stored for a next step, as in a run. Counter residual: what the last
// sweep still changed (m/s).
template <int D>
void friction(benchmark::State& st) {
  auto c = dam_break(D, static_cast<int>(st.range(0)), config::Kind::Solid);
  Simulation<D> sim(c);
  for (int k = 0; k < 39; ++k) sim.advance(1e9);
  const std::vector<Vec<D>> u39 = sim.particles().u;
  sim.advance(1e9);
  const auto& ps = sim.particles();
  std::vector<Vec<D>> acc(u39.size());  // the last step's, for the inertia part (eq. 6)
  for (size_t i = 0; i < acc.size(); ++i) acc[i] = (ps.u[i] - u39[i]) / sim.dt();
  NeighborList nl;
  NeighborSearch<D>().build(ps.x, 2.1 * c.l0, nl);
  const auto np = static_cast<size_t>(ps.size());
  std::vector<Real> rho(np, 1000.0), mu(np, 0.4), ph;
  Vec<D> g = Vec<D>::Zero();
  g[D - 1] = -9.81;
  const models::FrictionParams fp{c.numerics.friction, c.l0, 2.1 * c.l0};
  models::Friction<D>::overburden(ps.x, ps.kind, rho, g, fp, ph);
  const Real dt = sim.dt();
  std::vector<Vec<D>> u0 = ps.u, x, u;
  for (size_t i = 0; i < np; ++i)
    if (ps.kind[i] == config::Kind::Solid) u0[i] += dt * g;
  const bool warm = st.range(1) != 0;
  models::Friction<D> f;
  models::FrictionReport rep;
  x = ps.x;  // (a first call allocates the pairs, and gives the warm start its memory)
  u = u0;
  f.apply(nl, ps.kind, rho, mu, ph, &acc, nullptr, g, fp, dt, x, u, nullptr, &ps.id);
  const auto memory = f.memory();
  for (auto _ : st) {
    x = ps.x;
    u = u0;
    f.set_memory(warm ? memory : typename models::Friction<D>::Memory{});
    rep = f.apply(nl, ps.kind, rho, mu, ph, &acc, nullptr, g, fp, dt, x, u, nullptr, &ps.id);
    benchmark::DoNotOptimize(u.data());
  }
  st.counters["N"] = ps.size();
  st.counters["pairs"] = rep.pairs;
  st.counters["limited"] = rep.limited;
  st.counters["residual"] = rep.residual;
  st.SetItemsProcessed(st.iterations() * ps.size());
}

constexpr config::Preconditioner kPreconditioners[] = {
    config::Preconditioner::Jacobi, config::Preconditioner::IncompleteCholesky,
    config::Preconditioner::Amg, config::Preconditioner::ModifiedIncompleteCholesky};

template <int D>
void whole_step(benchmark::State& st) {
  auto c = dam_break(D, static_cast<int>(st.range(0)),
                     st.range(1) ? config::Kind::Solid : config::Kind::Fluid);
  c.numerics.preconditioner = kPreconditioners[st.range(2)];
  Simulation<D> sim(c);
  for (int k = 0; k < 20; ++k) sim.advance(1e9);  // past the start-up
  long iters = 0, steps = 0;
  for (auto _ : st) {
    iters += sim.advance(1e9).ppe_iterations;
    ++steps;
  }
  st.counters["N"] = sim.particles().size();
  st.counters["PPE it/step"] = static_cast<double>(iters) / steps;
  st.SetItemsProcessed(st.iterations() * sim.particles().size());
}

// The pressure system of the 2D fluid dam break at scale s after 20 steps (of the 21st step),
// with its warm start P^n; built once per scale and shared by the PPE benchmarks.
struct PpeSystem {
  pressure::CsrMatrix a;
  std::vector<Real> b, x0;
  Index particles = 0;
};
const PpeSystem& ppe_system(int scale) {
  static std::map<int, PpeSystem> cache;
  auto it = cache.find(scale);
  if (it != cache.end()) return it->second;
  auto c = dam_break(2, scale, config::Kind::Fluid);
  c.numerics.preconditioner = config::Preconditioner::Amg;  // the cheapest way there at large N
  Simulation<2> sim(c);
  for (int k = 0; k < 20; ++k) sim.advance(1e9);
  const std::vector<Real> p_before = sim.particles().p;
  sim.advance(1e9);
  PpeSystem s;
  const auto& ppe = sim.pressure_solver();
  s.a = ppe.matrix();
  s.b = ppe.rhs();
  for (const Index i : ppe.unknown_particles()) s.x0.push_back(p_before[i]);
  s.particles = sim.particles().size();
  return cache.emplace(scale, std::move(s)).first->second;
}

// Preconditioner setup (IC(0) or MIC(0) factorisation, multigrid hierarchy) alone.
void ppe_setup(benchmark::State& st) {
  const auto& sys = ppe_system(static_cast<int>(st.range(0)));
  const auto pc = kPreconditioners[st.range(1)];
  pressure::ConjugateGradient cg;
  cg.prepare(sys.a, pc);  // (the first setup allocates the factor or hierarchy: a step reuses it)
  for (auto _ : st) cg.prepare(sys.a, pc);
  st.counters["N"] = sys.particles;
  st.counters["unknowns"] = sys.a.n;
  if (pc == config::Preconditioner::Amg) {
    st.counters["levels"] = cg.amg().stats().levels;
    st.counters["op_complexity"] = cg.amg().stats().operator_complexity;
  }
}

// Setup and solve to the default tolerance from the warm start, as in one step. The counter
// cold_iterations is the count from x = 0 (untimed): the warm start is better at small dt (large
// s, where the stabilising viscosity limits dt), the cold count shows the preconditioner alone.
void ppe_setup_solve(benchmark::State& st) {
  const auto& sys = ppe_system(static_cast<int>(st.range(0)));
  const pressure::SolverOptions opt{1e-8, 100000, kPreconditioners[st.range(1)]};
  pressure::ConjugateGradient cg;
  std::vector<Real> x = sys.x0;
  pressure::SolveReport rep = cg.solve(sys.a, sys.b, x, opt);  // (allocates, as a first step)
  for (auto _ : st) {
    x = sys.x0;
    rep = cg.solve(sys.a, sys.b, x, opt);
  }
  if (!rep.converged) st.SkipWithError("not converged");
  st.counters["N"] = sys.particles;
  st.counters["unknowns"] = sys.a.n;
  st.counters["iterations"] = rep.iterations;
  x.assign(sys.x0.size(), 0.0);
  st.counters["cold_iterations"] = cg.solve(sys.a, sys.b, x, opt).iterations;
}

template <int D>
void overburden(benchmark::State& st) {
  const auto c = dam_break(D, static_cast<int>(st.range(0)), config::Kind::Solid);
  const auto ps = geometry::build_particles<D>(c);
  std::vector<Real> rho(static_cast<size_t>(ps.size()), 1000.0), ph;
  models::FrictionParams fp;
  fp.l0 = c.l0;
  fp.re = 2.1 * c.l0;
  Vec<D> g = Vec<D>::Zero();
  g[D - 1] = -9.81;
  for (auto _ : st) models::Friction<D>::overburden(ps.x, ps.kind, rho, g, fp, ph);
  st.counters["N"] = ps.size();
  st.SetItemsProcessed(st.iterations() * ps.size());
}

// The cost of the thread pool (core/parallel.cpp): one loop over 3 138 values (the paper cases'
// particle count) on range(0) threads, and a loop whose blocks meet at 16 barriers (range(1) = 1;
// a barrier costs about (that time - the 16 passes' work, pool/1/1 / T) / 16). Wall time: the
// other threads' work is not in the calling thread's CPU time.
void pool(benchmark::State& st) {
  const int before = par::max_threads();
  par::set_threads(static_cast<int>(st.range(0)));
  const bool barriers = st.range(1) == 1;
  std::vector<Real> a(3138, 1.0);
  const auto n = static_cast<Index>(a.size());
  auto loop = [&] {
    if (!barriers) {
      par::for_each(n, [&](Index i) { a[i] = a[i] * 1.0000001 + 1e-9; });
      return;
    }
    par::blocks(n, [&](const par::Block& blk) {
      for (int k = 0; k < 16; ++k) {
        for (Index i = blk.b; i < blk.e; ++i) a[i] = a[i] * 1.0000001 + 1e-9;
        blk.sync();
      }
    });
  };
  loop();  // starts the pool's threads
  for (auto _ : st) loop();
  benchmark::DoNotOptimize(a.data());
  st.counters["threads"] = par::max_threads();
  par::set_threads(before);
}
}  // namespace

// Arguments: threads, barriers (0/1).
BENCHMARK(pool)->ArgsProduct({{1, 2}, {0, 1}})->UseRealTime()->Unit(benchmark::kMicrosecond);
// 2D s = 1 .. 24: 3.1e3 .. 1.1e6 particles; 3D s = 1 .. 4: 1.4e4 .. 3.0e5.
BENCHMARK(neighbor_build<2>)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Arg(24)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(neighbor_build<3>)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(number_density<2>)->Arg(1)->Arg(4)->Arg(24)->Unit(benchmark::kMillisecond);
BENCHMARK(number_density<3>)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
// Arguments: s, operator (0 gradient, 1 divergence, 2 Laplacian).
BENCHMARK(operators<2>)->ArgsProduct({{1, 4, 24}, {0, 1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(operators<3>)->ArgsProduct({{1, 4}, {0, 1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(ppe_assemble<2>)->Arg(1)->Arg(4)->Arg(24)->Unit(benchmark::kMillisecond);
BENCHMARK(ppe_assemble<3>)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(overburden<2>)->Arg(1)->Arg(4)->Arg(8)->Arg(24)->Unit(benchmark::kMillisecond);
BENCHMARK(overburden<3>)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
// Arguments: s, warm start (0/1).
BENCHMARK(friction<2>)->ArgsProduct({{1, 2, 4}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(friction<3>)->ArgsProduct({{1}, {0, 1}})->Unit(benchmark::kMillisecond);
// Arguments: s, solids (0/1), preconditioner (0 jacobi, 1 incomplete-cholesky, 2 amg,
// 3 modified-incomplete-cholesky).
BENCHMARK(whole_step<2>)
    ->Args({1, 0, 1})
    ->Args({2, 0, 1})
    ->Args({4, 0, 1})
    ->Args({1, 1, 1})
    ->Args({1, 0, 2})
    ->Args({1, 0, 3})
    ->Args({2, 0, 2})
    ->Args({4, 0, 2})
    ->Args({8, 0, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(whole_step<3>)->Args({1, 0, 1})->Args({1, 0, 2})->Unit(benchmark::kMillisecond);
// Arguments: s, preconditioner (0 jacobi, 1 incomplete-cholesky, 2 amg,
// 3 modified-incomplete-cholesky).
void ppe_args(benchmark::internal::Benchmark* b) {
  for (int pc = 0; pc < 4; ++pc)
    for (int s : {1, 2, 4, 8, 16})
      if (pc != 0 || s <= 8) b->Args({s, pc});  // Jacobi at s = 16: thousands of iterations
}
BENCHMARK(ppe_setup)->Apply(ppe_args)->Unit(benchmark::kMillisecond);
BENCHMARK(ppe_setup_solve)->Apply(ppe_args)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
