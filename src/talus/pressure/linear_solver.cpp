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

// Inserts (key, v) into the run [b, w) of keys (ascending, with their values), which grows to
// [b, w]. The rows of the matrix are short: insertion sort.
void insert_sorted(std::vector<Index>& keys, std::vector<Real>& vals, Index b, Index w, Index key,
                   Real v) {
  for (; w > b && keys[w - 1] > key; --w) {
    keys[w] = keys[w - 1];
    vals[w] = vals[w - 1];
  }
  keys[w] = key;
  vals[w] = v;
}
}  // namespace

void ConjugateGradient::lower_pattern(const CsrMatrix& a) {
  // Lower triangle of A (without the diagonal), row by row, columns sorted ascending (rows are
  // short: insertion sort). Storage is kept between calls.
  const Index n = a.n;
  l_offset_.resize(static_cast<size_t>(n) + 1);
  l_offset_[0] = 0;
  for (Index i = 0; i < n; ++i) {
    Index c = 0;
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k) c += a.col[k] < i;
    l_offset_[i + 1] = l_offset_[i] + c;
  }
  l_col_.resize(static_cast<size_t>(l_offset_[n]));
  l_val_.resize(static_cast<size_t>(l_offset_[n]));
  for (Index i = 0; i < n; ++i) {
    const Index b = l_offset_[i];
    Index w = b;
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k) {
      const Index c = a.col[k];
      if (c >= i) continue;
      insert_sorted(l_col_, l_val_, b, w++, c, a.val[k]);
    }
  }
}

void ConjugateGradient::order_rcm(const CsrMatrix& a) {
  // Reverse Cuthill-McKee: breadth-first from a least-connected row of each connected part,
  // each row's unvisited neighbours queued by ascending degree, the order then reversed. The
  // rows of one level of the search are a front through the particles, whatever order the
  // particles are stored in, which is the order MIC(0) needs (docs/performance.md).
  const Index n = a.n;
  auto degree = [&](Index i) { return a.offset[i + 1] - a.offset[i]; };
  perm_.clear();
  perm_.reserve(static_cast<size_t>(n));
  perm_inv_.assign(static_cast<size_t>(n), -1);  // -1: not yet visited
  // Seeds by ascending degree (a counting sort; ties by index).
  Index max_degree = 0;
  for (Index i = 0; i < n; ++i) max_degree = std::max(max_degree, degree(i));
  rcm_start_.assign(static_cast<size_t>(max_degree) + 2, 0);
  for (Index i = 0; i < n; ++i) ++rcm_start_[degree(i) + 1];
  for (Index d = 0; d <= max_degree; ++d) rcm_start_[d + 1] += rcm_start_[d];
  rcm_seeds_.resize(static_cast<size_t>(n));
  for (Index i = 0; i < n; ++i) rcm_seeds_[rcm_start_[degree(i)]++] = i;
  for (const Index seed : rcm_seeds_) {
    if (perm_inv_[seed] >= 0) continue;
    perm_inv_[seed] = 0;
    size_t head = perm_.size();
    perm_.push_back(seed);
    for (; head < perm_.size(); ++head) {
      const Index i = perm_[head];
      const size_t first = perm_.size();
      for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k) {
        const Index j = a.col[k];
        if (j == i || perm_inv_[j] >= 0) continue;
        perm_inv_[j] = 0;
        perm_.push_back(j);
      }
      // Rows are short: insertion sort by degree (ties by index, for determinism).
      for (size_t q = first + 1; q < perm_.size(); ++q)
        for (size_t w = q;
             w > first && (degree(perm_[w - 1]) > degree(perm_[w]) ||
                           (degree(perm_[w - 1]) == degree(perm_[w]) && perm_[w - 1] > perm_[w]));
             --w)
          std::swap(perm_[w - 1], perm_[w]);
    }
  }
  std::reverse(perm_.begin(), perm_.end());
  for (Index k = 0; k < n; ++k) perm_inv_[perm_[k]] = k;
}

void ConjugateGradient::factor_ic0(const CsrMatrix& a) {
  const Index n = a.n;
  lower_pattern(a);
  l_diag_.assign(static_cast<size_t>(n), 0.0);
  // IC(0): L_ij = (A_ij - sum_{k<j} L_ik L_jk) / L_jj ; L_ii = sqrt(A_ii - sum L_ik^2).
  // The sparse dot of row i (cols < j) with row j runs over row j in ascending column order and
  // finds row i's entry of the same column through pos_ (the position in row i, or -1).
  pos_.assign(static_cast<size_t>(n), -1);
  for (Index i = 0; i < n; ++i) {
    const Index b = l_offset_[i], e = l_offset_[i + 1];
    for (Index k = b; k < e; ++k) pos_[l_col_[k]] = k;
    for (Index k = b; k < e; ++k) {
      const Index j = l_col_[k];
      Real s = l_val_[k];
      for (Index q = l_offset_[j]; q < l_offset_[j + 1]; ++q) {
        const Index pk = pos_[l_col_[q]];
        if (pk >= 0) s -= l_val_[pk] * l_val_[q];
      }
      l_val_[k] = s / l_diag_[j];
    }
    for (Index k = b; k < e; ++k) pos_[l_col_[k]] = -1;
    Real d = a.diag[i];
    for (Index k = b; k < e; ++k) d -= l_val_[k] * l_val_[k];
    l_diag_[i] = std::sqrt(std::max(d, 1e-3 * a.diag[i]));
  }
}

void ConjugateGradient::factor_mic0(const CsrMatrix& a) {
  // Modified incomplete Cholesky (Gustafsson 1978) in the pattern of A, in reverse
  // Cuthill-McKee order, right-looking on the columns of L: column k is scaled by its pivot,
  // then each pair of its rows i > j > k updates A_ij by -L_ik L_jk when (i, j) is in the
  // pattern; an update outside the pattern (fill IC(0) drops) is instead taken, times omega,
  // from both diagonals A_ii and A_jj, so that L L^T keeps A's row sums (omega = 1). On the
  // Poisson-like pressure matrix this moves the preconditioned spectrum's lower end from O(h^2)
  // to O(h) and so cuts the iterations; omega a little below 1 keeps the pivots away from zero
  // (0.95 measured best on paper/fluid2, docs/performance.md).
  constexpr Real omega = 0.95;
  const Index n = a.n;
  order_rcm(a);
  // Column k of L: the entries of A's row perm_[k] whose columns come after k in the order,
  // rows ascending (rows are short: insertion sort). Kept between calls.
  c_offset_.resize(static_cast<size_t>(n) + 1);
  c_offset_[0] = 0;
  c_row_.resize(a.col.size());
  c_val_.resize(a.col.size());
  for (Index k = 0; k < n; ++k) {
    const Index r = perm_[k], b = c_offset_[k];
    Index w = b;
    for (Index q = a.offset[r]; q < a.offset[r + 1]; ++q) {
      const Index i = perm_inv_[a.col[q]];
      if (i <= k) continue;
      insert_sorted(c_row_, c_val_, b, w++, i, a.val[q]);
    }
    c_offset_[k + 1] = w;
  }
  m_diag_.resize(static_cast<size_t>(n));
  for (Index k = 0; k < n; ++k) m_diag_[k] = a.diag[perm_[k]];
  l_inv_diag_.resize(static_cast<size_t>(n));  // (l_diag_ stays IC(0)'s)
  for (Index k = 0; k < n; ++k) {
    l_inv_diag_[k] = 1.0 / std::sqrt(std::max(m_diag_[k], 1e-3 * a.diag[perm_[k]]));
    const Index cb = c_offset_[k], ce = c_offset_[k + 1];
    for (Index e = cb; e < ce; ++e) {
      c_val_[e] *= l_inv_diag_[k];
      m_diag_[c_row_[e]] -= c_val_[e] * c_val_[e];
    }
    for (Index f = cb; f < ce; ++f) {
      // Rows i > j of column k ascend, so column j's entry of row i is found by one merge.
      const Index j = c_row_[f];
      const Real lj = c_val_[f];
      Index t = c_offset_[j];
      const Index te = c_offset_[j + 1];
      for (Index e = f + 1; e < ce; ++e) {
        const Index i = c_row_[e];
        const Real update = c_val_[e] * lj;
        while (t < te && c_row_[t] < i) ++t;
        if (t < te && c_row_[t] == i) {
          c_val_[t] -= update;
        } else {
          m_diag_[i] -= omega * update;
          m_diag_[j] -= omega * update;
        }
      }
    }
  }
}

Real ConjugateGradient::apply_preconditioner(const CsrMatrix& a, const std::vector<Real>& r,
                                             std::vector<Real>& z, config::Preconditioner p) {
  const Index n = a.n;
  if (p == config::Preconditioner::Jacobi) {
    // The scaling and r.z in one pass, summed as par::sum sums (the blocks are its).
    const int team = par::team_for(n);
    sums_.reset(team);
    par::blocks(n, [&](const par::Block& blk) {
      Real acc = 0.0;
      for (Index i = blk.b; i < blk.e; ++i) {
        z[i] = r[i] / a.diag[i];
        acc += r[i] * z[i];
      }
      sums_.at(blk.t) = acc;
    });
    return sums_.total(team);
  }
  if (p == config::Preconditioner::Amg) return amg_.apply(r, z);
  if (p == config::Preconditioner::ModifiedIncompleteCholesky) {
    // Sweeps that multiply by the stored inverse pivot: no division (tens of cycles of latency)
    // on the chain from row to row. (IC(0) below keeps dividing: its results stay the ones its
    // verification tests were measured with.) In the factor's order: y = P r; L y' = y by columns
    // (each pivot then its column's scatter); L^T z' = y' by columns as well (each column's gather,
    // then its pivot); z = P^T z'.
    auto& y = perm_work_;
    y.resize(static_cast<size_t>(n));
    for (Index k = 0; k < n; ++k) y[k] = r[perm_[k]];
    for (Index k = 0; k < n; ++k) {
      const Real yk = y[k] * l_inv_diag_[k];
      y[k] = yk;
      for (Index e = c_offset_[k]; e < c_offset_[k + 1]; ++e) y[c_row_[e]] -= c_val_[e] * yk;
    }
    for (Index k = n - 1; k >= 0; --k) {
      Real s = y[k];
      for (Index e = c_offset_[k]; e < c_offset_[k + 1]; ++e) s -= c_val_[e] * y[c_row_[e]];
      y[k] = s * l_inv_diag_[k];
    }
    for (Index i = 0; i < n; ++i) z[perm_[i]] = y[i];
    return dot(r, z);
  }
  // IC(0): forward solve L y = r, then backward L^T z = y (serial; the factor is sequential).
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
  return dot(r, z);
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
  p = config::resolve_preconditioner(p, a.n, 2);  // auto: by the matrix size, as solve() does
  if (p == config::Preconditioner::IncompleteCholesky) factor_ic0(a);
  if (p == config::Preconditioner::ModifiedIncompleteCholesky) factor_mic0(a);
  if (p == config::Preconditioner::Amg) amg_.setup(a);
  ready_ = true;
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
  // Auto without the particle kinds (a direct caller): by the matrix size, 2D threshold.
  const auto pc = config::resolve_preconditioner(opt.preconditioner, a.n, 2);
  // The incomplete-Cholesky sweeps are serial: the rest of the iteration on the same thread too
  // (paper/solid1 on two threads: the PPE took 1.47 ms a step on one thread, 1.66-1.68 with the
  // vector updates on threads).
  const par::OneThread serial(pc == config::Preconditioner::IncompleteCholesky ||
                              pc == config::Preconditioner::ModifiedIncompleteCholesky);
  // b.b, and r = b - A x with r.r, in one pass; each sum as par::sum sums it (the blocks are its),
  // and so are the sums of the iterations' loop below.
  const int team = par::team_for(n);
  sums_.reset(team);
  par::blocks(n, [&](const par::Block& blk) {
    Real bb = 0.0, rr = 0.0;
    for (Index i = blk.b; i < blk.e; ++i) {
      Real acc = 0.0;
      for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k) acc += a.val[k] * x[a.col[k]];
      q_[i] = acc;
      r_[i] = b[i] - acc;
      bb += b[i] * b[i];
      rr += r_[i] * r_[i];
    }
    sums_.at(blk.t, 0) = bb;
    sums_.at(blk.t, 1) = rr;
  });
  const Real bnorm = std::sqrt(sums_.total(team, 0));
  if (n == 0 || bnorm == 0.0) {
    if (!opt.prepared) ready_ = false;  // (no preconditioner was built for this matrix)
    std::fill(x.begin(), x.end(), 0.0);
    rep.converged = true;
    return rep;
  }
  Real rnorm = std::sqrt(sums_.total(team, 1));
  if (!opt.prepared || !ready_) {
    if (pc == config::Preconditioner::Amg && opt.amg_reuse && !opt.prepared) {
      rep.multigrid = amg_.reuse(a, *opt.amg_reuse) ? SolveReport::Multigrid::Reused
                                                    : SolveReport::Multigrid::Built;
      ready_ = true;
    } else {
      prepare(a, pc);
      if (pc == config::Preconditioner::Amg) rep.multigrid = SolveReport::Multigrid::Built;
    }
  }
  if (rnorm <= opt.tolerance * bnorm) {
    rep.residual = rnorm / bnorm;
    rep.converged = true;
    return rep;
  }
  Real rz = apply_preconditioner(a, r_, z_, pc);
  Real beta = 0.0;  // (p = z on the first iteration)
  // With multigrid, the cycle's first sweep in the loop below when the blocks allow it (z is the
  // same bit for bit; after the last iteration the sweep is wasted).
  const bool split = pc == config::Preconditioner::Amg && amg_.split_cycle(team);
  for (int it = 1; it <= opt.max_iterations; ++it) {
    // One loop for p = z + beta p; q = A p with p.q; alpha; x, r and r.r. Each block updates
    // its own rows of p, waits for the others (A p reads theirs), sums its p.q, waits, and takes
    // alpha from the blocks' sums in block order (every block the same); the sums are par::sum's,
    // so the iteration is the one of separate passes bit for bit.
    const bool first = it == 1;
    par::blocks(n, [&](const par::Block& blk) {
      for (Index i = blk.b; i < blk.e; ++i) p_[i] = first ? z_[i] : z_[i] + beta * p_[i];
      blk.sync();
      Real pq = 0.0;
      for (Index i = blk.b; i < blk.e; ++i) {
        Real acc = 0.0;
        for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k) acc += a.val[k] * p_[a.col[k]];
        q_[i] = acc;
        pq += p_[i] * acc;
      }
      sums_.at(blk.t, 0) = pq;
      blk.sync();
      const Real alpha = rz / sums_.total(blk.count, 0);
      Real rr = 0.0;
      for (Index i = blk.b; i < blk.e; ++i) {
        x[i] += alpha * p_[i];
        r_[i] -= alpha * q_[i];
        rr += r_[i] * r_[i];
      }
      sums_.at(blk.t, 1) = rr;
      if (split) amg_.begin_cycle(blk, r_, z_);
    });
    rnorm = std::sqrt(sums_.total(team, 1));
    rep.iterations = it;
    if (!std::isfinite(rnorm)) break;
    if (rnorm <= opt.tolerance * bnorm) {
      rep.converged = true;
      break;
    }
    const Real rz_new = split ? amg_.end_cycle(r_, z_) : apply_preconditioner(a, r_, z_, pc);
    beta = rz_new / rz;
    rz = rz_new;
  }
  rep.residual = rnorm / bnorm;
  return rep;
}

}  // namespace talus::pressure
