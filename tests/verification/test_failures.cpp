// Numerical trouble is reported, never silent (issue 3). The CLI tests provoke the solver
// failures through case values; a NaN cannot be provoked reliably that way, so it is injected.
#include <gtest/gtest.h>

#include <cmath>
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

// A pressure solve stopped by its cap names the particles of the largest residual rows (with
// the residual of each, largest first) and a likely cause; with on_ppe_failure: warn, the step
// goes on and reports the same message as a warning.
TEST(Failures, PpeCapNamesTheLargestResidualRowsOrWarns) {
  auto c =
      io::read_case(verify::case_path("hydrostatic/case.yaml"), {"numerics.ppe_max_iterations=1"});
  Simulation<2> sim(c);
  try {
    sim.advance(1.0);
    FAIL() << "a pressure solve capped at one iteration converged";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("did not converge at step 1"), std::string::npos) << m;
    EXPECT_NE(m.find("likely cause: "), std::string::npos) << m;
    const auto& who = sim.offenders();
    ASSERT_GE(who.size(), 1u);
    ASSERT_LE(who.size(), 10u);
    EXPECT_EQ(sim.offender_value_name(), "ppe_row_residual");
    ASSERT_EQ(sim.offender_values().size(), static_cast<size_t>(sim.particles().size()));
    Real prev = std::numeric_limits<Real>::infinity(), sum2 = 0.0;
    for (const Index i : who) {
      const Real r = sim.offender_values()[i];
      EXPECT_GT(r, 0.0);
      EXPECT_LE(r, prev) << "not largest first";
      prev = r;
      sum2 += r * r;
      EXPECT_NE(m.find(" " + std::to_string(sim.particles().id[i]) + " ("), std::string::npos)
          << "id " << sim.particles().id[i] << " missing from: " << m;
      EXPECT_NE(sim.particles().kind[i], config::Kind::Dummy);  // dummies are no unknowns
    }
    // The rows' share of the relative residual cannot exceed the whole.
    EXPECT_LE(std::sqrt(sum2), 1.0 + 1e-12);
  }

  c.numerics.on_ppe_failure = config::OnTrouble::Warn;
  Simulation<2> warned(c);
  const auto rep = warned.advance(1.0);
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_EQ(rep.warnings[0].key, "ppe_failure");
  EXPECT_NE(rep.warnings[0].message.find("largest residual rows"), std::string::npos);
  EXPECT_EQ(warned.steps(), 1);
  EXPECT_TRUE(warned.offenders().empty());
}
