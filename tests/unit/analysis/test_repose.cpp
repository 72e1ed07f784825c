// The repose-angle analysis (method.md section 8) on synthetic deposits of known shape.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "talus/analysis/repose.hpp"

using namespace talus;

namespace {
constexpr double kL0 = 0.005;  // m

// A 2D deposit on the lattice: columns i = 0.. of particles up to height h(x) above the floor
// at y = 0, filled row by row (particle centres at (i + 1/2) l0).
template <class H>
void deposit(H height, double x_end, std::vector<double>& xs, std::vector<double>& ys) {
  for (int i = 0; (i + 0.5) * kL0 < x_end; ++i) {
    const double x = (i + 0.5) * kL0;
    const int rows = static_cast<int>(std::lround(height(x) / kL0));
    for (int j = 0; j < rows; ++j) {
      xs.push_back(x);
      ys.push_back((j + 0.5) * kL0);
    }
  }
}

analysis::ReposeOptions options() {
  analysis::ReposeOptions o;
  o.l0 = kL0;
  return o;
}
}  // namespace

// A straight wedge of known slope: the fit returns its angle. The surface is quantised to whole
// rows (at most l0/2 off), which over a 0.2 m slope is an angle error well below half a degree.
TEST(Repose, WedgeAngleIsRecovered) {
  for (double deg : {15.0, 25.0, 35.0}) {
    const double t = std::tan(deg * std::numbers::pi / 180.0);
    const double h0 = 0.2 * t + 0.01;
    std::vector<double> xs, ys;
    deposit([&](double x) { return std::max(0.0, h0 - t * x); }, h0 / t, xs, ys);
    const auto r = analysis::repose_angle(xs, ys, options());
    EXPECT_NEAR(r.angle_deg, deg, 0.5) << deg;
    EXPECT_NEAR(r.upper_angle_deg, deg, 1.0) << deg;
    EXPECT_NEAR(r.lower_angle_deg, deg, 1.0) << deg;
    EXPECT_TRUE(r.wedge);
    EXPECT_NEAR(r.height, h0, kL0);
  }
}

// A standing block has no slope between 15 and 85 % of its height: the analysis says so (90
// degrees, not a wedge) instead of fitting a line to nothing.
TEST(Repose, StandingBlockIsACliffNotAWedge) {
  std::vector<double> xs, ys;
  deposit([](double) { return 0.3; }, 0.15, xs, ys);
  const auto r = analysis::repose_angle(xs, ys, options());
  EXPECT_EQ(r.angle_deg, 90.0);
  EXPECT_FALSE(r.wedge);
  EXPECT_GE(r.fit_x0, 0.0);
  EXPECT_LE(r.fit_x1, 0.15);
}

// A flat layer spread over the floor: an angle near zero.
TEST(Repose, FlatLayerHasNoAngle) {
  std::vector<double> xs, ys;
  deposit([](double x) { return x < 0.5 ? 0.03 : 0.02; }, 1.0, xs, ys);
  const auto r = analysis::repose_angle(xs, ys, options());
  EXPECT_LT(std::abs(r.angle_deg), 3.0);
}

// A stray particle (thrown out of the pile, or stuck alone high on a wall) is left out: it sets
// neither the height nor the toe, and the angle is that of the deposit.
TEST(Repose, StrayParticlesAreLeftOut) {
  const double t = std::tan(25.0 * std::numbers::pi / 180.0);
  const double h0 = 0.2 * t + 0.01;
  std::vector<double> xs, ys;
  deposit([&](double x) { return std::max(0.0, h0 - t * x); }, h0 / t, xs, ys);
  const auto clean = analysis::repose_angle(xs, ys, options());
  xs.push_back(0.0025);  // alone on the wall, far above the pile
  ys.push_back(0.45);
  xs.push_back(0.9);  // thrown far beyond the toe
  ys.push_back(0.0025);
  const auto r = analysis::repose_angle(xs, ys, options());
  EXPECT_EQ(r.strays, 2);
  EXPECT_EQ(r.angle_deg, clean.angle_deg);
  EXPECT_EQ(r.height, clean.height);
  EXPECT_EQ(r.toe_x, clean.toe_x);
}
