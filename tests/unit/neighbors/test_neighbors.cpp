#include <gtest/gtest.h>

#include <algorithm>

#include "../lattice.hpp"
#include "talus/neighbors/neighbor_list.hpp"

using namespace talus;

namespace {
template <int D>
void expect_same(const NeighborList& a, const NeighborList& b) {
  ASSERT_EQ(a.rows(), b.rows());
  for (Index i = 0; i < a.rows(); ++i) {
    std::vector<Index> x(a.index.begin() + a.begin(i), a.index.begin() + a.end(i));
    std::vector<Index> y(b.index.begin() + b.begin(i), b.index.begin() + b.end(i));
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    ASSERT_EQ(x, y) << "row " << i;
  }
}

template <int D>
void check(const std::vector<Vec<D>>& x, Real radius) {
  NeighborSearch<D> s;
  NeighborList nl;
  s.build(x, radius, nl);
  expect_same<D>(nl, brute_force_neighbors<D>(x, radius));
  // Stored distances are the true squared distances.
  for (Index i = 0; i < nl.rows(); ++i)
    for (Index k = nl.begin(i); k < nl.end(i); ++k)
      ASSERT_NEAR(nl.r2[k], (x[nl.index[k]] - x[i]).squaredNorm(), 1e-15);
}
}  // namespace

TEST(NeighborSearch, EqualsBruteForceOnRandomPoints2D) {
  check<2>(test::random_points<2>(1500, 1.0, 7), 0.05);
}
TEST(NeighborSearch, EqualsBruteForceOnRandomPoints3D) {
  check<3>(test::random_points<3>(1500, 1.0, 11), 0.12);
}
TEST(NeighborSearch, EqualsBruteForceOnLattice2D) {
  check<2>(test::lattice<2>(30, 0.005), 0.0105);
}
TEST(NeighborSearch, EqualsBruteForceOnLattice3D) {
  check<3>(test::lattice<3>(10, 0.01), 0.021);
}

TEST(NeighborSearch, InteriorLatticeSiteHasN0Neighbours) {
  auto x = test::lattice<2>(11, 1.0);
  NeighborSearch<2> s;
  NeighborList nl;
  s.build(x, 2.1, nl);
  EXPECT_EQ(nl.count(5 * 11 + 5), 12);
  auto y = test::lattice<3>(7, 1.0);
  NeighborSearch<3> s3;
  s3.build(y, 2.1, nl);
  EXPECT_EQ(nl.count(3 * 49 + 3 * 7 + 3), 32);
}
