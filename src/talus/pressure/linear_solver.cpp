#include "talus/pressure/linear_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "talus/core/parallel.hpp"

namespace talus::pressure {

void CsrMatrix::multiply(const std::vector<Real>& x, std::vector<Real>& y) const {
  y.resize(static_cast<size_t>(n));
  par::for_each(n, [&](Index i) {
    Real acc = 0.0;
    for (Index k = offset[i]; k < offset[i + 1]; ++k) acc += val[k] * x[col[k]];
    y[i] = acc;
  });
}

namespace {
Real dot(const std::vector<Real>& a, const std::vector<Real>& b) {
  return par::sum(static_cast<Index>(a.size()), [&](Index i) { return a[i] * b[i]; });
}
}  // namespace

void ConjugateGradient::factor_ic0(const CsrMatrix& a) {
  // Lower triangle of A (including diagonal), row by row; columns sorted ascending.
  const Index n = a.n;
  l_offset_.assign(static_cast<size_t>(n) + 1, 0);
  l_col_.clear();
  l_val_.clear();
  for (Index i = 0; i < n; ++i) {
    std::vector<std::pair<Index, Real>> row;
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k)
      if (a.col[k] < i) row.emplace_back(a.col[k], a.val[k]);
    std::sort(row.begin(), row.end());
    for (auto& [c, v] : row) {
      l_col_.push_back(c);
      l_val_.push_back(v);
    }
    l_offset_[i + 1] = static_cast<Index>(l_col_.size());
  }
  l_diag_.assign(static_cast<size_t>(n), 0.0);
  // IC(0): L_ij = (A_ij - sum_{k<j} L_ik L_jk) / L_jj ; L_ii = sqrt(A_ii - sum L_ik^2).
  for (Index i = 0; i < n; ++i) {
    for (Index k = l_offset_[i]; k < l_offset_[i + 1]; ++k) {
      const Index j = l_col_[k];
      Real s = l_val_[k];
      // sparse dot of row i (cols < j) and row j
      Index p = l_offset_[i], q = l_offset_[j];
      while (p < k && q < l_offset_[j + 1]) {
        if (l_col_[p] == l_col_[q]) {
          s -= l_val_[p] * l_val_[q];
          ++p;
          ++q;
        } else if (l_col_[p] < l_col_[q]) {
          ++p;
        } else {
          ++q;
        }
      }
      l_val_[k] = s / l_diag_[j];
    }
    Real d = a.diag[i];
    for (Index k = l_offset_[i]; k < l_offset_[i + 1]; ++k) d -= l_val_[k] * l_val_[k];
    l_diag_[i] = std::sqrt(std::max(d, 1e-3 * a.diag[i]));
  }
}

void ConjugateGradient::apply_preconditioner(const CsrMatrix& a, const std::vector<Real>& r,
                                             std::vector<Real>& z, config::Preconditioner p) {
  const Index n = a.n;
  if (p == config::Preconditioner::Jacobi) {
    par::for_each(n, [&](Index i) { z[i] = r[i] / a.diag[i]; });
    return;
  }
  if (p == config::Preconditioner::Amg) {
    amg_.apply(r, z);
    return;
  }
  // Forward solve L y = r, then backward L^T z = y (serial; the factor is sequential).
  for (Index i = 0; i < n; ++i) {
    Real s = r[i];
    for (Index k = l_offset_[i]; k < l_offset_[i + 1]; ++k) s -= l_val_[k] * z[l_col_[k]];
    z[i] = s / l_diag_[i];
  }
  for (Index i = n - 1; i >= 0; --i) {
    z[i] /= l_diag_[i];
    const Real zi = z[i];
    for (Index k = l_offset_[i]; k < l_offset_[i + 1]; ++k) z[l_col_[k]] -= l_val_[k] * zi;
  }
}

std::vector<std::pair<Index, Real>> largest_residual_rows(const CsrMatrix& a,
                                                          const std::vector<Real>& b,
                                                          const std::vector<Real>& x, int count) {
  std::vector<Real> ax;
  a.multiply(x, ax);
  std::vector<std::pair<Index, Real>> rows(static_cast<size_t>(a.n));
  for (Index i = 0; i < a.n; ++i) rows[static_cast<size_t>(i)] = {i, std::abs(b[i] - ax[i])};
  // NaN compares false with everything: rank it as +inf so a broken row comes first.
  auto key = [](Real r) { return std::isfinite(r) ? r : std::numeric_limits<Real>::infinity(); };
  const auto k = std::min<size_t>(rows.size(), static_cast<size_t>(std::max(count, 0)));
  std::partial_sort(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(k), rows.end(),
                    [&](const auto& l, const auto& r) {
                      return key(l.second) > key(r.second) ||
                             (key(l.second) == key(r.second) && l.first < r.first);
                    });
  rows.resize(k);
  return rows;
}

void ConjugateGradient::prepare(const CsrMatrix& a, config::Preconditioner p) {
  if (p == config::Preconditioner::IncompleteCholesky) factor_ic0(a);
  if (p == config::Preconditioner::Amg) amg_.setup(a);
}

SolveReport ConjugateGradient::solve(const CsrMatrix& a, const std::vector<Real>& b,
                                     std::vector<Real>& x, const SolverOptions& opt) {
  SolveReport rep;
  const Index n = a.n;
  const auto sz = static_cast<size_t>(n);
  x.resize(sz, 0.0);
  r_.resize(sz);
  z_.resize(sz);
  p_.resize(sz);
  q_.resize(sz);
  const Real bnorm = std::sqrt(dot(b, b));
  if (n == 0 || bnorm == 0.0) {
    std::fill(x.begin(), x.end(), 0.0);
    rep.converged = true;
    return rep;
  }
  prepare(a, opt.preconditioner);
  a.multiply(x, q_);
  par::for_each(n, [&](Index i) { r_[i] = b[i] - q_[i]; });
  Real rnorm = std::sqrt(dot(r_, r_));
  if (rnorm <= opt.tolerance * bnorm) {
    rep.residual = rnorm / bnorm;
    rep.converged = true;
    return rep;
  }
  apply_preconditioner(a, r_, z_, opt.preconditioner);
  p_ = z_;
  Real rz = dot(r_, z_);
  for (int it = 1; it <= opt.max_iterations; ++it) {
    a.multiply(p_, q_);
    const Real pq = dot(p_, q_);
    const Real alpha = rz / pq;
    par::for_each(n, [&](Index i) {
      x[i] += alpha * p_[i];
      r_[i] -= alpha * q_[i];
    });
    rnorm = std::sqrt(dot(r_, r_));
    rep.iterations = it;
    if (!std::isfinite(rnorm)) break;
    if (rnorm <= opt.tolerance * bnorm) {
      rep.converged = true;
      break;
    }
    apply_preconditioner(a, r_, z_, opt.preconditioner);
    const Real rz_new = dot(r_, z_);
    const Real beta = rz_new / rz;
    rz = rz_new;
    par::for_each(n, [&](Index i) { p_[i] = z_[i] + beta * p_[i]; });
  }
  rep.residual = rnorm / bnorm;
  return rep;
}

}  // namespace talus::pressure
