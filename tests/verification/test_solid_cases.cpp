// The paper's solid collapses (Kim, Yu & Ahn 2018, fig. 4 c-d): qualitative results that hold.
// The quantitative repose targets of issue 5 are not met yet (docs/solid-model.md).
#include <gtest/gtest.h>

#include <iostream>

#include "support.hpp"
#include "talus/analysis/repose.hpp"

using namespace talus;

namespace {
struct Collapse {
  analysis::ReposeResult repose;
  double left_shift = 0.0, right_shift = 0.0;  // mean x displacement of each half column, m
  double wall_quarter = 0.0;  // m, mean |x displacement| of the quarter next to the wall
  double free_quarter = 0.0;  // m, mean x displacement of the quarter at the free face
};

Collapse run_collapse(const std::string& file, double end) {
  const auto c = io::read_case(verify::case_path(file));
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
  // The odd particle thrown off the floor is removed (the cases allow 10, docs/solid-model.md);
  // more than 5 of 1 800 would mean the collapse is blowing up, not shedding strays.
  std::cout << file << ": " << sim.lost_total() << " particles lost\n";
  EXPECT_LE(sim.lost_total(), 5);
  return out;
}

const Collapse& solid1() {
  static const Collapse c = run_collapse("paper/solid1.yaml", 1.5);
  return c;
}
const Collapse& solid2() {
  static const Collapse c = run_collapse("paper/solid2.yaml", 1.5);
  return c;
}
}  // namespace

// Paper: the wall-supported left side barely moves while the right side slides off. Measured
// at t = 0.2 s as the mean x displacement of the particles that started in the quarter of the
// column next to the wall (|dx|) and in the quarter at its free face. (The halves are printed
// too: the upper left corner fails as well, above the failure plane from the toe, so the left
// half moves 0.28-0.29 of the right half; docs/solid-model.md.)
TEST(SolidCollapse, WallSideMovesFarLessThanFreeSide) {
  for (const auto* c : {&solid1(), &solid2()}) {
    std::cout << "wall-side quarter " << c->wall_quarter << " m, free-face quarter "
              << c->free_quarter << " m; left half " << c->left_shift << " m, right half "
              << c->right_shift << " m\n";
    EXPECT_GT(c->free_quarter, 0.02);                    // the free side has slid (4 l0)
    EXPECT_LT(c->wall_quarter, 0.25 * c->free_quarter);  // the wall side barely
  }
}

// Higher friction: steeper, higher deposit, shorter runout (paper fig. 4 c-d, eq. 11 trend).
TEST(SolidCollapse, AngleAndHeightIncreaseAndRunoutDecreasesWithFriction) {
  const auto& a = solid1().repose;
  const auto& b = solid2().repose;
  for (const auto* r : {&a, &b})
    std::cout << "angle " << r->angle_deg << " deg (upper " << r->upper_angle_deg << ", lower "
              << r->lower_angle_deg << "), height " << r->height << " m, toe " << r->toe_x
              << " m, r2 " << r->r2 << "\n";
  EXPECT_GT(b.angle_deg, a.angle_deg + 5.0);
  EXPECT_GT(b.height, a.height + 0.03);
  EXPECT_LT(b.toe_x, a.toe_x - 0.1);
  EXPECT_TRUE(b.wedge) << "solid2 deposit should be a straight slope, r2 = " << b.r2;
}
