#pragma once
// The MPS discrete operators (Koshizuka & Oka 1996; method.md section 4), on a neighbour list
// whose radius is re. r_ij = x_j - x_i, w_ij = w(|r_ij|), d the dimension.
// Each operator works on row i only (gather form): rows are independent, loops parallelise and
// results do not depend on the thread count.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <vector>

#include "talus/core/types.hpp"
#include "talus/kernel/weight.hpp"
#include "talus/neighbors/neighbor_list.hpp"

namespace talus::ops {

template <int D>
struct Support {
  const std::vector<Vec<D>>& x;
  const NeighborList& nl;
  Real re2;                  // re^2, m^2
  Real n0;                   // reference number density
  Real lambda;               // m^2, Laplacian model constant
  Real inv_re2 = 1.0 / re2;  // 1/m^2: the weight multiplies by it (kernel::weight_r2)

  Real w(Index k) const { return kernel::weight_r2(nl.r2[static_cast<size_t>(k)], re2, inv_re2); }
  Vec<D> r(Index i, Index k) const {
    return x[static_cast<size_t>(nl.index[static_cast<size_t>(k)])] - x[static_cast<size_t>(i)];
  }
};

// n_i = sum_{j != i} w_ij   (paper eq. 5)
template <int D, class Use>
Real number_density(const Support<D>& s, Index i, Use&& use) {
  Real n = 0.0;
  for (Index k = s.nl.begin(i); k < s.nl.end(i); ++k)
    if (use(s.nl.index[static_cast<size_t>(k)])) n += s.w(k);
  return n;
}

// <div u>_i = (d/n0) sum_j (u_j - u_i) . r_ij w_ij / r^2, with factor(j) in {0, 1, 2} per pair
// (the wall-row flux treatment of method 10.1 (a) needs 0 and 2).
// One pair's term of that sum, f (u_j - u_i) . r_ij w_ij / r^2, from du = u_j - u_i, r = r_ij,
// w = w_ij and r2 = r^2; for a caller that sums it in a pass of its own (the PPE's assembly),
// then times D / n0. (Always inlined: in the 3D assembly's large loop body the compiler otherwise
// calls it per pair.)
template <int D>
[[gnu::always_inline]] inline Real divergence_term(Real f, const Vec<D>& du, const Vec<D>& r,
                                                   Real w, Real r2) {
  return f * du.dot(r) * w / r2;
}

template <int D, class Factor>
Real divergence(const Support<D>& s, const std::vector<Vec<D>>& u, Index i, Factor&& factor) {
  Real acc = 0.0;
  const Vec<D>& ui = u[static_cast<size_t>(i)];
  for (Index k = s.nl.begin(i); k < s.nl.end(i); ++k) {
    const Index j = s.nl.index[static_cast<size_t>(k)];
    const Real f = factor(j);
    if (f == 0.0) continue;
    acc += divergence_term<D>(f, u[static_cast<size_t>(j)] - ui, s.r(i, k), s.w(k),
                              s.nl.r2[static_cast<size_t>(k)]);
  }
  return acc * D / s.n0;
}

// <lap v>_i = (2d/(lambda n0)) sum_j (v_j - v_i) w_ij
template <int D, class Use>
Vec<D> laplacian(const Support<D>& s, const std::vector<Vec<D>>& v, Index i, Use&& use) {
  Vec<D> acc = Vec<D>::Zero();
  const Vec<D>& vi = v[static_cast<size_t>(i)];
  for (Index k = s.nl.begin(i); k < s.nl.end(i); ++k) {
    const Index j = s.nl.index[static_cast<size_t>(k)];
    if (use(j)) acc += (v[static_cast<size_t>(j)] - vi) * s.w(k);
  }
  return acc * (2.0 * D / (s.lambda * s.n0));
}

// Scalar Laplacian, same formula.
template <int D, class Use>
Real laplacian(const Support<D>& s, const std::vector<Real>& phi, Index i, Use&& use) {
  Real acc = 0.0;
  const Real pi = phi[static_cast<size_t>(i)];
  for (Index k = s.nl.begin(i); k < s.nl.end(i); ++k) {
    const Index j = s.nl.index[static_cast<size_t>(k)];
    if (use(j)) acc += (phi[static_cast<size_t>(j)] - pi) * s.w(k);
  }
  return acc * (2.0 * D / (s.lambda * s.n0));
}

// Gradient with a reference value phi_ref instead of phi_i:
//   standard:  <grad phi>_i = (d/n0) sum_j (phi_j - phi_ref) r_ij w_ij / r^2
//   corrected: <grad phi>_i = C_i^{-1} (1/n0) sum_j (phi_j - phi_ref) r_ij w_ij / r^2,
//              C_i = (1/n0) sum_j r_ij r_ij^T w_ij / r^2   (the corrective matrix; on a full
//              lattice C_i = I/d, so both forms agree there; it makes the gradient exact for
//              linear fields on any support, including truncated support at the free surface).
// With phi_ref = min(phi_i, phi_j) this is the minimum-pressure form, every pair repulsive.
//
// An anisotropic neighbourhood (particles strung out in rows or columns, as a stretching flow
// leaves them) makes C_i nearly singular in one direction, and its inverse multiplies the
// gradient along that direction by 1/eig_min. `floor` > 0 bounds that: eigenvalues of C_i below
// floor/d (floor a fraction of the full-lattice value 1/d) are raised to floor/d before the
// inverse, so |corrected gradient| <= |standard gradient| / floor. Where every eigenvalue is
// above floor/d this is the plain inverse, bit for bit (exact for linear fields); C_i of rank < d
// (few neighbours, or neighbours in a line) gets the floored inverse too. floor = 0 is the old
// rule: C_i inverted where det(C_i) > 0.05 (1/d)^d, the standard form elsewhere
// (docs/method-choices.md, "The corrective matrix's floor").
// Returns C^{-1} g / n0 (or the standard d g / n0) for the raw sums c = n0 C and g.
template <int D>
Vec<D> corrective_solve(Mat<D> c, const Vec<D>& g, Real n0, Real floor) {
  c /= n0;
  if (floor <= 0.0) {
    Real full = 1.0;
    for (int d = 0; d < D; ++d) full /= D;
    if (c.determinant() > 0.05 * full) return c.inverse() * (g / n0);
    return g * (static_cast<Real>(D) / n0);
  }
  const Real e = floor / D;
  // C - e I positive definite (leading minors, Sylvester) <=> every eigenvalue above e.
  const Mat<D> m = c - e * Mat<D>::Identity();
  bool above = m(0, 0) > 0.0 && m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) > 0.0;
  if constexpr (D == 3) above = above && m.determinant() > 0.0;
  if (above) return c.inverse() * (g / n0);
  Eigen::SelfAdjointEigenSolver<Mat<D>> es;
  es.computeDirect(c);
  Vec<D> inv = es.eigenvalues();
  for (int d = 0; d < D; ++d) inv[d] = 1.0 / std::max(inv[d], e);
  const Mat<D>& v = es.eigenvectors();
  return v * (inv.asDiagonal() * (v.transpose() * (g / n0)));
}

template <int D, class Use>
Vec<D> gradient(const Support<D>& s, const std::vector<Real>& phi, Real phi_ref, Index i,
                bool corrected, Use&& use, Real floor = 0.0) {
  Vec<D> g = Vec<D>::Zero();
  Mat<D> c = Mat<D>::Zero();
  for (Index k = s.nl.begin(i); k < s.nl.end(i); ++k) {
    const Index j = s.nl.index[static_cast<size_t>(k)];
    if (!use(j)) continue;
    const Vec<D> r = s.r(i, k);
    const Real ww = s.w(k) / s.nl.r2[static_cast<size_t>(k)];
    g += (phi[static_cast<size_t>(j)] - phi_ref) * ww * r;
    if (corrected) {
      // c += ww r r^T, entry by entry with Eigen's rounding of that expression, (ww r_a) r_b
      // (it scales the left factor first), without its temporary matrix.
      const Vec<D> sr = ww * r;
      for (int b = 0; b < D; ++b)
        for (int a = 0; a < D; ++a) c(a, b) += sr[a] * r[b];
    }
  }
  if (corrected) return corrective_solve<D>(c, g, s.n0, floor);
  return g * (static_cast<Real>(D) / s.n0);
}

}  // namespace talus::ops
