#include <gtest/gtest.h>

#include "talus/kernel/weight.hpp"

using namespace talus;

// method.md section 3: the lattice sums are exact oracles, to 1e-6.
TEST(Weight, BoundedAndVanishesAtRe) {
  EXPECT_DOUBLE_EQ(kernel::weight(0.0, 2.1), 1.0);
  EXPECT_DOUBLE_EQ(kernel::weight(2.1, 2.1), 0.0);
  EXPECT_DOUBLE_EQ(kernel::weight(3.0, 2.1), 0.0);
  // (1 - r/re)^3 (1 + r/re)^3 at r = 1, re = 2.1
  const double q = 1.0 / 2.1;
  EXPECT_NEAR(kernel::weight(1.0, 2.1), std::pow(1 - q, 3) * std::pow(1 + q, 3), 1e-15);
}

TEST(Reference, LatticeSums2DMatchTable) {
  const auto r = kernel::lattice_reference<2>(1.0, 2.1);
  EXPECT_NEAR(r.n0, 2.505337, 1e-6);
  EXPECT_NEAR(r.lambda, 1.264422, 1e-6);
  EXPECT_EQ(r.count, 12);
}

TEST(Reference, LatticeSums3DMatchTable) {
  const auto r = kernel::lattice_reference<3>(1.0, 2.1);
  EXPECT_NEAR(r.n0, 4.998716, 1e-6);
  EXPECT_NEAR(r.lambda, 1.499305, 1e-6);
  EXPECT_EQ(r.count, 32);
}

TEST(Reference, LambdaScalesWithSpacingSquared) {
  const auto a = kernel::lattice_reference<2>(1.0, 2.1);
  const auto b = kernel::lattice_reference<2>(0.005, 2.1 * 0.005);
  EXPECT_NEAR(b.n0, a.n0, 1e-12);
  EXPECT_NEAR(b.lambda / (0.005 * 0.005), a.lambda, 1e-9);
}

TEST(Reference, ClassicKernelRegression2D) {
  EXPECT_NEAR(kernel::lattice_reference_classic_2d(1.0, 2.1).n0, 6.539697, 1e-6);
}
