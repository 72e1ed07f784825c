// Smoothed-aggregation multigrid preconditioner: convergence, iteration counts that stay bounded
// as the problem grows (where IC(0) grows like sqrt(N)), symmetry, agreement with IC(0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "../lattice.hpp"
#include "../threads.hpp"
#include "talus/core/parallel.hpp"
#include "talus/pressure/ppe.hpp"

using namespace talus;
using config::Preconditioner;
using pressure::CsrMatrix;

namespace {
// 5-point Laplacian on an m x m grid with Dirichlet boundary (unknowns interior only), h = 1.
CsrMatrix poisson2d(Index m) {
  CsrMatrix a;
  a.n = m * m;
  a.offset.push_back(0);
  for (Index y = 0; y < m; ++y)
    for (Index x = 0; x < m; ++x) {
      const Index i = y * m + x;
      auto add = [&](Index j, Real v) {
        a.col.push_back(j);
        a.val.push_back(v);
      };
      if (y > 0) add(i - m, -1.0);
      if (x > 0) add(i - 1, -1.0);
      add(i, 4.0);
      if (x < m - 1) add(i + 1, -1.0);
      if (y < m - 1) add(i + m, -1.0);
      a.offset.push_back(static_cast<Index>(a.col.size()));
      a.diag.push_back(4.0);
    }
  return a;
}

std::vector<Real> random_vector(Index n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  std::vector<Real> v(static_cast<size_t>(n));
  for (auto& x : v) x = u(gen);
  return v;
}

Real dot(const std::vector<Real>& a, const std::vector<Real>& b) {
  Real s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// The cycle of amg on two random vectors of n entries: (M^-1 u, v) = (u, M^-1 v) to 1e-12
// relative (round-off accumulated over a few thousand entries) and (u, M^-1 u), (v, M^-1 v) > 0.
void expect_symmetric_positive(pressure::Amg& amg, Index n) {
  const auto u = random_vector(n, 1), v = random_vector(n, 2);
  std::vector<Real> mu, mv;
  amg.apply(u, mu);
  amg.apply(v, mv);
  EXPECT_NEAR(dot(mu, v), dot(u, mv), 1e-12 * std::sqrt(dot(mu, mu) * dot(v, v)));
  EXPECT_GT(dot(u, mu), 0.0);
  EXPECT_GT(dot(v, mv), 0.0);
}

pressure::SolveReport solve(const CsrMatrix& a, const std::vector<Real>& b, Preconditioner p,
                            std::vector<Real>& x, Real tol = 1e-8) {
  pressure::ConjugateGradient cg;
  x.assign(b.size(), 0.0);
  return cg.solve(a, b, x, {tol, 5000, p});
}

// The PPE of an m x m particle block (fluid, l0 = 1 cm) solved by `ppe`: Dirichlet on the whole
// outer layer or on the top row only; the number density n0 (1 + bump sin(0.1 i)) gives the
// density source (bump = 0: none, so b = 0).
// jitter > 0 moves each particle by up to jitter l0 in each direction (seeded).
pressure::PpeReport solve_block(pressure::PressureSolver<2>& ppe, int m,
                                const config::Numerics& num, bool top_only, Real bump,
                                Real jitter = 0.0, unsigned seed = 1) {
  const Real l0 = 0.01, re = 0.021;
  auto x = test::lattice<2>(m, l0);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> shift(-jitter * l0, jitter * l0);
  if (jitter > 0)
    for (auto& q : x) q += Vec<2>(shift(gen), shift(gen));
  NeighborSearch<2> search;
  NeighborList nl;
  search.build(x, re, nl);
  const auto ref = kernel::lattice_reference<2>(l0, re);
  const Index n = static_cast<Index>(x.size());
  std::vector<config::Kind> kind(static_cast<size_t>(n), config::Kind::Fluid);
  std::vector<Real> rho(static_cast<size_t>(n), 1000.0), nd(static_cast<size_t>(n));
  std::vector<Vec<2>> u(static_cast<size_t>(n), Vec<2>::Zero());
  std::vector<std::uint8_t> dir(static_cast<size_t>(n), 0);
  for (Index i = 0; i < n; ++i) {
    const int cx = i % m, cy = i / m;
    dir[i] = top_only ? cy == m - 1 : (cx == 0 || cy == 0 || cx == m - 1 || cy == m - 1);
    nd[i] = ref.n0 * (1.0 + bump * std::sin(0.1 * i));
  }
  std::vector<Real> p(static_cast<size_t>(n), 0.0);
  const ops::Support<2> s{x, nl, re * re, ref.n0, ref.lambda};
  return ppe.solve({s, kind, u, rho, nd, nd, dir, num, 1e-3}, p);
}

// The PPE matrix of an m x m particle block with its outer layer Dirichlet, as in the solver.
CsrMatrix ppe_block(int m, Preconditioner layout = Preconditioner::Jacobi) {
  config::Numerics num;
  num.preconditioner = layout;  // sets the row layout (diagonal first, or in place for AMG)
  num.ppe_max_iterations = 1;   // only the assembled matrix is wanted
  pressure::PressureSolver<2> ppe;
  solve_block(ppe, m, num, false, 0.0);
  return ppe.matrix();
}
}  // namespace

TEST(Amg, ConvergesOnPoissonAndIterationsStayBoundedWhileIc0Grows) {
  // N = 32^2 -> 128^2 (16 x). A multigrid V-cycle reduces the error by a factor independent of
  // the grid, so its iteration count may grow only mildly (aggregation is not perfectly
  // uniform): < 1.5 x. IC(0)-preconditioned CG needs O(sqrt(cond)) = O(m) iterations, about
  // 4 x here; asserting that it exceeds 1.5 x shows the bound separates the two.
  int it_amg[2], it_ic[2];
  const Index sizes[2] = {32, 128};
  for (int k = 0; k < 2; ++k) {
    const CsrMatrix a = poisson2d(sizes[k]);
    const auto b = random_vector(a.n, 7);
    std::vector<Real> x;
    const auto rep = solve(a, b, Preconditioner::Amg, x);
    ASSERT_TRUE(rep.converged) << "m = " << sizes[k];
    // The reported residual is the true one.
    std::vector<Real> ax;
    a.multiply(x, ax);
    Real r2 = 0;
    for (Index i = 0; i < a.n; ++i) r2 += (b[i] - ax[i]) * (b[i] - ax[i]);
    EXPECT_LE(std::sqrt(r2 / dot(b, b)), 1e-8 * (1 + 1e-6));
    it_amg[k] = rep.iterations;
    const auto ic = solve(a, b, Preconditioner::IncompleteCholesky, x);
    ASSERT_TRUE(ic.converged);
    it_ic[k] = ic.iterations;
  }
  EXPECT_LT(it_amg[1], 1.5 * it_amg[0]) << "AMG " << it_amg[0] << " -> " << it_amg[1];
  EXPECT_GT(it_ic[1], 1.5 * it_ic[0]) << "IC(0) " << it_ic[0] << " -> " << it_ic[1];
  // And multigrid needs fewer iterations than IC(0) at the larger size.
  EXPECT_LT(it_amg[1], it_ic[1]);
}

TEST(Amg, PpeMatrixIterationsStayBounded) {
  // The same property on the MPS pressure matrix (neighbours up to 2.1 l0, Dirichlet outer
  // layer): particle blocks of 40^2 and 160^2 (16 x N).
  int it[2];
  const int sizes[2] = {40, 160};
  for (int k = 0; k < 2; ++k) {
    const CsrMatrix a = ppe_block(sizes[k]);
    const auto b = random_vector(a.n, 11);
    std::vector<Real> x;
    const auto rep = solve(a, b, Preconditioner::Amg, x);
    ASSERT_TRUE(rep.converged);
    it[k] = rep.iterations;
  }
  EXPECT_LT(it[1], 1.5 * it[0]) << "AMG " << it[0] << " -> " << it[1];
}

TEST(Amg, SolutionEqualsIncompleteCholeskySolution) {
  // Both solve to |r|/|b| <= 1e-10; the error of each is at most cond(A) |r|/|b| relative, and
  // cond of the 64^2 Laplacian is about (2 * 65 / pi)^2 = 1.7e3, so they agree to ~4e-7; 1e-6.
  const CsrMatrix a = poisson2d(64);
  const auto b = random_vector(a.n, 3);
  std::vector<Real> xa, xi;
  ASSERT_TRUE(solve(a, b, Preconditioner::Amg, xa, 1e-10).converged);
  ASSERT_TRUE(solve(a, b, Preconditioner::IncompleteCholesky, xi, 1e-10).converged);
  Real d2 = 0;
  for (size_t i = 0; i < xa.size(); ++i) d2 += (xa[i] - xi[i]) * (xa[i] - xi[i]);
  EXPECT_LT(std::sqrt(d2 / dot(xi, xi)), 1e-6);
}

TEST(Amg, PreconditionerIsSymmetricPositiveDefinite) {
  // CG needs M^-1 symmetric: (M^-1 u, v) = (u, M^-1 v) up to round-off (relative 1e-12 allows
  // for the accumulation over a few thousand entries), and (u, M^-1 u) > 0. On the MPS matrix,
  // whose hierarchy has several levels.
  const CsrMatrix a = ppe_block(60);
  pressure::Amg amg;
  amg.setup(a);
  EXPECT_GE(amg.stats().levels, 3);
  const auto u = random_vector(a.n, 1), v = random_vector(a.n, 2);
  std::vector<Real> mu, mv;
  amg.apply(u, mu);
  amg.apply(v, mv);
  const Real uv = dot(mu, v), vu = dot(u, mv);
  EXPECT_NEAR(uv, vu, 1e-12 * std::sqrt(dot(mu, mu) * dot(v, v)));
  EXPECT_GT(dot(u, mu), 0.0);
  EXPECT_GT(dot(v, mv), 0.0);
}

TEST(Amg, PpeLaysOutItsRowsForTheSweepsAndAmgReadsThemInPlace) {
  // With AMG the PPE writes each row as lower | diagonal | upper, so the fine sweeps need no
  // reordered copy of the matrix. The entries must be those of the usual layout (the same value
  // bit for bit per row and column), and AMG must work on it as well as on the copy: both
  // layouts solve to 1e-10 (their solutions then agree to cond |r|/|b|, about 1e-7 here: 1e-6,
  // as above) in iteration counts within 10 % of each other (the aggregation may break ties
  // between equal entries in another order), and the cycle stays symmetric.
  const CsrMatrix usual = ppe_block(60), inplace = ppe_block(60, Preconditioner::Amg);
  ASSERT_EQ(usual.n, inplace.n);
  ASSERT_EQ(usual.offset, inplace.offset);
  for (Index i = 0; i < usual.n; ++i) {
    std::vector<std::pair<Index, Real>> ru, ri;
    for (Index k = usual.offset[i]; k < usual.offset[i + 1]; ++k)
      ru.emplace_back(usual.col[k], usual.val[k]);
    Index seen_diag = 0;
    for (Index k = inplace.offset[i]; k < inplace.offset[i + 1]; ++k) {
      const Index c = inplace.col[k];
      if (c == i) ++seen_diag;
      ASSERT_TRUE(seen_diag ? c >= i : c < i) << "row " << i << " not lower | diag | upper";
      ri.emplace_back(c, inplace.val[k]);
    }
    ASSERT_EQ(seen_diag, 1) << i;
    std::sort(ru.begin(), ru.end());
    std::sort(ri.begin(), ri.end());
    ASSERT_EQ(ru, ri) << "row " << i;
    ASSERT_EQ(usual.diag[i], inplace.diag[i]);
  }
  const auto b = random_vector(usual.n, 7);
  std::vector<Real> xu, xi;
  const auto ru = solve(usual, b, Preconditioner::Amg, xu, 1e-10);
  const auto ri = solve(inplace, b, Preconditioner::Amg, xi, 1e-10);
  ASSERT_TRUE(ru.converged);
  ASSERT_TRUE(ri.converged);
  EXPECT_LE(std::abs(ri.iterations - ru.iterations), std::max(1, ru.iterations / 10))
      << ri.iterations << " in place against " << ru.iterations;
  Real d2 = 0;
  for (size_t i = 0; i < xu.size(); ++i) d2 += (xu[i] - xi[i]) * (xu[i] - xi[i]);
  EXPECT_LT(std::sqrt(d2 / dot(xu, xu)), 1e-6);
  pressure::Amg amg;
  amg.setup(inplace);
  expect_symmetric_positive(amg, inplace.n);
}

TEST(Amg, TwoThreadsBuildTheSameHierarchyAndKeepTheCycleSymmetric) {
  // Above par::kParallelMin rows the Galerkin products run in row blocks (each row summed as on
  // one thread), and on levels of at least 4 kParallelMin nonzeros the sweeps are hybrid
  // Gauss-Seidel (Jacobi between the threads' blocks) and the restriction sums per thread. On
  // 2 threads: the same hierarchy (applied on one thread, it gives the one-thread cycle bit for
  // bit), a cycle that differs from the one-thread cycle (else the hybrid path did not run) but
  // stays symmetric positive definite (1e-12 relative, as above), and CG within two iterations of
  // one thread (Jacobi coupling only across one block boundary of a 130 x 130 block).
  const CsrMatrix a = ppe_block(130, Preconditioner::Amg);
  ASSERT_GE(a.n, par::kParallelMin);
  const int before = par::max_threads();
  par::set_threads(2);
  if (par::max_threads() < 2) {
    par::set_threads(before);
    GTEST_SKIP() << "no second thread (built without OpenMP, or a thread limit)";
  }
  const auto u = random_vector(a.n, 1), v = random_vector(a.n, 2);
  const auto b = random_vector(a.n, 3);
  pressure::Amg two;
  two.setup(a);
  std::vector<Real> mu2, mv2, x2;
  two.apply(u, mu2);
  two.apply(v, mv2);
  const auto rep2 = solve(a, b, Preconditioner::Amg, x2);
  par::set_threads(1);
  pressure::Amg one;
  one.setup(a);
  std::vector<Real> mu1, mu21, x1;
  one.apply(u, mu1);
  two.apply(u, mu21);  // the two-thread hierarchy applied on one thread
  const auto rep1 = solve(a, b, Preconditioner::Amg, x1);
  par::set_threads(before);

  EXPECT_EQ(two.stats().levels, one.stats().levels);
  EXPECT_GE(one.stats().levels, 3);
  EXPECT_EQ(two.stats().coarsest, one.stats().coarsest);
  EXPECT_EQ(two.stats().operator_complexity, one.stats().operator_complexity);
  ASSERT_EQ(mu21.size(), mu1.size());
  for (size_t i = 0; i < mu1.size(); ++i)
    ASSERT_EQ(mu21[i], mu1[i]) << "the hierarchies differ (row " << i << ")";
  Real d2 = 0;
  for (size_t i = 0; i < mu1.size(); ++i) d2 += (mu1[i] - mu2[i]) * (mu1[i] - mu2[i]);
  EXPECT_GT(d2, 0.0) << "two threads gave the one-thread cycle: the hybrid sweeps did not run";
  EXPECT_NEAR(dot(mu2, v), dot(u, mv2), 1e-12 * std::sqrt(dot(mu2, mu2) * dot(v, v)));
  EXPECT_GT(dot(u, mu2), 0.0);
  ASSERT_TRUE(rep1.converged);
  ASSERT_TRUE(rep2.converged);
  EXPECT_LE(std::abs(rep2.iterations - rep1.iterations), 2)
      << rep2.iterations << " on two threads against " << rep1.iterations;
}

TEST(Amg, ACycleSplitAroundTheCallersLoopIsApplyBitForBit) {
  // The conjugate gradients run a cycle's first sweep, and its part of the restriction when that
  // runs on threads, in their own loop over the rows (split_cycle, begin_cycle in each block,
  // end_cycle after it). z and the returned r.z must be apply()'s bit for bit, and r.z
  // par::sum's, on one thread and on two: blocks other than the sweep's, a restriction summed in
  // another order, or the dot summed otherwise would show in the last bits. (A 130 x 130 block:
  // the fine level and its prolongation are above the thresholds of the threaded sweep and
  // restriction.)
  const CsrMatrix a = ppe_block(130, Preconditioner::Amg);
  const auto r = random_vector(a.n, 5);
  for (const int nt : {1, 2}) {
    const test::Threads threads(nt);
    pressure::Amg amg;
    amg.setup(a);
    std::vector<Real> z1, z2(static_cast<size_t>(a.n), -1.0);
    const Real d1 = amg.apply(r, z1);
    const int team = par::team_for(a.n);
    ASSERT_TRUE(amg.split_cycle(team)) << nt << " threads";
    par::blocks(a.n, [&](const par::Block& blk) { amg.begin_cycle(blk, r, z2); });
    const Real d2 = amg.end_cycle(r, z2);
    EXPECT_EQ(d2, d1) << nt << " threads";
    EXPECT_EQ(d1, par::sum(a.n, [&](Index i) { return r[i] * z1[i]; })) << nt << " threads";
    ASSERT_EQ(z2.size(), z1.size());
    for (size_t i = 0; i < z1.size(); ++i) ASSERT_EQ(z2[i], z1[i]) << nt << " threads, row " << i;
    EXPECT_FALSE(amg.split_cycle(team + 1)) << "blocks other than the sweep's were accepted";
  }
}

// Preconditioned conjugate gradients written as separate passes (each sum a par::sum, each update
// a par::for_each), for the test below.
struct Reference {
  std::vector<Real> x;
  int iterations = 0;
  Real residual = 0.0;
};
Reference reference_cg(const CsrMatrix& a, const std::vector<Real>& b, std::vector<Real> x,
                       pressure::Amg* amg, Real tol) {
  const Index n = a.n;
  auto sum = [&](const std::vector<Real>& u, const std::vector<Real>& v) {
    return par::sum(n, [&](Index i) { return u[i] * v[i]; });
  };
  std::vector<Real> r(static_cast<size_t>(n)), z(r.size()), p(r.size()), q(r.size());
  auto precondition = [&] {
    if (amg) {
      amg->apply(r, z);
    } else {
      par::for_each(n, [&](Index i) { z[i] = r[i] / a.diag[i]; });
    }
  };
  const Real bnorm = std::sqrt(sum(b, b));
  a.multiply(x, q);
  par::for_each(n, [&](Index i) { r[i] = b[i] - q[i]; });
  Real rnorm = std::sqrt(sum(r, r));
  Reference out;
  precondition();
  p = z;
  Real rz = sum(r, z);
  for (int it = 1; it <= 5000; ++it) {
    a.multiply(p, q);
    const Real alpha = rz / sum(p, q);
    par::for_each(n, [&](Index i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    });
    rnorm = std::sqrt(sum(r, r));
    out.iterations = it;
    if (rnorm <= tol * bnorm) break;
    precondition();
    const Real rz_new = sum(r, z);
    const Real beta = rz_new / rz;
    rz = rz_new;
    par::for_each(n, [&](Index i) { p[i] = z[i] + beta * p[i]; });
  }
  out.x = x;
  out.residual = rnorm / bnorm;
  return out;
}

TEST(ConjugateGradient, FusedLoopsIterateAsSeparatePassesBitForBit) {
  // The solver fuses its passes (p's update, A p and p.q, then x, r and r.r in one loop; the
  // multigrid's first sweep in that loop too; r.z from the preconditioner's last pass) to cut the
  // loops a step starts on threads. Each sum keeps par::sum's blocks and order, so the iterates
  // must be those of separate passes bit for bit, on one thread and on two, with Jacobi and with
  // multigrid (the ppe block's 130 x 130 fine level runs the threaded sweeps and restriction).
  const CsrMatrix a = ppe_block(130, Preconditioner::Amg);
  const auto b = random_vector(a.n, 7);
  const auto x0 = random_vector(a.n, 8);  // a warm start, as the PPE's
  for (const int nt : {1, 2})
    for (const auto pc : {Preconditioner::Jacobi, Preconditioner::Amg}) {
      const test::Threads threads(nt);
      pressure::Amg amg;
      if (pc == Preconditioner::Amg) amg.setup(a);
      const Reference want =
          reference_cg(a, b, x0, pc == Preconditioner::Amg ? &amg : nullptr, 1e-6);
      pressure::ConjugateGradient cg;
      std::vector<Real> x = x0;
      const auto got = cg.solve(a, b, x, {1e-6, 5000, pc});
      ASSERT_TRUE(got.converged);
      EXPECT_EQ(got.iterations, want.iterations) << nt << " threads";
      EXPECT_EQ(got.residual, want.residual) << nt << " threads";
      for (size_t i = 0; i < x.size(); ++i)
        ASSERT_EQ(x[i], want.x[i]) << nt << " threads, " << static_cast<int>(pc) << ", row " << i;
    }
}

TEST(Amg, GalerkinProductEqualsTheDenseTripleProductOnAnyThreadCount) {
  // The coarse operator P^T A P is formed one coarse row at a time, without storing A P. Against
  // the dense product, for a random sparse symmetric A (2 000 rows, up to 17 entries a row) and a
  // random sparse P (150 columns, 1 to 6 entries a row): every entry to 1e-12 of the largest
  // (each is a sum of a few hundred rounded products of order-one values, so the error is a few
  // 1e-14), no column twice in a row, c.diag the diagonal of c. Two threads (above the parallel
  // threshold the rows are built in blocks) give c bit for bit.
  const Index n = 2000, nc = 150;
  std::mt19937 gen(7);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  std::uniform_int_distribution<Index> any_row(0, n - 1), any_col(0, nc - 1);
  std::vector<std::map<Index, Real>> arow(static_cast<size_t>(n)), prow(static_cast<size_t>(n));
  for (Index i = 0; i < n; ++i) {
    arow[i][i] += 10.0;
    for (int k = 0; k < 8; ++k) {
      const Index j = any_row(gen);
      const Real v = u(gen);
      arow[i][j] += v;
      if (j != i) arow[j][i] += v;
    }
    const int m = 1 + static_cast<int>(gen() % 6);
    for (int k = 0; k < m; ++k) prow[i][any_col(gen)] = u(gen);
  }
  auto csr = [](const std::vector<std::map<Index, Real>>& rows) {
    CsrMatrix c;
    c.n = static_cast<Index>(rows.size());
    c.offset.push_back(0);
    for (Index i = 0; i < c.n; ++i) {
      for (const auto& [j, v] : rows[i]) {
        c.col.push_back(j);
        c.val.push_back(v);
      }
      c.offset.push_back(static_cast<Index>(c.col.size()));
    }
    return c;
  };
  const CsrMatrix a = csr(arow), p = csr(prow);
  CsrMatrix r;
  pressure::transpose(p, nc, r);
  // Dense reference: A P (n x nc), then P^T (A P).
  std::vector<Real> ap(static_cast<size_t>(n * nc), 0.0), ref(static_cast<size_t>(nc * nc), 0.0);
  for (Index i = 0; i < n; ++i)
    for (const auto& [j, av] : arow[i])
      for (const auto& [c, pv] : prow[j]) ap[i * nc + c] += av * pv;
  for (Index i = 0; i < n; ++i)
    for (const auto& [c, pv] : prow[i])
      for (Index d = 0; d < nc; ++d) ref[c * nc + d] += pv * ap[i * nc + d];
  Real scale = 0;
  for (const Real v : ref) scale = std::max(scale, std::abs(v));

  const int before = par::max_threads();
  par::set_threads(1);
  pressure::MultiplyScratch ws;
  CsrMatrix c1;
  pressure::galerkin(r, a, p, nc, ws, c1);
  ASSERT_EQ(c1.n, nc);
  std::vector<Real> got(static_cast<size_t>(nc * nc), 0.0);
  std::vector<char> seen(static_cast<size_t>(nc * nc), 0);
  for (Index i = 0; i < nc; ++i)
    for (Index k = c1.offset[i]; k < c1.offset[i + 1]; ++k) {
      const auto at = static_cast<size_t>(i * nc + c1.col[k]);
      ASSERT_FALSE(seen[at]) << "column " << c1.col[k] << " twice in row " << i;
      seen[at] = 1;
      got[at] = c1.val[k];
    }
  for (Index i = 0; i < nc; ++i) {
    EXPECT_EQ(c1.diag[i], got[static_cast<size_t>(i * nc + i)]) << "row " << i;
    for (Index d = 0; d < nc; ++d) {
      const auto at = static_cast<size_t>(i * nc + d);
      ASSERT_NEAR(got[at], ref[at], 1e-12 * scale) << "entry (" << i << ", " << d << ")";
    }
  }

  par::set_threads(2);
  if (par::max_threads() < 2) {
    par::set_threads(before);
    GTEST_SKIP() << "no second thread for sure: the two-thread product is not checked";
  }
  CsrMatrix c2;
  pressure::galerkin(r, a, p, nc, ws, c2);
  par::set_threads(before);
  EXPECT_EQ(c2.offset, c1.offset);
  EXPECT_EQ(c2.col, c1.col);
  EXPECT_EQ(c2.val, c1.val);
  EXPECT_EQ(c2.diag, c1.diag);
}

TEST(Amg, SetupOnANewMatrixForgetsTheOldOne) {
  // The hierarchy's storage is reused from step to step: set up on a large matrix, then on a
  // small one, the result must equal, bit for bit, a fresh setup on the small one.
  const CsrMatrix big = ppe_block(50), small = ppe_block(30);
  pressure::Amg reused, fresh;
  reused.setup(big);
  reused.setup(small);
  fresh.setup(small);
  const auto r = random_vector(small.n, 5);
  std::vector<Real> z1, z2;
  reused.apply(r, z1);
  fresh.apply(r, z2);
  ASSERT_EQ(z1.size(), z2.size());
  for (size_t i = 0; i < z1.size(); ++i) ASSERT_EQ(z1[i], z2[i]) << i;
  EXPECT_EQ(reused.stats().levels, fresh.stats().levels);
}

// Row r of `to` in the rows of `from` (by particle), -1 where the particle is no row of `from`.
std::vector<Index> row_map(const std::vector<Index>& from, const std::vector<Index>& to) {
  std::map<Index, Index> row_of;
  for (size_t r = 0; r < from.size(); ++r) row_of[from[r]] = static_cast<Index>(r);
  std::vector<Index> map;
  for (const Index i : to) map.push_back(row_of.count(i) ? row_of[i] : -1);
  return map;
}

TEST(Amg, ReuseOnTheSameRowsRepeatsTheCycleBitForBit) {
  // Kept coarse levels with the identity map on the matrix they were built from: the cycle is
  // the one of the setup, bit for bit, also when reused twice in a row (the map is applied to
  // the prolongation the last reuse left).
  const CsrMatrix a = ppe_block(60, Preconditioner::Amg);
  pressure::Amg amg;
  amg.setup(a);
  ASSERT_GE(amg.stats().levels, 3);
  const auto r = random_vector(a.n, 3);
  std::vector<Real> z0, z1, z2;
  amg.apply(r, z0);
  std::vector<Index> identity(static_cast<size_t>(a.n));
  for (Index i = 0; i < a.n; ++i) identity[i] = i;
  ASSERT_TRUE(amg.reuse(a, identity));
  amg.apply(r, z1);
  ASSERT_TRUE(amg.reuse(a, identity));
  amg.apply(r, z2);
  for (Index i = 0; i < a.n; ++i) {
    ASSERT_EQ(z0[i], z1[i]) << i;
    ASSERT_EQ(z0[i], z2[i]) << i;
  }
  // Without a hierarchy there is nothing to keep: reuse() builds one.
  pressure::Amg empty;
  EXPECT_FALSE(empty.reuse(a, identity));
  std::vector<Real> z3;
  empty.apply(r, z3);
  for (Index i = 0; i < a.n; ++i) ASSERT_EQ(z0[i], z3[i]) << i;
}

// CG iterations on the next step's matrix with a new hierarchy, with the levels kept from the
// last step's (the correct row map), without coarse levels (all rows unmapped) and with the
// prolongation rows shuffled among the rows (a map applied to the wrong rows). The last step:
// a 60 x 60 block, Dirichlet on the whole outer layer or (top_before) on the top row only; the
// next: every particle moved by up to 0.1 l0 in x and y (about the most a step at Courant 0.2
// allows), Dirichlet as top_after says, and its top row of unknowns taken as new (rows the
// kept prolongation has no row for). Also checks that the kept cycle is symmetric (1e-12
// relative, as for a setup) and positive, so that CG stays valid.
struct KeptIterations {
  int fresh, kept, none, shuffled;
};
KeptIterations kept_iterations(bool top_before, bool top_after) {
  config::Numerics num;
  num.preconditioner = Preconditioner::Amg;
  num.ppe_max_iterations = 1;
  pressure::PressureSolver<2> before, after;
  solve_block(before, 60, num, top_before, 0.0);
  solve_block(after, 60, num, top_after, 0.0, 0.1, 4);
  const CsrMatrix &a1 = before.matrix(), &a2 = after.matrix();
  auto map = row_map(before.unknown_particles(), after.unknown_particles());
  for (Index r = a2.n - 58; r < a2.n; ++r) map[r] = -1;
  pressure::Amg amg;
  amg.setup(a1);
  EXPECT_TRUE(amg.reuse(a2, map));
  expect_symmetric_positive(amg, a2.n);
  const auto b1 = random_vector(a1.n, 8), b2 = random_vector(a2.n, 9);
  auto iterations = [&](const std::vector<Index>* m) {
    pressure::ConjugateGradient cg;
    std::vector<Real> x1(b1.size(), 0.0), x2(b2.size(), 0.0);
    const auto first = cg.solve(a1, b1, x1, {1e-8, 5000, Preconditioner::Amg});
    EXPECT_EQ(first.multigrid, pressure::SolveReport::Multigrid::Built);
    pressure::SolverOptions opt{1e-8, 5000, Preconditioner::Amg};
    opt.amg_reuse = m;
    const auto rep = cg.solve(a2, b2, x2, opt);
    EXPECT_TRUE(rep.converged);
    EXPECT_EQ(rep.multigrid, m ? pressure::SolveReport::Multigrid::Reused
                               : pressure::SolveReport::Multigrid::Built);
    return rep.iterations;
  };
  const std::vector<Index> unmapped(map.size(), -1);
  auto shuffled = map;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(5));
  return {iterations(nullptr), iterations(&map), iterations(&unmapped), iterations(&shuffled)};
}

TEST(Amg, KeptLevelsPreconditionTheNextStepsMatrix) {
  // The same free surface (the row map is the identity but for the new top row): the kept
  // levels do a multigrid's work, within 1.5 x (+ 2) of the iterations of a new hierarchy, and
  // well below the cycle without coarse levels or with shuffled rows. Measured: 11 new, 9 kept,
  // 63 unmapped, 127 shuffled.
  const auto same = kept_iterations(false, false);
  EXPECT_LE(same.kept, 1.5 * same.fresh + 2) << "kept " << same.kept << ", new " << same.fresh;
  EXPECT_GT(same.none, 2 * same.kept) << "unmapped " << same.none << ", kept " << same.kept;
  EXPECT_GT(same.shuffled, 2 * same.kept) << "shuffled " << same.shuffled;
  // The surface grew (the sides and bottom become Dirichlet), so row r takes another row's
  // prolongation row: the right map must beat both controls by 2 x. Measured: 11 new, 24 kept
  // (the coarse operators still see the old boundary: the growth rule's case), 63 unmapped,
  // 164 shuffled.
  const auto grew = kept_iterations(true, false);
  EXPECT_GT(grew.none, 2 * grew.kept) << "unmapped " << grew.none << ", kept " << grew.kept;
  EXPECT_GT(grew.shuffled, 2 * grew.kept) << "shuffled " << grew.shuffled << ", kept " << grew.kept;
}

TEST(Amg, PressureSolverRepeatsAFailedSolveWithANewHierarchy) {
  // Kept levels that do not reach the tolerance within ppe_max_iterations: the solve is repeated
  // from the same start with a new hierarchy, which converges; both solves' iterations are
  // reported, and the true residual of the result meets the tolerance. The second system (the
  // Dirichlet layer on top only, particles moved) costs the kept levels of the first (outer
  // layer Dirichlet) more than 20 iterations, a new hierarchy 11: the cap of 20 lies between
  // (measured: 10 for the first system, 20 + 11 = 31 reported for the second).
  config::Numerics num;
  num.preconditioner = Preconditioner::Amg;
  num.amg_setup_interval = 100;
  num.ppe_max_iterations = 20;
  num.on_ppe_failure = config::OnTrouble::Warn;
  pressure::PressureSolver<2> ppe;
  const auto first = solve_block(ppe, 60, num, false, 0.02);
  ASSERT_TRUE(first.solve.converged);
  const auto second = solve_block(ppe, 60, num, true, 0.02, 0.1, 4);
  EXPECT_TRUE(second.solve.converged);
  EXPECT_EQ(second.solve.multigrid, pressure::SolveReport::Multigrid::Built);
  EXPECT_GT(second.solve.iterations, num.ppe_max_iterations);
  EXPECT_EQ(ppe.multigrid_setups(), 2);
  EXPECT_EQ(ppe.multigrid_reuses(), 0);
  const auto worst = ppe.largest_residuals(1);
  ASSERT_EQ(worst.size(), 1u);
  EXPECT_LE(worst[0].second, 1e-8);  // a row's share is at most the whole relative residual
}

using Mg = pressure::SolveReport::Multigrid;

config::Numerics multigrid_every(int interval) {
  config::Numerics num;
  num.preconditioner = Preconditioner::Amg;
  num.amg_setup_interval = interval;
  return num;
}

TEST(Amg, PressureSolverBuildsANewHierarchyEveryIntervalAndAfterADrop) {
  // numerics.amg_setup_interval = 3 on a sequence of unchanged systems (same particles, the
  // density source changing): a new hierarchy on solves 1, 4, 7, the levels kept on the others;
  // drop_multigrid() makes the next solve build one; interval 1 builds on every solve.
  auto num = multigrid_every(3);
  pressure::PressureSolver<2> ppe;
  std::vector<Mg> seen;
  for (int k = 0; k < 7; ++k) {
    const auto rep = solve_block(ppe, 40, num, true, 0.01 * (k + 1));
    EXPECT_TRUE(rep.solve.converged);
    seen.push_back(rep.solve.multigrid);
  }
  const std::vector<Mg> expect{Mg::Built,  Mg::Reused, Mg::Reused, Mg::Built,
                               Mg::Reused, Mg::Reused, Mg::Built};
  EXPECT_EQ(seen, expect);
  EXPECT_EQ(ppe.multigrid_setups(), 3);
  EXPECT_EQ(ppe.multigrid_reuses(), 4);
  EXPECT_EQ(solve_block(ppe, 40, num, true, 0.08).solve.multigrid, Mg::Reused);
  ppe.drop_multigrid();
  EXPECT_EQ(solve_block(ppe, 40, num, true, 0.09).solve.multigrid, Mg::Built);
  num.amg_setup_interval = 1;
  EXPECT_EQ(solve_block(ppe, 40, num, true, 0.10).solve.multigrid, Mg::Built);
  EXPECT_EQ(solve_block(ppe, 40, num, true, 0.11).solve.multigrid, Mg::Built);
}

TEST(Amg, PressureSolverRebuildsAfterAStepThatTookTooManyIterations) {
  // A step whose kept levels cost more than kReuseGrowth x the iterations of the step that
  // built them (+ 1) has the next step build a new hierarchy, whatever the interval. Here the
  // second system has the Dirichlet layer on top only (side and bottom particles become rows
  // without a prolongation row, and the cycle loses most of its coarse correction there).
  auto num = multigrid_every(100);
  pressure::PressureSolver<2> ppe;
  const auto first = solve_block(ppe, 60, num, false, 0.02);
  ASSERT_EQ(first.solve.multigrid, Mg::Built);
  const auto second = solve_block(ppe, 60, num, true, 0.02, 0.1, 4);
  ASSERT_EQ(second.solve.multigrid, Mg::Reused);
  const bool grew = second.solve.iterations > pressure::kReuseGrowth * first.solve.iterations + 1;
  EXPECT_EQ(solve_block(ppe, 60, num, true, 0.02, 0.1, 4).solve.multigrid,
            grew ? Mg::Built : Mg::Reused)
      << first.solve.iterations << " then " << second.solve.iterations;
  EXPECT_TRUE(grew) << "the test's second system no longer costs the kept levels more: "
                    << first.solve.iterations << " then " << second.solve.iterations;
}

// numerics.preconditioner: auto (the default) uses IC(0) for a 2D system below 2 000 pressure
// rows (non-dummy particles) and AMG from there (5 000 in 3D): by the particle kinds in the PPE, by
// the matrix size in a direct solve. A wrong pick shows as another preconditioner or iteration
// count.
TEST(Amg, AutoPicksIncompleteCholeskyBelowTheThresholdAndAmgAbove) {
  EXPECT_EQ(config::auto_amg_rows(2), 2000);
  EXPECT_EQ(config::auto_amg_rows(3), 5000);
  EXPECT_EQ(config::auto_amg_rows(2, true), 5000);  // with solid particles
  EXPECT_EQ(config::auto_amg_rows(3, true), 5000);
  {  // the paper cases' 2 242 rows: multigrid for fluid, IC(0) with solids
    std::vector<config::Kind> kind(2242, config::Kind::Fluid);
    kind.resize(3138, config::Kind::Dummy);
    EXPECT_EQ(pressure::pick_preconditioner<2>(Preconditioner::Auto, kind), Preconditioner::Amg);
    kind[100] = config::Kind::Solid;
    EXPECT_EQ(pressure::pick_preconditioner<2>(Preconditioner::Auto, kind),
              Preconditioner::IncompleteCholesky);
    EXPECT_EQ(pressure::pick_preconditioner<3>(Preconditioner::Auto, kind),
              Preconditioner::IncompleteCholesky);
    EXPECT_EQ(pressure::pick_preconditioner<2>(Preconditioner::Jacobi, kind),
              Preconditioner::Jacobi);
  }
  // 1 600 and 6 400 particles with the top row Dirichlet; and 2 025 particles with the whole
  // outer layer Dirichlet, 1 849 unknowns: the rows count, not the unknowns, so AMG.
  for (auto [m, top_only] : {std::pair{40, true}, std::pair{80, true}, std::pair{45, false}}) {
    config::Numerics num;
    ASSERT_EQ(num.preconditioner, Preconditioner::Auto);
    pressure::PressureSolver<2> ppe;
    const auto rep = solve_block(ppe, m, num, top_only, 0.01);
    EXPECT_TRUE(rep.solve.converged);
    EXPECT_GT(rep.solve.iterations, 0);
    if (!top_only) {
      EXPECT_LT(rep.unknowns, config::auto_amg_rows(2));
    }
    EXPECT_EQ(rep.preconditioner,
              m == 40 ? Preconditioner::IncompleteCholesky : Preconditioner::Amg)
        << "m = " << m;
  }
  for (Index m : {40, 80}) {  // 1 600 and 6 400 unknowns
    const auto a = poisson2d(m);
    const auto b = random_vector(a.n, 7);
    std::vector<Real> x;
    const auto automatic = solve(a, b, Preconditioner::Auto, x);
    const auto expected =
        solve(a, b, m == 40 ? Preconditioner::IncompleteCholesky : Preconditioner::Amg, x);
    const auto other =
        solve(a, b, m == 40 ? Preconditioner::Amg : Preconditioner::IncompleteCholesky, x);
    EXPECT_EQ(automatic.iterations, expected.iterations) << "m = " << m;
    EXPECT_NE(automatic.iterations, other.iterations) << "m = " << m;
  }
}
