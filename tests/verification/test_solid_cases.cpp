// The paper's solid collapses (Kim, Yu & Ahn 2018, fig. 4 c-d): qualitative results that hold.
// The quantitative repose targets of issue 5 are not met yet (docs/solid-model.md).
//
// The collapse is chaotic: moving the column's particles by a round-off-sized jitter
// (geometry.blocks.0.jitter = 1e-6 l0, 5 nm) changes the deposit at 1.5 s, while the mass still
// flows, from a wedge at 17.1 degrees (r^2 0.963) to one at 12.5 (0.962) or a profile that is not
// a straight slope (r^2 0.912), and at the case's end (4 s) from 11.7 to 15.3 degrees (r^2 0.957 -
// 0.979); docs/validation.md, session 16. A property asserted on one run would pass or fail by
// the luck of that run's round-off, so each case runs as an ensemble of three members (jitter 0,
// 1e-6 and 2e-6 l0) to its end time of 4 s, and the tests assert on every member (the early
// slump), on the ensembles' medians (the trend) or on most members (the straight slope).
#include <gtest/gtest.h>

#include <array>
#include <iostream>
#include <vector>

#include "support.hpp"
#include "talus/analysis/measures.hpp"
#include "talus/analysis/repose.hpp"

using namespace talus;

namespace {
struct Collapse {
  analysis::ReposeResult repose;
  double left_shift = 0.0, right_shift = 0.0;  // mean x displacement of each half column, m
  double wall_quarter = 0.0;  // m, mean |x displacement| of the quarter next to the wall
  double free_quarter = 0.0;  // m, mean x displacement of the quarter at the free face
};

Collapse run_collapse(const std::string& file, double end, double jitter) {
  auto c = io::read_case(verify::case_path(file));
  c.blocks.at(0).jitter = jitter;  // the soil column (l0)
  Simulation<2> sim(c);
  const auto& ps = sim.particles();
  std::vector<double> x0(static_cast<size_t>(ps.size()));
  for (Index i = 0; i < ps.size(); ++i) x0[i] = ps.x[i][0];
  const double half = 0.075;      // m, middle of the 0.15 m column
  const double quarter = 0.0375;  // m, a quarter of its width
  Collapse out;
  while (sim.time() < end - 1e-12) {
    sim.advance(end);
    if (sim.time() >= 0.2 && out.right_shift == 0.0) {  // early slump, t = 0.2 s
      // By id: a lost particle would shift the indices of the others.
      double l = 0, r = 0, lq = 0, rq = 0;
      int nl = 0, nr = 0, nlq = 0, nrq = 0;
      for (Index i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != config::Kind::Solid) continue;
        const double start = x0[static_cast<size_t>(ps.id[i])];
        const double dx = ps.x[i][0] - start;
        (start < half ? l : r) += dx;
        (start < half ? nl : nr) += 1;
        if (start < quarter) lq += std::abs(dx), ++nlq;
        if (start > 0.15 - quarter) rq += dx, ++nrq;
      }
      out.left_shift = l / nl;
      out.right_shift = r / nr;
      out.wall_quarter = lq / nlq;
      out.free_quarter = rq / nrq;
    }
  }
  out.repose = verify::solid_slope(sim, c.l0);
  // A particle thrown off the heap is removed (the cases allow 10, docs/solid-model.md); more
  // than 5 of 1 800 would mean the collapse is blowing up, not shedding strays. With the cases'
  // step and collision separation (session 25) none of 12 solid2 members lost one; with the
  // default step and no separation 3 of 12 lost one each.
  std::cout << file << " (jitter " << jitter << " l0): " << sim.lost_total() << " particles lost\n";
  EXPECT_LE(sim.lost_total(), 5);
  return out;
}

constexpr double kEnd = 4.0;                                // s, the cases' end time
constexpr std::array<double, 3> kJitters{0.0, 1e-6, 2e-6};  // l0

using Ensemble = std::vector<Collapse>;
Ensemble run_ensemble(const std::string& file) {
  Ensemble e;
  for (const double j : kJitters) e.push_back(run_collapse(file, kEnd, j));
  return e;
}
template <class F>
double median(const Ensemble& e, F&& f) {
  std::vector<double> v;
  for (const auto& m : e) v.push_back(f(m));
  return analysis::median(v);
}

const Ensemble& solid1() {
  static const Ensemble e = run_ensemble("paper/solid1.yaml");
  return e;
}
const Ensemble& solid2() {
  static const Ensemble e = run_ensemble("paper/solid2.yaml");
  return e;
}
}  // namespace

// Paper: the wall-supported left side barely moves while the right side slides off. Measured
// at t = 0.2 s as the mean x displacement of the particles that started in the quarter of the
// column next to the wall (|dx|) and in the quarter at its free face. (The halves are printed
// too: the upper left corner fails as well, above the failure plane from the toe, so the left
// half moves 0.28-0.29 of the right half; docs/solid-model.md.) Early and fast, this holds in
// every member.
TEST(SolidCollapse, WallSideMovesFarLessThanFreeSide) {
  for (const auto* e : {&solid1(), &solid2()})
    for (const auto& c : *e) {
      std::cout << "wall-side quarter " << c.wall_quarter << " m, free-face quarter "
                << c.free_quarter << " m; left half " << c.left_shift << " m, right half "
                << c.right_shift << " m\n";
      EXPECT_GT(c.free_quarter, 0.02);                   // the free side has slid (4 l0)
      EXPECT_LT(c.wall_quarter, 0.25 * c.free_quarter);  // the wall side barely
    }
}

// Higher friction: steeper, higher deposit, shorter runout (paper fig. 4 c-d, eq. 11 trend), on
// the ensembles' medians. Measured at 4 s on the three members (session 16; IC(0) / multigrid,
// by --set): solid2 11.9-15.3 /
// 12.7-15.3 degrees, height 0.156-0.168 / 0.160-0.237 m, toe 0.52-0.59 / 0.54-0.56 m; solid1
// 3.2-3.6 / 3.0-3.7 degrees, at the far wall, height 0.094-0.100 m but 0.164 in one multigrid
// member, whose top bin is a strip of particles left on the wall: a member's height is not a
// robust measure, the median is. The deposit is a straight slope (the repose analysis's own
// test: r^2 >= 0.95 over at least 5 points) in at least two of solid2's three members: its
// members had r^2 0.957-0.979 (five, IC(0)) and 0.968-0.980 (three, multigrid) at 4 s. With the
// lateral load of session 22 (lateral_load 0.5): solid2 11.2 / 14.8 / 14.3 degrees, r^2 0.885 /
// 0.980 / 0.971, height 0.150-0.224 m, toe 0.515-0.575 m; solid1 3.2-3.7 degrees, height
// 0.084-0.100 m. With 0.7 (session 23, the default): solid2 12.1 / 11.9 / 11.8 degrees, r^2
// 0.966 / 0.906 / 0.968, height 0.210-0.213 m, toe 0.540-0.567 m; solid1 3.0-3.7 degrees, height
// 0.098-0.106 m. With the cases' Courant number 0.05 and collision separation 0.1 (session 25):
// solid2 14.4 / 15.6 / 15.7 degrees, r^2 0.982 / 0.977 / 0.966, height 0.244-0.250 m, toe
// 0.519-0.524 m; solid1 6.0-7.3 degrees, height 0.123-0.192 m, toe 0.875-0.999 m. With the
// kernel's reciprocal (session 25, round-off): solid2 14.4 / 15.5 / 14.9 degrees, r^2 0.954 /
// 0.981 / 0.976, height 0.167-0.249 m, toe 0.525-0.534 m; solid1 5.6-7.7 degrees, height
// 0.107-0.174 m, toe 0.855-1.000 m.
TEST(SolidCollapse, AngleAndHeightIncreaseAndRunoutDecreasesWithFriction) {
  for (const auto* e : {&solid1(), &solid2()})
    for (const auto& c : *e) {
      const auto& r = c.repose;
      std::cout << "angle " << r.angle_deg << " deg (upper " << r.upper_angle_deg << ", lower "
                << r.lower_angle_deg << "), height " << r.height << " m, toe " << r.toe_x
                << " m, r2 " << r.r2 << "\n";
    }
  auto angle = [](const Collapse& c) { return c.repose.angle_deg; };
  auto height = [](const Collapse& c) { return c.repose.height; };
  auto toe = [](const Collapse& c) { return c.repose.toe_x; };
  EXPECT_GT(median(solid2(), angle), median(solid1(), angle) + 5.0);
  EXPECT_GT(median(solid2(), height), median(solid1(), height) + 0.03);
  EXPECT_LT(median(solid2(), toe), median(solid1(), toe) - 0.1);
  int wedges = 0;
  for (const auto& c : solid2()) wedges += c.repose.wedge;
  EXPECT_GE(wedges, 2) << "solid2's deposit should be a straight slope in most members";
}
