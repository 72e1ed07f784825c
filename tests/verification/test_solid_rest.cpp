// Solids at rest and at the Coulomb limit (issue 5): a layer on a floor under tilted gravity, a
// column held in a box, and a gate that moves as prescribed. Default numerics throughout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "support.hpp"
#include "talus/geometry/build.hpp"

using namespace talus;

namespace {
config::Case solid_case(double l0, double mu) {
  config::Case c;
  c.dimension = 2;
  c.l0 = l0;
  c.gravity = {0.0, -9.81, 0.0};
  c.materials.push_back({"soil", config::Kind::Solid, 1000.0, 0.0, mu});
  c.materials.push_back({"tank", config::Kind::Wall, 1000.0, 0.0, 0.0});
  return c;
}

struct Layer {
  double mean_shift = 0.0;  // m, mean x displacement of the middle third after 0.5 s
  double coulomb = 0.0;     // m, what a rigid block sliding with Coulomb friction covers
};

// A 0.6 m x 0.04 m layer (60 x 4 particles at l0 = 10 mm) on the floor of a 1.2 m tank, gravity
// tilted by beta with tan(beta) = ratio * mu: x is along the floor, downhill.
Layer tilted_layer(double mu, double ratio) {
  auto c = solid_case(0.01, mu);
  const double beta = std::atan(ratio * mu);
  c.gravity = {9.81 * std::sin(beta), -9.81 * std::cos(beta), 0.0};
  c.domain_min = {-0.1, -0.1, 0.0};
  c.domain_max = {1.3, 0.5, 0.0};
  c.tanks.push_back({"tank", {0.0, 0.0, 0.0}, {1.2, 0.3, 0.0}, 1, 2});
  c.blocks.push_back({"soil", {0.3, 0.0, 0.0}, {0.9, 0.04, 0.0}, {}});
  Simulation<2> sim(c);
  const auto& ps = sim.particles();
  std::vector<double> x0(static_cast<size_t>(ps.size()));
  for (Index i = 0; i < ps.size(); ++i) x0[i] = ps.x[i][0];
  const double end = 0.5;
  verify::run_to(sim, end);
  Layer out;
  int n = 0;
  for (Index i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == config::Kind::Solid && x0[i] > 0.5 && x0[i] < 0.7) {
      out.mean_shift += ps.x[i][0] - x0[i];
      ++n;
    }
  out.mean_shift /= n;
  out.coulomb = std::max(0.0, 0.5 * 9.81 * (std::sin(beta) - mu * std::cos(beta)) * end * end);
  EXPECT_EQ(sim.lost_total(), 0);
  return out;
}
}  // namespace

// The Coulomb threshold of the friction model: at rest below tan(beta) = mu, sliding above it
// (issue 5: at rest, < 0.1 l0 in 0.5 s, for tan(beta) = 0.8 mu; sliding for 1.2 mu). "Sliding"
// is asserted as more than 1 l0 (ten times the rest bound); a rigid Coulomb block would cover
// 4.8 l0 (mu 0.2) and 8.8 l0 (mu 0.4), printed beside the measured shift.
TEST(SolidRest, CoulombThresholdOfATiltedLayer) {
  const double l0 = 0.01;
  for (double mu : {0.2, 0.4}) {
    const auto hold = tilted_layer(mu, 0.8);
    const auto slide = tilted_layer(mu, 1.2);
    std::cout << "mu " << mu << ": tan(beta) = 0.8 mu shift " << hold.mean_shift / l0
              << " l0; 1.2 mu shift " << slide.mean_shift / l0 << " l0 (rigid Coulomb block "
              << slide.coulomb / l0 << " l0)\n";
    EXPECT_LT(std::abs(hold.mean_shift), 0.1 * l0) << "mu " << mu;
    EXPECT_GT(slide.mean_shift, 1.0 * l0) << "mu " << mu;
  }
}

// A column standing in a box that fits it on all sides (0.15 m x 0.30 m, l0 = 10 mm, the box
// 0.05 m taller): no particle creeps more than 0.1 l0 between 0.1 s (after the start-up
// compression of the PPE) and 1.1 s, and the largest speed at the end is far below the
// settling threshold of 1e-3 m/s.
TEST(SolidRest, ColumnInABoxStaysAtRest) {
  const double l0 = 0.01;
  auto c = solid_case(l0, 0.4);
  c.domain_min = {-0.05, -0.05, 0.0};
  c.domain_max = {0.2, 0.45, 0.0};
  c.tanks.push_back({"tank", {0.0, 0.0, 0.0}, {0.15, 0.35, 0.0}, 1, 2});
  c.blocks.push_back({"soil", {0.0, 0.0, 0.0}, {0.15, 0.30, 0.0}, {}});
  Simulation<2> sim(c);
  const auto& ps = sim.particles();
  verify::run_to(sim, 0.1);
  const auto x1 = ps.x;
  verify::run_to(sim, 1.1);
  double creep = 0.0;
  for (Index i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == config::Kind::Solid) creep = std::max(creep, (ps.x[i] - x1[i]).norm());
  std::cout << "largest displacement 0.1-1.1 s: " << creep / l0 << " l0, max solid speed "
            << sim.last().max_solid_speed << " m/s\n";
  EXPECT_LT(creep, 0.1 * l0);
  EXPECT_LT(sim.last().max_solid_speed, 1e-4);
}

// A column at rest in a box, as above but from a randomised packing (`jitter: 0.15`, mu = 0.4),
// with the friction stage `projected`: the pressure holds steady from step to step. Measured: the
// median of P / (rho g depth) over the particles deeper than 4 l0, sampled every 2 ms over
// 0.5-1 s, has a standard deviation of 0.01 with `projected` and 0.63 with `corrected`, the
// default, whose friction after the pressure correction makes the pressure ring in an uneven
// packing (docs/solid-model.md, session 6). The bound 0.1 lies between the two.
TEST(SolidRest, ProjectedFrictionKeepsThePressureOfAJitteredColumnSteady) {
  const double l0 = 0.01, rho = 1000.0, g = 9.81;
  auto c = solid_case(l0, 0.4);
  c.numerics.friction.stage = config::FrictionStage::Projected;
  c.domain_min = {-0.05, -0.05, 0.0};
  c.domain_max = {0.25, 0.45, 0.0};
  c.tanks.push_back({"tank", {0.0, 0.0, 0.0}, {0.15, 0.35, 0.0}, 1, 2});
  config::Block soil{"soil", {0.0, 0.0, 0.0}, {0.15, 0.30, 0.0}, {}};
  soil.jitter = 0.15;
  c.blocks.push_back(soil);
  Simulation<2> sim(c);
  const auto& ps = sim.particles();
  std::vector<double> medians;
  for (int k = 0; k <= 250; ++k) {
    verify::run_to(sim, 0.5 + 0.002 * k);
    // Depth below the top of the particle's column (bins of 2 l0).
    std::vector<double> top(16, -1.0);
    auto bin = [&](Index i) {
      return std::clamp(static_cast<int>(std::floor(ps.x[i][0] / (2 * l0))), 0, 15);
    };
    for (Index i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == config::Kind::Solid) top[bin(i)] = std::max(top[bin(i)], ps.x[i][1]);
    std::vector<double> ratio;
    for (Index i = 0; i < ps.size(); ++i) {
      if (ps.kind[i] != config::Kind::Solid) continue;
      const double depth = top[bin(i)] - ps.x[i][1];
      if (depth > 4 * l0) ratio.push_back(ps.p[i] / (rho * g * depth));
    }
    ASSERT_FALSE(ratio.empty());
    std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2, ratio.end());
    medians.push_back(ratio[ratio.size() / 2]);
  }
  double mean = 0.0, var = 0.0;
  for (double m : medians) mean += m / medians.size();
  for (double m : medians) var += (m - mean) * (m - mean) / medians.size();
  std::cout << "P / (rho g depth) median over 0.5-1 s: mean " << mean << ", sd " << std::sqrt(var)
            << "; max solid speed at 1 s " << sim.last().max_solid_speed << " m/s\n";
  EXPECT_LT(std::sqrt(var), 0.1);
  EXPECT_EQ(sim.lost_total(), 0);
}

// A wedge (staircase of lattice columns, 0.20 m high against the left wall, l0 = 10 mm, 20
// layers) whose slope is below the friction angle, tan = 0.8 mu with mu = 0.4, stays at rest: the
// slope changes by less than 0.5 degrees over 1 s (the settling test of method.md 8) and the
// largest solid speed is below the settling threshold of 1e-3 m/s. It needs the friction warm
// start: rebuilding the whole friction of a 20-layer pile within 20 sweeps every step left it
// creeping at 6e-3 m/s, its top slumping (docs/solid-model.md).
TEST(SolidRest, WedgeBelowTheFrictionAngleStaysAtRest) {
  const double l0 = 0.01, mu = 0.4, tan_slope = 0.8 * mu, height = 0.2;
  auto c = solid_case(l0, mu);
  c.domain_min = {-0.05, -0.05, 0.0};
  c.domain_max = {1.05, 0.5, 0.0};
  c.tanks.push_back({"tank", {0.0, 0.0, 0.0}, {1.0, 0.4, 0.0}, 1, 2});
  const double length = height / tan_slope;
  for (int k = 0; (k + 0.5) * l0 < length; ++k) {
    const double h = std::round(height * (1.0 - (k + 0.5) * l0 / length) / l0) * l0;
    if (h >= l0) c.blocks.push_back({"soil", {k * l0, 0.0, 0.0}, {(k + 1) * l0, h, 0.0}, {}});
  }
  Simulation<2> sim(c);
  const auto before = verify::solid_slope(sim, l0);
  verify::run_to(sim, 1.0);
  const auto after = verify::solid_slope(sim, l0);
  std::cout << "wedge at tan = 0.8 mu: " << before.angle_deg << " -> " << after.angle_deg
            << " deg, height " << before.height << " -> " << after.height << " m, max solid speed "
            << sim.last().max_solid_speed << " m/s\n";
  ASSERT_TRUE(before.wedge);
  EXPECT_NEAR(before.angle_deg, std::atan(tan_slope) * 180 / M_PI, 1.0);
  EXPECT_LT(std::abs(after.angle_deg - before.angle_deg), 0.5);
  EXPECT_LT(sim.last().max_solid_speed, 1e-3);
  EXPECT_EQ(sim.lost_total(), 0);
}

// A gate (wall block with a motion) moves by velocity x (stop - start) and then stays; the
// steps are not cut at `stop`, so the last moving step may overrun it by one dt.
TEST(SolidRest, GateMovesAsPrescribed) {
  auto c = solid_case(0.01, 0.4);
  c.domain_min = {-0.05, -0.05, 0.0};
  c.domain_max = {0.4, 0.6, 0.0};
  c.tanks.push_back({"tank", {0.0, 0.0, 0.0}, {0.35, 0.3, 0.0}, 1, 2});
  c.blocks.push_back({"soil", {0.0, 0.0, 0.0}, {0.1, 0.1, 0.0}, {}});
  config::Block gate{"tank", {0.1, 0.0, 0.0}, {0.13, 0.12, 0.0}, {}};
  gate.motion = {true, {0.0, 0.5, 0.0}, 0.05, 0.25};
  c.blocks.push_back(gate);
  Simulation<2> sim(c);
  const auto& ps = sim.particles();
  std::vector<double> y0(static_cast<size_t>(ps.size()));
  for (Index i = 0; i < ps.size(); ++i) y0[i] = ps.x[i][1];
  const auto ranges = geometry::block_id_ranges(c);
  verify::run_to(sim, 0.4);
  int gates = 0;
  for (Index i = 0; i < ps.size(); ++i) {
    const auto id = ps.id[i];
    const double dy = ps.x[i][1] - y0[static_cast<size_t>(id)];
    if (id >= ranges[1][0] && id < ranges[1][1]) {
      ++gates;
      EXPECT_GE(dy, 0.5 * 0.2 - 1e-12);
      EXPECT_LE(dy, 0.5 * (0.2 + c.numerics.dt_max) + 1e-12);
      EXPECT_EQ(ps.u[i].norm(), 0.0);
    } else if (ps.kind[i] == config::Kind::Wall) {
      EXPECT_EQ(dy, 0.0);  // the tank stays
    }
  }
  EXPECT_EQ(gates, 3 * 12);
}
