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
};

Collapse run_collapse(const std::string& file, double end) {
  const auto c = io::read_case(verify::case_path(file));
  Simulation<2> sim(c);
  const auto& ps = sim.particles();
  std::vector<double> x0(static_cast<size_t>(ps.size()));
  for (Index i = 0; i < ps.size(); ++i) x0[i] = ps.x[i][0];
  const double half = 0.075;  // m, middle of the 0.15 m column
  Collapse out;
  while (sim.time() < end - 1e-12) {
    sim.advance(end);
    if (sim.time() >= 0.2 && out.right_shift == 0.0) {  // early slump, t = 0.2 s
      double l = 0, r = 0;
      int nl = 0, nr = 0;
      // Ids are stable and particles are never reordered here; solids keep their index.
      for (Index i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != config::Kind::Solid) continue;
        (x0[i] < half ? l : r) += ps.x[i][0] - x0[i];
        (x0[i] < half ? nl : nr) += 1;
      }
      out.left_shift = l / nl;
      out.right_shift = r / nr;
    }
  }
  std::vector<double> xs, ys;
  for (Index i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == config::Kind::Solid) {
      xs.push_back(ps.x[i][0]);
      ys.push_back(ps.x[i][1]);
    }
  analysis::ReposeOptions opt;
  opt.l0 = c.l0;
  out.repose = analysis::repose_angle(xs, ys, opt);
  EXPECT_EQ(sim.lost_total(), 0);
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
// as the mean x displacement at t = 0.2 s of the particles that started in each half.
TEST(SolidCollapse, LeftHalfMovesFarLessThanRightHalf) {
  for (const auto* c : {&solid1(), &solid2()}) {
    std::cout << "left half " << c->left_shift << " m, right half " << c->right_shift << " m\n";
    EXPECT_GT(c->right_shift, 0.02);                  // the right half has slid (4 l0)
    EXPECT_LT(c->left_shift, 0.25 * c->right_shift);  // the left half barely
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
