#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <limits>

#include "../lattice.hpp"
#include "talus/core/parallel.hpp"
#include "talus/kernel/weight.hpp"
#include "talus/neighbors/compact_run.hpp"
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

TEST(NeighborSearch, TwoThreadsBuildTheOneThreadListAboveTheParallelThreshold) {
  // Above par::kParallelMin particles the rows are filled in blocks, one per thread, and copied
  // into place. 3D random points (20 000, about 30 neighbours each), the list built on two threads:
  // the one-thread list bit for bit (offsets, order, distances), and the neighbours of every
  // 50th particle those of brute force.
  const auto x = test::random_points<3>(20000, 1.0, 5);
  const Real radius = 0.07;
  const int before = par::max_threads();
  par::set_threads(1);
  NeighborSearch<3> s1;
  NeighborList one;
  s1.build(x, radius, one);
  par::set_threads(2);
  const bool two_threads = par::max_threads() >= 2;
  NeighborSearch<3> s2;
  NeighborList two;
  s2.build(x, radius, two);
  s2.build(x, radius, two);  // a second build reuses the buffers of the first
  par::set_threads(before);
  EXPECT_GT(one.pairs(), 20u * x.size());
  for (Index i = 0; i < one.rows(); i += 50) {
    std::vector<Index> got(one.index.begin() + one.begin(i), one.index.begin() + one.end(i)), want;
    for (Index j = 0; j < static_cast<Index>(x.size()); ++j)
      if (j != i && (x[j] - x[i]).squaredNorm() < radius * radius) want.push_back(j);
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, want) << "row " << i;
  }
  if (!two_threads) GTEST_SKIP() << "no second thread for sure: the blocks were not checked";
  EXPECT_EQ(two.offset, one.offset);
  EXPECT_EQ(two.index, one.index);
  EXPECT_EQ(two.r2, one.r2);
}

TEST(NeighborSearch, AnyTeamBuildsTheOneThreadListAsTheListGrowsAndShrinks) {
  // The threaded counting sort and the copy of the blocks behind the first one, for teams of two
  // and three (three blocks: two copied), on one
  // searcher whose list grows (the first block's storage, which is `out` itself, then too small)
  // and shrinks between builds. 2D random points, 12 000 (above par::kParallelMin).
  const auto x = test::random_points<2>(12000, 1.0, 9);
  const int before = par::max_threads();
  for (const int team : {2, 3}) {
    par::set_threads(team);
    if (par::max_threads() < team) continue;
    NeighborSearch<2> many;
    NeighborList got;
    for (const Real radius : {0.02, 0.035, 0.015, 0.04}) {
      par::set_threads(1);
      NeighborSearch<2> s1;
      NeighborList want;
      s1.build(x, radius, want);
      par::set_threads(team);
      many.build(x, radius, got);
      ASSERT_GT(want.pairs(), 5u * x.size()) << "radius " << radius;
      EXPECT_EQ(got.offset, want.offset) << team << " threads, radius " << radius;
      EXPECT_EQ(got.index, want.index) << team << " threads, radius " << radius;
      EXPECT_EQ(got.r2, want.r2) << team << " threads, radius " << radius;
    }
  }
  par::set_threads(before);
}

namespace {
template <int D>
void expect_vector_compaction_equals_portable(Real radius) {
  // compact_run's AVX-512 version against the portable loop, on runs of every length from 0 to
  // 40 (whole vectors and every tail) and at every seventh offset in a random cloud, the centre
  // particle i among the candidates: the same kept indices in the same order, the same squared
  // distances bit for bit.
  const auto x = test::random_points<D>(200, 1.0, 3);
  std::vector<Index> sorted(x.size());
  for (size_t k = 0; k < sorted.size(); ++k) sorted[k] = static_cast<Index>((k * 37) % x.size());
  const Real r2max = radius * radius;
  std::vector<Index> j1(64), j2(64);
  std::vector<Real> r1(64), r2(64);
  size_t kept = 0;
  for (Index len = 0; len <= 40; ++len)
    for (Index s0 = 0; s0 + len <= 150; s0 += 7) {
      const Index i = sorted[static_cast<size_t>(s0 + len / 2)];  // i itself in the run (not kept)
      const Vec<D> p = x[static_cast<size_t>(i)];
      const Index m1 = neighbors::compact_run_portable<D>(x.data(), sorted.data(), s0, s0 + len, p,
                                                          i, r2max, j1.data(), r1.data());
      const Index m2 = neighbors::compact_run<D>(true, x.data(), sorted.data(), s0, s0 + len, p, i,
                                                 r2max, j2.data(), r2.data());
      ASSERT_EQ(m1, m2) << D << "D, len " << len << " s0 " << s0;
      for (Index k = 0; k < m1; ++k) {
        ASSERT_EQ(j1[k], j2[k]) << D << "D, len " << len << " s0 " << s0 << " entry " << k;
        ASSERT_EQ(std::memcmp(&r1[k], &r2[k], sizeof(Real)), 0) << D << "D, len " << len;
      }
      kept += static_cast<size_t>(m1);
    }
  EXPECT_GT(kept, 1000u);  // the comparison saw kept candidates, not only empty runs
}
}  // namespace

TEST(NeighborSearch, VectorCompactionKeepsThePortableLoopsCandidatesBitForBit) {
  if (!neighbors::compact_run_vector_available())
    GTEST_SKIP() << "no AVX-512 on this CPU (or TALUS_SIMD=off)";
  expect_vector_compaction_equals_portable<2>(0.3);
  expect_vector_compaction_equals_portable<3>(0.5);
}

namespace {
// A list built at x0 and kept while every particle moves by up to d (random directions and
// lengths): its distances taken again at the new positions are the true ones, and every pair of
// a new search that it lacks weighs less than kernel::weight_bound_after_move of the largest
// displacement (the step-start list of Simulation, numerics.neighbor_reuse_weight).
template <int D>
void check_kept_list(Index count, Real radius, Real d, unsigned seed) {
  const auto x0 = test::random_points<D>(count, 1.0, seed);
  NeighborSearch<D> s;
  NeighborList kept, fresh;
  s.build(x0, radius, kept);
  auto x1 = x0;
  const auto step = test::random_points<D>(count, 2.0, seed + 1);  // in [0, 2)^D
  for (size_t i = 0; i < x1.size(); ++i) {
    Vec<D> v = step[i] - Vec<D>::Ones();
    if (v.norm() > 1.0) v /= v.norm();  // (length up to 1, denser near 1 in 3D)
    x1[i] += d * v;
  }
  ASSERT_EQ(s.built_positions(), x0);
  const Real moved = s.largest_displacement(x1);
  ASSERT_LE(moved, d * (1 + 1e-12));
  ASSERT_GT(moved, 0.9 * d);
  refresh_distances(kept, x1);
  for (Index i = 0; i < kept.rows(); ++i)
    for (Index k = kept.begin(i); k < kept.end(i); ++k)
      ASSERT_EQ(kept.r2[k], (x1[kept.index[k]] - x1[i]).squaredNorm()) << "row " << i;
  s.build(x1, radius, fresh);
  const Real bound = kernel::weight_bound_after_move(moved, radius);
  Real worst = 0.0;
  int missing = 0;
  for (Index i = 0; i < fresh.rows(); ++i) {
    std::vector<Index> have(kept.index.begin() + kept.begin(i), kept.index.begin() + kept.end(i));
    std::sort(have.begin(), have.end());
    for (Index k = fresh.begin(i); k < fresh.end(i); ++k)
      if (!std::binary_search(have.begin(), have.end(), fresh.index[k])) {
        ++missing;
        worst = std::max(worst, kernel::weight_r2(fresh.r2[k], radius * radius));
      }
  }
  std::cout << D << "D, " << count << " points, d = " << d / radius << " re: " << missing
            << " pairs missing, the heaviest " << worst << " against the bound " << bound << "\n";
  EXPECT_GT(missing, 0) << "nothing came into range: the bound was not put to the test";
  EXPECT_LT(worst, bound);
}
}  // namespace

TEST(NeighborSearch, AKeptListLacksOnlyPairsLighterThanTheBoundOfTheLargestMove) {
  check_kept_list<2>(4000, 0.04, 0.02 * 0.04, 21);
  check_kept_list<2>(4000, 0.04, 0.1 * 0.04, 22);
  check_kept_list<3>(6000, 0.08, 0.05 * 0.08, 23);
}

TEST(NeighborSearch, LargestDisplacementIsInfiniteForAPositionThatIsNot) {
  std::vector<Vec<2>> a{Vec<2>(0.0, 0.0), Vec<2>(1.0, 0.0), Vec<2>(0.0, 1.0)}, b = a;
  NeighborSearch<2> s;
  NeighborList nl;
  s.build(a, 1.5, nl);
  b[1] += Vec<2>(3.0, 4.0);
  EXPECT_EQ(s.largest_displacement(b), 5.0);
  b[2][0] = std::numeric_limits<Real>::quiet_NaN();
  EXPECT_EQ(s.largest_displacement(b), std::numeric_limits<Real>::infinity());
  b.pop_back();  // another number of particles than the search's
  EXPECT_EQ(s.largest_displacement(b), std::numeric_limits<Real>::infinity());
}
