#include <gtest/gtest.h>

#include <cmath>

#include "support.hpp"
#include "talus/analysis/measures.hpp"

using namespace talus;

// Water at rest in a tank for 1 s (issue 2): pressure within 5 % of rho g h below the top three
// layers, max speed below 1e-2 m/s, free surface flat to within l0.
TEST(Hydrostatic, PressureSpeedAndSurfaceAfterOneSecond) {
  const auto c = io::read_case(verify::case_path("hydrostatic/case.yaml"));
  Simulation<2> sim(c);
  double vmax_late = 0.0;
  verify::run_sampled<2>(sim, 1.0, 0.05, [&](const Simulation<2>& s) {
    if (s.time() > 0.5) vmax_late = std::max(vmax_late, s.last().max_speed);
  });
  const auto& ps = sim.particles();
  const double l0 = c.l0, depth0 = 0.2, rho = 1000.0, gz = 9.81;
  const double top = depth0 - 0.5 * l0;  // initial top-row centre height
  double worst = 0.0;
  int checked = 0;
  for (Index i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != config::Kind::Fluid) continue;
    const double h = top - ps.x[i][1];
    if (h < 3 * l0) continue;
    const double ref = rho * gz * h;
    worst = std::max(worst, std::abs(ps.p[i] - ref) / ref);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, 0.05) << "worst relative pressure error";
  EXPECT_LT(sim.last().max_speed, 1e-2);
  EXPECT_LT(vmax_late, 1e-2) << "largest speed over 0.5..1 s";
  const auto prof = analysis::surface_profile(ps, 0.0, 0.2, l0);
  double hmin = 1e9, hmax = -1e9;
  for (double h : prof) {
    ASSERT_FALSE(std::isnan(h));
    hmin = std::min(hmin, h);
    hmax = std::max(hmax, h);
  }
  EXPECT_LT(hmax - hmin, l0) << "surface spread";
  EXPECT_NEAR(hmax, depth0, l0);
  EXPECT_EQ(sim.lost_total(), 0);
}
