// Numerical trouble is reported, never silent (issue 3). The CLI tests provoke the solver
// failures through case values; a NaN cannot be provoked reliably that way, so it is injected.
#include <gtest/gtest.h>

#include <limits>

#include "support.hpp"
#include "talus/core/error.hpp"

using namespace talus;

TEST(Failures, NaNVelocityStopsTheStepNamingTheParticle) {
  const auto c = io::read_case(verify::case_path("hydrostatic/case.yaml"));
  Simulation<2> sim(c);
  sim.advance(1.0);
  // A fluid particle in the middle of the tank gets a NaN velocity.
  Index victim = -1;
  for (Index i = 0; i < sim.particles().size() && victim < 0; ++i)
    if (sim.particles().kind[i] == config::Kind::Fluid && sim.particles().x[i][1] > 0.1) victim = i;
  ASSERT_GE(victim, 0);
  const auto id = sim.particles().id[victim];
  sim.particles().u[victim][0] = std::numeric_limits<double>::quiet_NaN();
  try {
    for (int k = 0; k < 5; ++k) sim.advance(1.0);
    FAIL() << "a NaN velocity went unnoticed";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("non-finite"), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(id)), std::string::npos) << m;
    EXPECT_NE(m.find("at step"), std::string::npos) << m;
    EXPECT_FALSE(sim.offenders().empty());
  }
}
