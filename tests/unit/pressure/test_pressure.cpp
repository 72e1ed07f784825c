#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <limits>
#include <random>

#include "../lattice.hpp"
#include "talus/pressure/ppe.hpp"

using namespace talus;
using config::Kind;

namespace {
template <int D>
struct Block {
  Real l0 = 0.01, re = 0.021;
  int m;
  std::vector<Vec<D>> x;
  NeighborList nl;
  kernel::Reference ref;
  explicit Block(int m_) : m(m_) {
    x = test::lattice<D>(m, l0);
    NeighborSearch<D> s;
    s.build(x, re, nl);
    ref = kernel::lattice_reference<D>(l0, re);
  }
  ops::Support<D> support() const { return {x, nl, re * re, ref.n0, ref.lambda}; }
  // Is site i in the outer layer of the block?
  bool outer(Index i) const {
    int rest = i;
    for (int d = 0; d < D; ++d) {
      const int c = rest % m;
      rest /= m;
      if (c == 0 || c == m - 1) return true;
    }
    return false;
  }
};

// The PPE inputs of a fluid block at rest (water, n = n0), its outer layer Dirichlet.
struct BlockInputs {
  Index n;
  std::vector<Kind> kind;
  std::vector<Real> rho, nd;
  std::vector<Vec<2>> u;
  std::vector<std::uint8_t> dir;
  explicit BlockInputs(const Block<2>& b)
      : n(static_cast<Index>(b.x.size())),
        kind(static_cast<size_t>(n), Kind::Fluid),
        rho(static_cast<size_t>(n), 1000.0),
        nd(static_cast<size_t>(n), b.ref.n0),
        u(static_cast<size_t>(n), Vec<2>::Zero()),
        dir(static_cast<size_t>(n), 0) {
    for (Index i = 0; i < n; ++i) dir[i] = b.outer(i);
  }
};

template <int D>
void surface_is_outer_layer() {
  Block<D> b(D == 2 ? 12 : 8);
  const Index n = static_cast<Index>(b.x.size());
  std::vector<Kind> kind(static_cast<size_t>(n), Kind::Fluid);
  std::vector<Real> nd(static_cast<size_t>(n));
  const auto s = b.support();
  for (Index i = 0; i < n; ++i) nd[i] = ops::number_density(s, i, [](Index) { return true; });
  config::Numerics num;
  std::vector<std::uint8_t> surf;
  Vec<D> up = Vec<D>::Unit(D - 1);
  pressure::detect_free_surface<D>(s, kind, nd, b.ref.n0, b.ref.count, num, up, b.l0, surf);
  for (Index i = 0; i < n; ++i) EXPECT_EQ(surf[i] != 0, b.outer(i)) << "site " << i;
}
}  // namespace

TEST(FreeSurface, RestingBlockFlagsExactlyItsOuterLayer2D) {
  surface_is_outer_layer<2>();
}
TEST(FreeSurface, RestingBlockFlagsExactlyItsOuterLayer3D) {
  surface_is_outer_layer<3>();
}

TEST(ConjugateGradient, SolvesManufacturedPpeSystemEveryPreconditioner) {
  // The PPE matrix of a 20 x 20 block with its outer layer Dirichlet; manufactured solution
  // P(x, y) = 1000 (1 + x + 2 y^2); b = A P. CG must return P to the solver tolerance.
  Block<2> b(20);
  BlockInputs in(b);
  const Index n = in.n;
  config::Numerics num;
  const auto s = b.support();
  pressure::PressureSolver<2> ppe;
  std::vector<Real> p(static_cast<size_t>(n), 0.0);
  // Assembles the matrix.
  ppe.solve({s, in.kind, in.u, in.rho, in.nd, in.nd, in.dir, num, 1e-3}, p);
  const auto& a = ppe.matrix();
  // Symmetric.
  for (Index r = 0; r < a.n; ++r)
    for (Index k = a.offset[r]; k < a.offset[r + 1]; ++k) {
      const Index c = a.col[k];
      Real back = 0;
      for (Index q = a.offset[c]; q < a.offset[c + 1]; ++q)
        if (a.col[q] == r) back = a.val[q];
      ASSERT_DOUBLE_EQ(a.val[k], back);
    }
  std::vector<Real> exact;
  for (Index i = 0; i < n; ++i)
    if (!in.dir[i]) exact.push_back(1000.0 * (1 + b.x[i][0] + 2 * b.x[i][1] * b.x[i][1]));
  ASSERT_EQ(static_cast<Index>(exact.size()), a.n);
  std::vector<Real> rhs;
  a.multiply(exact, rhs);
  for (auto pc :
       {config::Preconditioner::Jacobi, config::Preconditioner::IncompleteCholesky,
        config::Preconditioner::ModifiedIncompleteCholesky, config::Preconditioner::Amg}) {
    pressure::ConjugateGradient cg;
    std::vector<Real> x(exact.size(), 0.0);
    const auto rep = cg.solve(a, rhs, x, {1e-10, 1000, pc});
    EXPECT_TRUE(rep.converged);
    EXPECT_LE(rep.residual, 1e-10);
    Real err = 0, ref = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      err = std::max(err, std::abs(x[i] - exact[i]));
      ref = std::max(ref, std::abs(exact[i]));
    }
    // Error <= cond(A) * residual; cond of this matrix is O(1e3): 1e-6 relative is a safe bound.
    EXPECT_LT(err / ref, 1e-6) << config::to_string(pc);
  }
}

TEST(ConjugateGradient, IncompleteCholeskyNeedsFewerIterationsThanJacobi) {
  Block<2> b(40);
  BlockInputs in(b);
  const Index n = in.n;
  for (Index i = 0; i < n; ++i) in.u[i][1] = -9.81e-3 * (b.x[i][0] > 0.2 ? 1.0 : 0.5);
  config::Numerics num;
  int it[2];
  for (int k = 0; k < 2; ++k) {
    num.preconditioner =
        k ? config::Preconditioner::IncompleteCholesky : config::Preconditioner::Jacobi;
    pressure::PressureSolver<2> ppe;
    std::vector<Real> p(static_cast<size_t>(n), 0.0);
    const auto rep =
        ppe.solve({b.support(), in.kind, in.u, in.rho, in.nd, in.nd, in.dir, num, 1e-3}, p);
    ASSERT_TRUE(rep.solve.converged);
    it[k] = rep.solve.iterations;
  }
  EXPECT_LT(it[1] * 2, it[0]) << "Jacobi " << it[0] << ", IC(0) " << it[1];
}

// MIC(0) in reverse Cuthill-McKee order against IC(0), on the PPE matrix of a 40 x 40 block
// (outer layer Dirichlet), stored in lattice order and with its rows shuffled (the particles of
// a flow lose their lattice order). IC(0) on this Poisson-like matrix needs O(1/h) iterations
// and MIC(0) O(1/sqrt(h)) (Gustafsson 1978). Measured: 31 against 22 in lattice order (0.71),
// 45 against 22 shuffled. The bound 0.8 leaves room above the measured 0.71 and still asks for
// a clear gain over IC(0) in either order. Shuffled, IC(0) gets worse while MIC(0), which
// orders the rows itself, must do as well as in lattice order (within 2 iterations: RCM starts
// from another corner). Both must reach the tolerance and the same solution.
TEST(ConjugateGradient, ModifiedIncompleteCholeskyNeedsFewerIterationsInAnyRowOrder) {
  Block<2> b(40);
  BlockInputs in(b);
  const Index n = in.n;
  config::Numerics num;
  pressure::PressureSolver<2> ppe;
  std::vector<Real> p(static_cast<size_t>(n), 0.0);
  ppe.solve({b.support(), in.kind, in.u, in.rho, in.nd, in.nd, in.dir, num, 1e-3}, p);
  const auto& a = ppe.matrix();
  std::mt19937 rng(11);
  std::vector<Real> rhs(static_cast<size_t>(a.n));
  std::uniform_real_distribution<Real> r(-1.0, 1.0);
  for (auto& v : rhs) v = r(rng);
  // The shuffled system: row and column k of s are row and column order[k] of a.
  std::vector<Index> order(static_cast<size_t>(a.n)), inv(order.size());
  for (Index k = 0; k < a.n; ++k) order[k] = k;
  std::shuffle(order.begin(), order.end(), rng);
  for (Index k = 0; k < a.n; ++k) inv[order[k]] = k;
  pressure::CsrMatrix s;
  s.n = a.n;
  s.offset.push_back(0);
  std::vector<Real> s_rhs(rhs.size());
  for (Index k = 0; k < a.n; ++k) {
    const Index row = order[k];
    for (Index q = a.offset[row]; q < a.offset[row + 1]; ++q) {
      s.col.push_back(inv[a.col[q]]);
      s.val.push_back(a.val[q]);
    }
    s.offset.push_back(static_cast<Index>(s.col.size()));
    s.diag.push_back(a.diag[row]);
    s_rhs[k] = rhs[row];
  }
  auto iterations = [](const pressure::CsrMatrix& m, const std::vector<Real>& f,
                       config::Preconditioner pc, std::vector<Real>& x) {
    pressure::ConjugateGradient cg;
    x.assign(f.size(), 0.0);
    const auto rep = cg.solve(m, f, x, {1e-10, 1000, pc});
    EXPECT_TRUE(rep.converged) << config::to_string(pc);
    return rep.iterations;
  };
  using config::Preconditioner;
  std::vector<Real> x_ic, x_mic, x_ic_s, x_mic_s;
  const int ic = iterations(a, rhs, Preconditioner::IncompleteCholesky, x_ic);
  const int mic = iterations(a, rhs, Preconditioner::ModifiedIncompleteCholesky, x_mic);
  const int ic_s = iterations(s, s_rhs, Preconditioner::IncompleteCholesky, x_ic_s);
  const int mic_s = iterations(s, s_rhs, Preconditioner::ModifiedIncompleteCholesky, x_mic_s);
  std::cout << "iterations in lattice order: IC(0) " << ic << ", MIC(0) " << mic
            << "; shuffled: IC(0) " << ic_s << ", MIC(0) " << mic_s << "\n";
  EXPECT_LT(mic, 0.8 * ic);
  EXPECT_LE(std::abs(mic_s - mic), 2);
  EXPECT_LT(mic_s, 0.8 * ic_s);
  Real err = 0, ref = 0;
  for (Index k = 0; k < a.n; ++k) {
    err = std::max({err, std::abs(x_mic[k] - x_ic[k]), std::abs(x_mic_s[k] - x_ic[order[k]])});
    ref = std::max(ref, std::abs(x_ic[k]));
  }
  EXPECT_LT(err / ref, 1e-6);  // cond(A) ~ 1e3 times the tolerance 1e-10, as above
}

// resolve(du) after solve(u) is the solve for u + du (the friction stage `projected` solves
// twice a step this way): the same pressure as a fresh solve to within the solver tolerance,
// with the matrix and preconditioner of the first solve, for every preconditioner. The velocity
// field and its increment are not divergence-free, so the second pressure differs from the
// first (by more than 10 % of its largest value): a resolve that ignored du would fail. Two
// columns of wall particles (their rows count the moving neighbours' flux twice) and a nonzero
// P^n (the alpha P^n term, which resolve must keep from the first solve) are part of the system.
TEST(PressureSolver, ResolveWithAVelocityIncrementEqualsAFreshSolve) {
  Block<2> b(30);
  BlockInputs in(b);
  const Index n = in.n;
  for (Index i = 0; i < n; ++i)
    if (b.x[i][0] < 2.5 * b.l0) in.kind[i] = Kind::Wall;
  auto& u = in.u;
  std::vector<Vec<2>> du(static_cast<size_t>(n)), sum(u.size());
  std::mt19937 rng(7);
  std::uniform_real_distribution<Real> r(-1e-3, 1e-3);
  for (Index i = 0; i < n; ++i) {
    u[i] = Vec<2>(r(rng), -9.81e-3 * (b.x[i][0] > 0.15 ? 1.0 : 0.5));
    du[i] = Vec<2>(2e-3 * std::sin(40 * b.x[i][0]), r(rng));  // a divergence of O(0.1 /s)
    sum[i] = u[i] + du[i];
  }
  for (auto pc :
       {config::Preconditioner::Jacobi, config::Preconditioner::IncompleteCholesky,
        config::Preconditioner::ModifiedIncompleteCholesky, config::Preconditioner::Amg}) {
    config::Numerics num;
    num.preconditioner = pc;
    num.ppe_tolerance = 1e-10;
    const Real dt = 1e-3;
    pressure::PressureSolver<2> twice, fresh;
    num.alpha = 1e-8;  // 1/Pa: large enough for the alpha P^n term to matter here
    std::vector<Real> p1(static_cast<size_t>(n)), p2(p1.size());
    for (Index i = 0; i < n; ++i) p1[i] = p2[i] = in.dir[i] ? 0.0 : 500.0 + 2e4 * b.x[i][0];
    const auto first =
        twice.solve({b.support(), in.kind, u, in.rho, in.nd, in.nd, in.dir, num, dt}, p1);
    ASSERT_TRUE(first.solve.converged);
    std::vector<Real> p_first = p1;
    const auto again =
        twice.resolve({b.support(), in.kind, u, in.rho, in.nd, in.nd, in.dir, num, dt}, du, p1);
    ASSERT_TRUE(again.solve.converged);
    ASSERT_TRUE(fresh.solve({b.support(), in.kind, sum, in.rho, in.nd, in.nd, in.dir, num, dt}, p2)
                    .solve.converged);
    Real err = 0, change = 0, ref = 0;
    for (Index i = 0; i < n; ++i) {
      err = std::max(err, std::abs(p1[i] - p2[i]));
      change = std::max(change, std::abs(p1[i] - p_first[i]));
      ref = std::max(ref, std::abs(p2[i]));
    }
    ASSERT_GT(ref, 0.0);
    // Solver tolerance 1e-10 relative to |b| times cond(A) = O(1e3): 1e-6 relative.
    EXPECT_LT(err / ref, 1e-6) << config::to_string(pc);
    EXPECT_GT(change / ref, 0.1) << config::to_string(pc);
  }
}

// assemble() builds a system without solving it: its matrix and right-hand side are solve()'s
// (bit for bit), and resolve() after it, with a preconditioner of no system or of an older one,
// throws instead of solving with it.
TEST(PressureSolver, AssembleBuildsSolvesSystemAndResolveNeedsASolve) {
  Block<2> b(12);
  BlockInputs in(b);
  const Index n = in.n;
  std::vector<Vec<2>> du(static_cast<size_t>(n), Vec<2>(1e-3, 0.0));
  for (Index i = 0; i < n; ++i) in.u[i] = Vec<2>(0.0, -9.81e-3);
  config::Numerics num;
  const Real dt = 1e-3;
  const pressure::PpeInput<2> input{b.support(), in.kind, in.u, in.rho, in.nd,
                                    in.nd,       in.dir,  num,  dt};
  std::vector<Real> p(static_cast<size_t>(n), 0.0);
  pressure::PressureSolver<2> built, solved;
  built.assemble(input, p);
  EXPECT_THROW(built.resolve(input, du, p), std::logic_error);
  ASSERT_TRUE(solved.solve(input, p).solve.converged);
  EXPECT_EQ(built.matrix().col, solved.matrix().col);
  EXPECT_EQ(built.matrix().val, solved.matrix().val);
  EXPECT_EQ(built.rhs(), solved.rhs());
  EXPECT_NO_THROW(solved.resolve(input, du, p));
  solved.assemble(input, p);  // a new system: its preconditioner is not built yet
  EXPECT_THROW(solved.resolve(input, du, p), std::logic_error);
}

// The rows named for a failed pressure solve: the largest |b - A x|, largest first, ties by row,
// a NaN row first, never more than asked for (nor than there are rows).
TEST(ConjugateGradient, LargestResidualRowsRanksRowsByAbsoluteResidual) {
  // A = diag(1, 2, 3, 4, 5) with one off-diagonal pair (rows 0 and 1).
  pressure::CsrMatrix a;
  a.n = 5;
  a.offset = {0, 2, 4, 5, 6, 7};
  a.col = {0, 1, 1, 0, 2, 3, 4};
  a.val = {1.0, 0.5, 2.0, 0.5, 3.0, 4.0, 5.0};
  a.diag = {1.0, 2.0, 3.0, 4.0, 5.0};
  const std::vector<Real> x = {1.0, 1.0, 1.0, 1.0, 1.0};   // A x = 1.5, 2.5, 3, 4, 5
  const std::vector<Real> b = {1.5, 0.5, 3.25, 7.0, 4.0};  // residuals 0, -2, 0.25, 3, -1
  const auto rows = pressure::largest_residual_rows(a, b, x, 3);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].first, 3);
  EXPECT_DOUBLE_EQ(rows[0].second, 3.0);
  EXPECT_EQ(rows[1].first, 1);
  EXPECT_DOUBLE_EQ(rows[1].second, 2.0);
  EXPECT_EQ(rows[2].first, 4);
  EXPECT_DOUBLE_EQ(rows[2].second, 1.0);
  EXPECT_EQ(pressure::largest_residual_rows(a, b, x, 50).size(), 5u);
  EXPECT_TRUE(pressure::largest_residual_rows(a, b, x, 0).empty());

  auto bn = b;
  bn[2] = std::numeric_limits<Real>::quiet_NaN();
  const auto with_nan = pressure::largest_residual_rows(a, bn, x, 2);
  ASSERT_EQ(with_nan.size(), 2u);
  EXPECT_EQ(with_nan[0].first, 2);
  EXPECT_EQ(with_nan[1].first, 3);
}
