#include <gtest/gtest.h>

#include <vector>

#include "talus/models/collision.hpp"
#include "talus/neighbors/neighbor_list.hpp"

using namespace talus;
using config::Kind;

namespace {
constexpr Real kL0 = 0.01;  // m
constexpr Real kDt = 1e-3;  // s

// Particles at rest: the first at the origin, the second d l0 from it along x, and a solid far
// from both; one collision pass (alpha_c = 0.5, e = 0.2) with the given separation.
struct Pair {
  std::vector<Vec<2>> x;
  std::vector<Vec<2>> u;
  std::vector<Kind> kind;
  std::vector<Real> rho;
  std::vector<Index> moving{0, 2};
  Index changed = 0;
  Pair(Kind second, Real d, Real separation)
      : x{Vec<2>(0, 0), Vec<2>(d * kL0, 0), Vec<2>(0.5, 0.5)},
        u(3, Vec<2>::Zero()),
        kind{Kind::Solid, second, Kind::Solid},
        rho{1000.0, 3000.0, 1000.0} {
    if (second == Kind::Solid) moving = {0, 1, 2};
    NeighborList nl;
    NeighborSearch<2>().build(x, 2.1 * kL0, nl);
    models::Collision<2>::Scratch ws;
    changed = models::Collision<2>::apply(nl, kind, moving, rho, kL0, {0.5, 0.2, separation}, kDt,
                                          x, u, ws);
  }
};
}  // namespace

// Without the separation a pair at rest inside alpha_c l0 is not a collision: nothing moves.
TEST(Collision, PairAtRestInsideTheCollisionDistanceStaysWithoutSeparation) {
  const Pair p(Kind::Solid, 0.1, 0.0);
  EXPECT_EQ(p.changed, 0);
  EXPECT_EQ(p.x[0], Vec<2>(0, 0));
  EXPECT_EQ(p.x[1], Vec<2>(0.1 * kL0, 0));
}

// With separation s each particle of an overlapping pair moves away from the other by s times
// the overlap (0.5 - d) l0 times the other's mass share (3000 / 4000 and 1000 / 4000 here), so
// the pair ends s of its overlap further apart; velocities do not change.
TEST(Collision, SeparationMovesAnOverlappingPairApartByItsMassShares) {
  const Real s = 0.2, d = 0.1;
  const Pair p(Kind::Solid, d, s);
  EXPECT_EQ(p.changed, 2);  // the far particle is not touched
  const Real overlap = (0.5 - d) * kL0;
  EXPECT_NEAR(p.x[0].x(), -s * 0.75 * overlap, 1e-15);
  EXPECT_NEAR(p.x[1].x(), d * kL0 + s * 0.25 * overlap, 1e-15);
  EXPECT_EQ(p.x[0].y(), 0.0);
  EXPECT_EQ(p.x[1].y(), 0.0);
  EXPECT_NEAR(p.x[1].x() - p.x[0].x() - d * kL0, s * overlap, 1e-15);
  EXPECT_EQ(p.x[2], Vec<2>(0.5, 0.5));
  for (const auto& v : p.u) EXPECT_EQ(v, Vec<2>::Zero());
}

// Against a wall particle (infinite mass) the solid takes the whole share; the wall stays.
TEST(Collision, SeparationMovesASolidOffAWallParticleByTheWholeShare) {
  const Real s = 0.2, d = 0.3;
  const Pair p(Kind::Wall, d, s);
  EXPECT_EQ(p.changed, 1);
  EXPECT_NEAR(p.x[0].x(), -s * (0.5 - d) * kL0, 1e-15);
  EXPECT_EQ(p.x[1], Vec<2>(d * kL0, 0));
  for (const auto& v : p.u) EXPECT_EQ(v, Vec<2>::Zero());
}
