#include <gtest/gtest.h>

#include "talus/geometry/build.hpp"
#include "talus/io/case_reader.hpp"

using namespace talus;

TEST(Geometry, PaperTankHas3138Particles) {
  // method.md 9 / 10.1: 30 x 60 water particles, a 1.0 x 0.6 m tank with one wall and two dummy
  // layers: 206 x 3 floor + 2 x 120 x 3 side = 1338 boundary particles.
  const auto c = io::read_case(std::string(TALUS_SOURCE_DIR) + "/cases/paper/fluid2.yaml");
  const auto ps = geometry::build_particles<2>(c);
  std::array<int, 4> count{};
  for (auto k : ps.kind) ++count[static_cast<size_t>(k)];
  EXPECT_EQ(count[0], 1800);
  EXPECT_EQ(count[2] + count[3], 1338);
  EXPECT_EQ(count[2], 200 + 2 * 120 + 2);  // the inner ring: floor, two sides, two corners
  EXPECT_EQ(ps.size(), 3138);
  // Ids are unique and dense.
  std::vector<char> seen(static_cast<size_t>(ps.size()), 0);
  for (auto id : ps.id) {
    ASSERT_GE(id, 0);
    ASSERT_LT(id, ps.size());
    EXPECT_FALSE(seen[static_cast<size_t>(id)]);
    seen[static_cast<size_t>(id)] = 1;
  }
}

// A block's jitter moves each particle of it by less than jitter l0 along each axis, the same on
// every build (a fixed seed per block), and leaves the other blocks and the walls on the lattice.
TEST(Geometry, JitterIsBoundedDeterministicAndOnlyOnItsBlock) {
  auto c = io::read_case(std::string(TALUS_SOURCE_DIR) + "/cases/paper/solid2.yaml");
  const auto lattice = geometry::build_particles<2>(c);
  c.blocks[0].jitter = 0.15;
  const auto a = geometry::build_particles<2>(c);
  const auto b = geometry::build_particles<2>(c);
  ASSERT_EQ(a.size(), lattice.size());
  double largest = 0.0, moved_walls = 0.0, mean = 0.0;
  int solids = 0;
  for (Index i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.x[i], b.x[i]) << "particle " << i;
    const Vec<2> d = a.x[i] - lattice.x[i];
    if (a.kind[i] == config::Kind::Solid) {
      largest = std::max(largest, d.cwiseAbs().maxCoeff());
      mean += d.norm();
      ++solids;
    } else {
      moved_walls = std::max(moved_walls, d.norm());
    }
  }
  mean /= solids;
  EXPECT_LT(largest, 0.15 * c.l0);
  EXPECT_EQ(moved_walls, 0.0);
  // Uniform in [-a, a) per axis: the mean offset is about 0.77 a in 2D; anything far below
  // would mean most particles did not move.
  EXPECT_GT(mean, 0.5 * 0.15 * c.l0);
}
