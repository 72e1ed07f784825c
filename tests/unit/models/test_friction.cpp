#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "../lattice.hpp"
#include "../threads.hpp"
#include "talus/core/parallel.hpp"
#include "talus/models/friction.hpp"

using namespace talus;
using config::Kind;

namespace {
// A resting 2D lattice column of `w` x `h` solid particles on one row of wall particles.
struct Column {
  Real l0 = 0.01;
  std::vector<Vec<2>> x;
  std::vector<Kind> kind;
  std::vector<Real> rho;
  Column(int w, int h) {
    for (int i = 0; i < w; ++i) {
      x.push_back(Vec<2>((i + 0.5) * l0, -0.5 * l0));
      kind.push_back(Kind::Wall);
    }
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        x.push_back(Vec<2>((i + 0.5) * l0, (j + 0.5) * l0));
        kind.push_back(Kind::Solid);
      }
    rho.assign(x.size(), 1500.0);
  }
  // Moves every solid particle by a random offset of up to amp l0 along each axis.
  void jitter(std::mt19937& rng, double amp) {
    std::uniform_real_distribution<double> jit(-amp, amp);
    for (size_t k = 0; k < x.size(); ++k)
      if (kind[k] == Kind::Solid) x[k] += l0 * Vec<2>(jit(rng), jit(rng));
  }
  // A velocity for each solid particle, uniform in [-amp, amp] along each axis (x then y, in
  // index order); zero for the walls.
  std::vector<Vec<2>> random_velocities(std::mt19937& rng, double amp) const {
    std::uniform_real_distribution<double> vel(-amp, amp);
    std::vector<Vec<2>> u(x.size(), Vec<2>::Zero());
    for (size_t k = 0; k < u.size(); ++k)
      if (kind[k] == Kind::Solid) u[k] = Vec<2>(vel(rng), vel(rng));
    return u;
  }
  // Twice the solids' kinetic energy per unit volume, sum of rho u^2.
  double energy(const std::vector<Vec<2>>& u) const {
    double e = 0.0;
    for (size_t k = 0; k < u.size(); ++k)
      if (kind[k] == Kind::Solid) e += rho[k] * u[k].squaredNorm();
    return e;
  }
  // Particle ids 0, 1, ... in index order.
  std::vector<std::int64_t> ids() const {
    std::vector<std::int64_t> id(x.size());
    for (size_t k = 0; k < id.size(); ++k) id[k] = static_cast<std::int64_t>(k);
    return id;
  }
};
models::FrictionParams params(config::Strip strip) {
  models::FrictionParams p;
  p.options.strip = strip;
  p.l0 = 0.01;
  p.re = 0.021;
  return p;
}
}  // namespace

// Eq. 7 read literally: p_h = (number of particles above) x rho g, for both strips, on a lattice.
TEST(Overburden, RestingLatticeColumnCountsParticlesAbove) {
  const int w = 5, h = 12;
  Column c(w, h);
  const Vec<2> g(0.0, -9.81);
  for (auto strip : {config::Strip::Hat, config::Strip::Sharp}) {
    std::vector<Real> ph;
    models::Friction<2>::overburden(c.x, c.kind, c.rho, g, params(strip), ph);
    for (size_t k = 0; k < c.x.size(); ++k) {
      const int row = static_cast<int>(std::lround(c.x[k][1] / c.l0 - 0.5));  // -1: wall
      const int above = h - 1 - row;
      EXPECT_NEAR(ph[k], above * 1500.0 * 9.81, 1e-6) << config::to_string(strip) << " site " << k;
    }
  }
}

// "Above" is against gravity: with gravity along +x, the count runs along -x.
TEST(Overburden, AboveMeansAgainstGravity) {
  Column c(6, 3);
  std::vector<Real> ph;
  models::Friction<2>::overburden(c.x, c.kind, c.rho, Vec<2>(9.81, 0.0),
                                  params(config::Strip::Sharp), ph);
  // Gravity along +x: particles with smaller x are above; the first column has none above.
  for (size_t k = 6; k < c.x.size(); ++k) {
    const int col = static_cast<int>(std::lround(c.x[k][0] / c.l0 - 0.5));
    EXPECT_NEAR(ph[k], col * 1500.0 * 9.81, 1e-6);
  }
}

// The overburden sweep is O(N log N): 200 000 particles take well under a second; the check is
// on the result (a 400-wide, 500-high block), the timing is not asserted.
TEST(Overburden, LargeBlockBottomRowCarriesItsColumn) {
  Column c(400, 500);
  std::vector<Real> ph;
  models::Friction<2>::overburden(c.x, c.kind, c.rho, Vec<2>(0.0, -9.81),
                                  params(config::Strip::Hat), ph);
  for (int i = 0; i < 400; ++i) EXPECT_NEAR(ph[i], 500 * 1500.0 * 9.81, 1e-3);
}

TEST(Friction, SinFromHorizontal) {
  const Vec<2> up(0.0, 1.0);
  EXPECT_NEAR(models::sin_from_horizontal<2>(Vec<2>(1.0, 0.0), up), 0.0, 1e-15);
  EXPECT_NEAR(models::sin_from_horizontal<2>(Vec<2>(0.0, -2.0), up), 1.0, 1e-15);
  EXPECT_NEAR(models::sin_from_horizontal<2>(Vec<2>(1.0, 1.0), up), std::sqrt(0.5), 1e-15);
}

namespace {
// Two particles: a solid i on a wall j directly below; tangential sliding of i.
struct Pair2 {
  std::vector<Vec<2>> x{Vec<2>(0.0, 0.0), Vec<2>(0.0, -0.01)};
  std::vector<Kind> kind{Kind::Solid, Kind::Wall};
  std::vector<Real> rho{1000.0, 1000.0}, mu{0.5, 0.5};
  NeighborList nl;
  Pair2() {
    NeighborSearch<2> s;
    s.build(x, 0.021, nl);
  }
};
}  // namespace

// The impulse never reverses the relative tangential velocity and never exceeds mu N dt.
TEST(Friction, ImpulseNeverReversesRelativeSliding) {
  Pair2 p;
  models::Friction<2> f;
  const Vec<2> g(0.0, -9.81);
  for (double v0 : {1e-4, 1e-3, 1e-2, 1.0, -0.3}) {
    std::vector<Vec<2>> x = p.x, u{Vec<2>(v0, 0.0), Vec<2>::Zero()};
    std::vector<Real> ph{5 * 1000 * 9.81, 6 * 1000 * 9.81};  // five particles above i
    const double dt = 1e-3;
    f.apply(p.nl, p.kind, p.rho, p.mu, ph, nullptr, nullptr, g, params(config::Strip::Hat), dt, x,
            u);
    // Same sign (or stopped), never beyond zero.
    EXPECT_GE(u[0][0] * v0, 0.0) << "v0 = " << v0;
    EXPECT_LE(std::abs(u[0][0]), std::abs(v0) + 1e-15);
    // The velocity change is at most mu N dt / rho, N = (p_h + rho g) (the load i carries).
    const double cap = 0.5 * (5 + 1) * 1000 * 9.81 * dt / 1000;
    EXPECT_LE(std::abs(u[0][0] - v0), cap * (1 + 1e-12)) << "v0 = " << v0;
    if (std::abs(v0) < cap) {
      EXPECT_NEAR(u[0][0], 0.0, 1e-12);  // static: slow sliding is stopped
    } else {
      EXPECT_NEAR(std::abs(u[0][0] - v0), cap, 1e-12);  // kinetic: the full Coulomb force
    }
  }
}

// The report's residual is what the last sweep still changed. A solid sliding slowly on a wall
// particle is stopped by the first sweep (its relative velocity changes by all of v0), so with one
// sweep the residual is v0, and with two the second sweep changes nothing. On a tall jittered
// column with random velocities the sweeps converge slowly (this one, with libstdc++'s random
// distributions: 39 / 2.7 / 0.31 mm/s after 2 / 20 / 200 sweeps, 1.7e-8 m/s only after 20 000),
// and the residual says so: above 1 mm/s after 2 sweeps, and falling with the sweeps given.
TEST(Friction, ReportsWhatTheLastSweepStillChanged) {
  Pair2 p;
  const Vec<2> g(0.0, -9.81);
  std::vector<Real> ph{5 * 1000 * 9.81, 6 * 1000 * 9.81};
  for (int sweeps : {1, 2}) {
    auto par = params(config::Strip::Hat);
    par.options.iterations = sweeps;
    models::Friction<2> f;
    std::vector<Vec<2>> x = p.x, u{Vec<2>(1e-4, 0.0), Vec<2>::Zero()};
    const auto rep = f.apply(p.nl, p.kind, p.rho, p.mu, ph, nullptr, nullptr, g, par, 1e-3, x, u);
    if (sweeps == 1)
      EXPECT_NEAR(rep.residual, 1e-4, 1e-15);
    else
      EXPECT_LT(rep.residual, 1e-9);
  }

  Column c(6, 30);
  std::mt19937 rng(3);
  c.jitter(rng, 0.1);
  const std::vector<Vec<2>> u0 = c.random_velocities(rng, 0.05);
  std::vector<Real> mu(c.x.size(), 0.6);
  NeighborList nl;
  NeighborSearch<2>().build(c.x, 0.021, nl);
  std::vector<Real> phc;
  models::Friction<2>::overburden(c.x, c.kind, c.rho, g, params(config::Strip::Hat), phc);
  double last = 0.0;
  for (int sweeps : {2, 20, 200}) {
    auto par = params(config::Strip::Hat);
    par.options.iterations = sweeps;
    models::Friction<2> f;
    std::vector<Vec<2>> x = c.x, u = u0;
    const auto rep = f.apply(nl, c.kind, c.rho, mu, phc, nullptr, nullptr, g, par, 1e-3, x, u);
    std::cout << sweeps << " sweeps: residual " << rep.residual << " m/s\n";
    if (sweeps == 2)
      EXPECT_GT(rep.residual, 1e-3);
    else
      EXPECT_LT(rep.residual, 0.5 * last);
    last = rep.residual;
  }
}

// The warm start's memory on many pairs, with particle ids in an order unrelated to the indices
// and to the heights: the keys ascend strictly, each key's force is the impulse its own pair
// gave (the velocity changes rebuilt from the memory alone match the pass's, within round-off:
// a pair's force filed under another pair's key would not), and a friction object given that
// memory (as a restart gives it) takes the next step bit for bit like the one that wrote it.
TEST(Friction, WarmStartMemoryHoldsEachPairsImpulseAndRestoresBitForBit) {
  Column c(6, 10);
  std::mt19937 rng(11);
  c.jitter(rng, 0.1);
  std::uniform_real_distribution<double> vel(-0.02, 0.02);
  std::vector<std::int64_t> ids = c.ids();
  std::shuffle(ids.begin(), ids.end(), rng);
  std::vector<Real> mu(c.x.size(), 0.6);
  NeighborList nl;
  NeighborSearch<2>().build(c.x, 0.021, nl);
  auto par = params(config::Strip::Hat);
  par.options.warm_start = true;
  const Vec<2> g(0.0, -9.81);
  const double dt = 1e-3;
  std::vector<Real> ph;
  models::Friction<2>::overburden(c.x, c.kind, c.rho, g, par, ph);
  auto velocities = [&] {
    std::vector<Vec<2>> u(c.x.size(), Vec<2>::Zero());
    for (size_t k = 0; k < u.size(); ++k)
      if (c.kind[k] == Kind::Solid) u[k] = Vec<2>(vel(rng), vel(rng));
    return u;
  };

  models::Friction<2> f;
  std::vector<Vec<2>> x = c.x, u = velocities();
  const std::vector<Vec<2>> before = u;
  const auto rep =
      f.apply(nl, c.kind, c.rho, mu, ph, nullptr, nullptr, g, par, dt, x, u, nullptr, &ids);
  const auto memory = f.memory();
  ASSERT_EQ(memory.key.size(), static_cast<size_t>(rep.pairs));
  ASSERT_GT(rep.pairs, 100);
  for (size_t k = 1; k < memory.key.size(); ++k) EXPECT_LT(memory.key[k - 1], memory.key[k]);
  // The velocity changes from the memory: the force acts on the lower id, its opposite on the
  // other particle; walls do not move.
  std::vector<Index> index_of(ids.size());
  for (size_t k = 0; k < ids.size(); ++k)
    index_of[static_cast<size_t>(ids[k])] = static_cast<Index>(k);
  std::vector<Vec<2>> rebuilt(c.x.size(), Vec<2>::Zero());
  for (size_t k = 0; k < memory.key.size(); ++k) {
    const Index lo = index_of[memory.key[k] >> 32], hi = index_of[memory.key[k] & 0xffffffffULL];
    rebuilt[lo] += memory.force[k] * dt;
    rebuilt[hi] -= memory.force[k] * dt;
  }
  double largest = 0.0, err = 0.0;
  for (size_t k = 0; k < u.size(); ++k) {
    if (c.kind[k] != Kind::Solid) continue;
    const Vec<2> du = u[k] - before[k];
    largest = std::max(largest, du.norm());
    err = std::max(err, (du - rebuilt[k] / c.rho[k]).norm());
  }
  ASSERT_GT(largest, 1e-3);
  EXPECT_LT(err, 1e-12 * largest + 1e-15);

  // The next step, by the object that wrote the memory and by a fresh one given it.
  const std::vector<Vec<2>> next = velocities();
  std::vector<Vec<2>> x1 = c.x, u1 = next, x2 = c.x, u2 = next;
  f.apply(nl, c.kind, c.rho, mu, ph, nullptr, nullptr, g, par, dt, x1, u1, nullptr, &ids);
  models::Friction<2> restored;
  restored.set_memory(memory);
  restored.apply(nl, c.kind, c.rho, mu, ph, nullptr, nullptr, g, par, dt, x2, u2, nullptr, &ids);
  for (size_t k = 0; k < u1.size(); ++k) {
    EXPECT_EQ(u1[k][0], u2[k][0]) << k;
    EXPECT_EQ(u1[k][1], u2[k][1]) << k;
  }
  EXPECT_EQ(f.memory().key, restored.memory().key);

  // The same step again from its own memory: the sweeps start where the last pass ended, so
  // the first sweep changes far less than a cold first sweep does (a warm start with the
  // remembered forces turned round would undo them).
  {
    auto one = par;
    one.options.iterations = 1;
    models::Friction<2> again, cold;
    again.set_memory(memory);
    std::vector<Vec<2>> xa = c.x, ua = before, xc = c.x, uc = before;
    const auto warm_rep =
        again.apply(nl, c.kind, c.rho, mu, ph, nullptr, nullptr, g, one, dt, xa, ua, nullptr, &ids);
    const auto cold_rep =
        cold.apply(nl, c.kind, c.rho, mu, ph, nullptr, nullptr, g, one, dt, xc, uc, nullptr, &ids);
    std::cout << "first sweep from the memory " << warm_rep.residual << " m/s, cold "
              << cold_rep.residual << " m/s, after 20 sweeps " << rep.residual << " m/s\n";
    EXPECT_LT(warm_rep.residual, 0.1 * cold_rep.residual);
  }

  // A memory whose keys do not ascend is refused.
  auto shuffled = memory;
  std::swap(shuffled.key[0], shuffled.key[1]);
  EXPECT_THROW(restored.set_memory(shuffled), std::invalid_argument);
}

// A pair with no normal load (no gravity, inertia part off) gets no friction.
TEST(Friction, ZeroNormalLoadGivesNoFriction) {
  Pair2 p;
  models::Friction<2> f;
  std::vector<Vec<2>> x = p.x, u{Vec<2>(0.5, 0.0), Vec<2>::Zero()};
  std::vector<Real> ph{0.0, 0.0};
  const auto rep = f.apply(p.nl, p.kind, p.rho, p.mu, ph, nullptr, nullptr, Vec<2>::Zero(),
                           params(config::Strip::Hat), 1e-3, x, u);
  EXPECT_EQ(rep.pairs, 0);
  EXPECT_DOUBLE_EQ(u[0][0], 0.5);
}

// lateral_load K: with pair_load isotropic a contact at theta to the horizontal carries the
// stress times sin^2(theta) + K cos^2(theta). Two solids side by side, each on a wall particle
// directly below (contacts up to 1.2 l0: no diagonal ones). Sliding one of them up past the
// other meets the side contact's capacity, mu K W dt (W its weight and p_h); sliding it
// sideways on its support meets mu W dt whatever K, since the support is vertical.
TEST(Friction, LateralLoadScalesOnlyTheSideBySideContacts) {
  const double l0 = 0.01, dt = 1e-3, rho = 1000.0, mu = 0.5, g = 9.81;
  std::vector<Vec<2>> x0{Vec<2>(0.0, 0.0), Vec<2>(l0, 0.0), Vec<2>(0.0, -l0), Vec<2>(l0, -l0)};
  std::vector<Kind> kind{Kind::Solid, Kind::Solid, Kind::Wall, Kind::Wall};
  std::vector<Real> rhos(4, rho), mus(4, mu), ph{3 * rho * g, 3 * rho * g, 0.0, 0.0};
  NeighborList nl;
  NeighborSearch<2> search;
  search.build(x0, 2.1 * l0, nl);
  const double W = 4 * rho * g;  // three particles above each solid, plus its own weight
  for (double K : {0.0, 0.3, 1.0}) {
    models::FrictionParams par = params(config::Strip::Hat);
    par.options.contact_distance = 1.2;
    par.options.lateral_load = K;
    par.options.warm_start = false;
    const double v0 = 1.0;  // fast: every pair at its Coulomb limit
    {
      models::Friction<2> f;
      std::vector<Vec<2>> x = x0, u(4, Vec<2>::Zero());
      u[0] = Vec<2>(0.0, v0);
      f.apply(nl, kind, rhos, mus, ph, nullptr, nullptr, Vec<2>(0.0, -g), par, dt, x, u);
      // Each of the two solids changes by mu K W dt / rho; the supports are normal to it.
      EXPECT_NEAR(v0 - u[0][1], mu * K * W * dt / rho, 1e-12) << "K = " << K;
      EXPECT_NEAR(u[1][1], mu * K * W * dt / rho, 1e-12) << "K = " << K;
    }
    {
      models::Friction<2> f;
      std::vector<Vec<2>> x = x0, u(4, Vec<2>::Zero());
      u[0] = Vec<2>(v0, 0.0);
      f.apply(nl, kind, rhos, mus, ph, nullptr, nullptr, Vec<2>(0.0, -g), par, dt, x, u);
      EXPECT_NEAR(v0 - u[0][0], mu * W * dt / rho, 1e-12) << "K = " << K;
      EXPECT_NEAR(u[1][0], 0.0, 1e-15) << "K = " << K;  // the side contact: normal to it
    }
  }
}

// Warm start: a step remembers each pair's force by the two particle ids (the same key and the
// same force whatever the particles' index order), and starting the next step from it changes
// nothing that the sweeps have converged: slow sliding is still stopped, not reversed, although
// the remembered force (at the Coulomb limit, against fast sliding) is larger than what the
// slow sliding needs.
TEST(Friction, WarmStartKeysPairsByIdAndKeepsTheStaticLimit) {
  const Vec<2> g(0.0, -9.81);
  const double dt = 1e-3;
  auto par = params(config::Strip::Hat);
  par.options.warm_start = true;
  const double cap_force = 0.5 * (5 + 1) * 1000 * 9.81;  // mu N, N/m^3
  Pair2 p;
  models::Friction<2> f;
  std::vector<Real> ph{5 * 1000 * 9.81, 6 * 1000 * 9.81};
  const std::vector<std::int64_t> ids{7, 3};
  std::vector<Vec<2>> x = p.x, u{Vec<2>(1.0, 0.0), Vec<2>::Zero()};
  f.apply(p.nl, p.kind, p.rho, p.mu, ph, nullptr, nullptr, g, par, dt, x, u, nullptr, &ids);
  ASSERT_EQ(f.memory().key.size(), 1u);
  EXPECT_EQ(f.memory().key[0], (std::uint64_t{3} << 32) | 7u);
  // The force on the lower id (3, the wall): along +x, dragged by the solid sliding along +x.
  const Vec<2> remembered = f.memory().force[0];
  EXPECT_NEAR(remembered[0], cap_force, 1e-9 * cap_force);
  EXPECT_NEAR(remembered[1], 0.0, 1e-9 * cap_force);

  // The same pair with the particles in the other index order: the same key and force.
  {
    Pair2 q;
    std::swap(q.x[0], q.x[1]);
    std::swap(q.kind[0], q.kind[1]);
    NeighborSearch<2> s;
    s.build(q.x, 0.021, q.nl);
    models::Friction<2> f2;
    std::vector<Real> ph2{ph[1], ph[0]};
    const std::vector<std::int64_t> ids2{3, 7};
    std::vector<Vec<2>> x2 = q.x, u2{Vec<2>::Zero(), Vec<2>(1.0, 0.0)};
    f2.apply(q.nl, q.kind, q.rho, q.mu, ph2, nullptr, nullptr, g, par, dt, x2, u2, nullptr, &ids2);
    ASSERT_EQ(f2.memory().key.size(), 1u);
    EXPECT_EQ(f2.memory().key[0], f.memory().key[0]);
    EXPECT_NEAR((f2.memory().force[0] - remembered).norm(), 0.0, 1e-9 * cap_force);
  }

  // Next step, slow sliding the other way: stopped exactly, from the remembered start.
  x = p.x;
  u = {Vec<2>(-1e-4, 0.0), Vec<2>::Zero()};
  f.apply(p.nl, p.kind, p.rho, p.mu, ph, nullptr, nullptr, g, par, dt, x, u, nullptr, &ids);
  EXPECT_NEAR(u[0][0], 0.0, 1e-12);
  EXPECT_NEAR(u[0][1], 0.0, 1e-12);
}

// Friction only removes kinetic energy: on a jittered block of solids on a floor, with random
// velocities and the warm start carrying the forces of an earlier, unrelated motion (fast and
// slow steps alternate, as when a splash lands), the solids' kinetic energy after the friction
// pass is never above the energy before it. (Where the remembered forces would add energy the
// pass restarts cold; on a block this small the sweeps converge and the count printed is 0, so
// this checks the sweeps themselves, warm-started, rather than that fallback.)
TEST(Friction, NeverRaisesTheKineticEnergyEvenWarmStarted) {
  Column c(8, 6);
  std::mt19937 rng(7);
  c.jitter(rng, 0.15);
  std::uniform_real_distribution<double> vel(-0.5, 0.5);
  const std::vector<std::int64_t> ids = c.ids();
  std::vector<Real> mu(c.x.size(), 0.6);
  NeighborList nl;
  NeighborSearch<2> s;
  s.build(c.x, 0.021, nl);
  auto par = params(config::Strip::Hat);
  par.options.warm_start = true;
  const Vec<2> g(0.0, -9.81);
  std::vector<Real> ph;
  models::Friction<2>::overburden(c.x, c.kind, c.rho, g, par, ph);
  models::Friction<2> f;
  int restarts = 0;
  for (int step = 0; step < 20; ++step) {
    std::vector<Vec<2>> x = c.x, u(c.x.size(), Vec<2>::Zero());
    for (size_t k = 0; k < u.size(); ++k)
      if (c.kind[k] == Kind::Solid) u[k] = (step % 2 ? 0.01 : 1.0) * Vec<2>(vel(rng), vel(rng));
    const double before = c.energy(u);
    const auto rep =
        f.apply(nl, c.kind, c.rho, mu, ph, nullptr, nullptr, g, par, 1e-3, x, u, nullptr, &ids);
    restarts += rep.cold_restarts;
    EXPECT_LE(c.energy(u), before * (1 + 1e-12)) << "step " << step;
  }
  std::cout << "cold restarts: " << restarts << " of 19 warm-started passes\n";
}

// From Friction::kParallelPairs pairs the sweeps run on threads, in lateral strips with the
// pairs across a cut swept after them. On a wide jittered block with random velocities, on two
// threads: the result differs from one thread's (another order); it equals, bit for bit, the same
// strip order swept by one thread (par::OneThread with two threads set: the strips share no
// particle, so a race between them would show here) and a second two-thread run; the pass removes
// kinetic energy, as on one thread; the residual falls with the sweeps as on one thread; and with
// enough sweeps to converge (1e-7 m/s), both thread counts reach the same velocities within 1e-5
// m/s (Gauss-Seidel in another order, converging to the same answer).
TEST(Friction, SweepsOnTwoThreadsInStripsConvergeToTheOneThreadAnswer) {
  Column c(96, 8);
  std::mt19937 rng(11);
  c.jitter(rng, 0.1);
  const std::vector<Vec<2>> u0 = c.random_velocities(rng, 0.05);
  std::vector<Real> mu(c.x.size(), 0.6);
  const Vec<2> g(0.0, -9.81);
  NeighborList nl;
  NeighborSearch<2>().build(c.x, 0.021, nl);
  std::vector<Real> ph;
  models::Friction<2>::overburden(c.x, c.kind, c.rho, g, params(config::Strip::Hat), ph);
  auto run = [&](int threads, int sweeps, models::FrictionReport& rep, bool one_thread = false) {
    const test::Threads team(threads);
    auto fp = params(config::Strip::Hat);
    fp.options.iterations = sweeps;
    models::Friction<2> f;
    std::vector<Vec<2>> x = c.x, u = u0;
    {
      const par::OneThread serial(one_thread);
      rep = f.apply(nl, c.kind, c.rho, mu, ph, nullptr, nullptr, g, fp, 1e-3, x, u);
    }
    return u;
  };
  if (par::thread_limit() < 2) GTEST_SKIP() << "no second thread (a thread limit)";
  models::FrictionReport r1, r2;
  const auto u1 = run(1, 20, r1);
  const auto u2 = run(2, 20, r2);
  ASSERT_GE(r1.pairs, models::Friction<2>::kParallelPairs);
  std::cout << r1.pairs << " pairs\n";
  EXPECT_NE(u1, u2) << "two threads swept in the one-thread order";
  models::FrictionReport rs;
  EXPECT_EQ(run(2, 20, rs, true), u2) << "the strips swept by one thread";
  EXPECT_EQ(run(2, 20, rs), u2) << "a second two-thread run";
  EXPECT_LT(c.energy(u2), c.energy(u0));
  EXPECT_GT(r2.residual, 1e-4);  // 20 sweeps are far from converged, on either thread count
  double last = r2.residual;
  for (const int sweeps : {200, 2000}) {
    run(2, sweeps, r2);
    EXPECT_LT(r2.residual, 0.5 * last) << sweeps << " sweeps";
    last = r2.residual;
  }
  const auto c1 = run(1, 40000, r1);
  const auto c2 = run(2, 40000, r2);
  std::cout << "converged residual: 1 thread " << r1.residual << ", 2 threads " << r2.residual
            << " m/s\n";
  ASSERT_LT(r1.residual, 1e-7);
  ASSERT_LT(r2.residual, 1e-7);
  double worst = 0.0;
  for (size_t k = 0; k < c1.size(); ++k) worst = std::max(worst, (c1[k] - c2[k]).norm());
  std::cout << "largest velocity difference, converged: " << worst << " m/s\n";
  EXPECT_LT(worst, 1e-5);
}
