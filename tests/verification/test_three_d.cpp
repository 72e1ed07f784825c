#include <gtest/gtest.h>

#include "support.hpp"

using namespace talus;

// The 3D case runs to its end time: no NaN, no particle lost, particle count kept (issue 2).
TEST(DamBreak3D, RunsToEndWithoutNaNOrLoss) {
  const auto c = io::read_case(verify::case_path("dam-break-3d/case.yaml"));
  Simulation<3> sim(c);
  const Index n0 = sim.particles().size();
  ASSERT_EQ(sim.derived().count_by_kind[0], 2000);
  double front0 = 0.0;
  for (Index i = 0; i < n0; ++i)
    if (sim.particles().kind[i] == config::Kind::Fluid)
      front0 = std::max(front0, sim.particles().x[i][0]);
  verify::run_to(sim, c.end_time);
  EXPECT_NEAR(sim.time(), c.end_time, 1e-12);
  const auto& ps = sim.particles();
  EXPECT_EQ(ps.size(), n0);
  EXPECT_EQ(sim.lost_total(), 0);
  double front = 0.0;
  for (Index i = 0; i < ps.size(); ++i) {
    ASSERT_TRUE(ps.x[i].allFinite()) << "id " << ps.id[i];
    ASSERT_TRUE(ps.u[i].allFinite()) << "id " << ps.id[i];
    ASSERT_TRUE(std::isfinite(ps.p[i])) << "id " << ps.id[i];
    if (ps.kind[i] == config::Kind::Fluid) front = std::max(front, ps.x[i][0]);
  }
  // It did collapse: by 0.3 s the surge has crossed most of the 0.4 m box.
  EXPECT_GT(front, front0 + 0.15);
}
