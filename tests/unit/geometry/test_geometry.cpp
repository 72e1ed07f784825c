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
