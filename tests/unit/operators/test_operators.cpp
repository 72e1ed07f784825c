#include <gtest/gtest.h>

#include "../lattice.hpp"
#include "talus/operators/mps.hpp"

using namespace talus;

namespace {
template <int D>
struct Fixture {
  Real l0 = 0.01, re;
  std::vector<Vec<D>> x;
  NeighborList nl;
  kernel::Reference ref;
  explicit Fixture(int m) : re(2.1 * 0.01) {
    x = test::lattice<D>(m, l0);
    NeighborSearch<D> s;
    s.build(x, re, nl);
    ref = kernel::lattice_reference<D>(l0, re);
  }
  ops::Support<D> support() const { return {x, nl, re * re, ref.n0, ref.lambda}; }
  Index centre(int m) const {
    Index c = m / 2 + m * (m / 2);
    if constexpr (D == 3) c += m * m * (m / 2);
    return c;
  }
};
auto all = [](Index) { return true; };

template <int D>
void gradient_exact_for_linear() {
  const int m = 9;
  Fixture<D> f(m);
  Vec<D> a;
  for (int d = 0; d < D; ++d) a[d] = 1000.0 * (d + 1);
  std::vector<Real> phi;
  for (auto& p : f.x) phi.push_back(5.0 + a.dot(p));
  const Index c = f.centre(m);
  for (bool corrected : {false, true}) {
    const Vec<D> g = ops::gradient(f.support(), phi, phi[c], c, corrected, all);
    EXPECT_LT((g - a).norm(), 1e-9 * a.norm()) << "corrected=" << corrected;
  }
  // Corrected gradient: exact on a truncated support too (a corner site).
  const Vec<D> g = ops::gradient(f.support(), phi, phi[0], 0, true, all);
  EXPECT_LT((g - a).norm(), 1e-9 * a.norm());
}

template <int D>
void laplacian_exact_for_quadratic() {
  const int m = 9;
  Fixture<D> f(m);
  // phi = |x|^2: lap = 2D. The MPS Laplacian with lambda from the lattice is exact on the full
  // lattice for quadratics (sum w r_x^2 = lambda n0 / D by symmetry); tolerance is round-off.
  std::vector<Real> phi;
  for (auto& p : f.x) phi.push_back(p.squaredNorm());
  const Index c = f.centre(m);
  EXPECT_NEAR(ops::laplacian(f.support(), phi, c, all), 2.0 * D, 1e-9);
}

template <int D>
void divergence_exact_for_linear() {
  const int m = 9;
  Fixture<D> f(m);
  std::vector<Vec<D>> u;
  for (auto& p : f.x) {
    Vec<D> v = Vec<D>::Zero();
    v[0] = 3.0 * p[0];
    v[1] = -1.0 * p[1];
    u.push_back(v);
  }
  const Index c = f.centre(m);
  EXPECT_NEAR(ops::divergence(f.support(), u, c, [](Index) { return 1.0; }), 2.0, 1e-9);
}
}  // namespace

TEST(Gradient, ExactForLinearField2D) {
  gradient_exact_for_linear<2>();
}
TEST(Gradient, ExactForLinearField3D) {
  gradient_exact_for_linear<3>();
}
TEST(Laplacian, ExactForQuadraticField2D) {
  laplacian_exact_for_quadratic<2>();
}
TEST(Laplacian, ExactForQuadraticField3D) {
  laplacian_exact_for_quadratic<3>();
}
TEST(Divergence, ExactForLinearField2D) {
  divergence_exact_for_linear<2>();
}
TEST(Divergence, ExactForLinearField3D) {
  divergence_exact_for_linear<3>();
}

TEST(NumberDensity, InteriorEqualsN0) {
  Fixture<2> f(9);
  EXPECT_NEAR(ops::number_density(f.support(), f.centre(9), all), f.ref.n0, 1e-12);
  Fixture<3> g(7);
  EXPECT_NEAR(ops::number_density(g.support(), g.centre(7), all), g.ref.n0, 1e-12);
}

TEST(Gradient, MinimumPressureFormIsRepulsive) {
  // With phi_ref = min over the neighbourhood, every pair term pushes i away from j: the
  // gradient points from the low side into the high side, whatever the field.
  Fixture<2> f(9);
  std::vector<Real> phi(f.x.size());
  for (size_t i = 0; i < phi.size(); ++i) phi[i] = static_cast<Real>((i * 7919) % 13);
  const Index c = f.centre(9);
  Real pmin = phi[c];
  for (Index k = f.nl.begin(c); k < f.nl.end(c); ++k) pmin = std::min(pmin, phi[f.nl.index[k]]);
  const Vec<2> g = ops::gradient(f.support(), phi, pmin, c, false, all);
  Vec<2> expect = Vec<2>::Zero();
  for (Index k = f.nl.begin(c); k < f.nl.end(c); ++k) {
    const Vec<2> r = f.x[f.nl.index[k]] - f.x[c];
    expect += (phi[f.nl.index[k]] - pmin) * r * f.support().w(k) / r.squaredNorm();
  }
  EXPECT_LT((g - expect * 2.0 / f.ref.n0).norm(), 1e-9 * (1 + g.norm()));
}
