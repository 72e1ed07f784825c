#include "talus/pressure/amg.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "talus/core/parallel.hpp"

namespace talus::pressure {

namespace {

constexpr int kMaxLevels = 25;
// Above this size the coarsest level (reached only when coarsening stalls) is not factorised
// densely (n^3/3 flops each step) but smoothed by kCoarseSweeps symmetric Gauss-Seidel sweeps.
constexpr Index kDenseMax = 600;
constexpr int kCoarseSweeps = 4;
constexpr Index kFree = -1, kIsolated = -2;

// Strong connections of each stored entry: off-diagonal with a_ij^2 >= theta^2 a_ii a_jj.
// The test is symmetric in i and j, so the strength graph is undirected.
void strength(const CsrMatrix& a, Real theta, std::vector<std::uint8_t>& strong) {
  strong.resize(a.col.size());
  const Real t2 = theta * theta;
  // Every entry written, the test's outcome stored rather than branched on (whether an entry is
  // strong is close to a coin toss on the PPE matrix: as a branch, it was mispredicted so often
  // that this pass cost more than the aggregation).
  par::for_each(a.n, [&](Index i) {
    const Real ti = t2 * a.diag[i];
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k) {
      const Index j = a.col[k];
      const Real v = a.val[k];
      strong[k] = static_cast<std::uint8_t>((j != i) & (v * v >= ti * a.diag[j]));
    }
  });
}

// Greedy aggregation on the strength graph; returns the number of aggregates. agg[i] is the
// aggregate of node i, or kIsolated for nodes without strong connections (they are left to the
// smoother, which solves them almost exactly: their row is dominated by the diagonal).
Index aggregate(const CsrMatrix& a, const std::vector<std::uint8_t>& strong,
                std::vector<Index>& agg, std::vector<Index>& first_pass) {
  const Index n = a.n;
  agg.assign(static_cast<size_t>(n), kFree);
  for (Index i = 0; i < n; ++i) {
    bool any = false;
    for (Index k = a.offset[i]; k < a.offset[i + 1] && !any; ++k) any = strong[k] != 0;
    if (!any) agg[i] = kIsolated;
  }
  // 1. A free node whose strong neighbours are all free becomes a root: it and they form an
  //    aggregate (in row order, so the result does not depend on threads).
  Index nc = 0;
  for (Index i = 0; i < n; ++i) {
    if (agg[i] != kFree) continue;
    bool all_free = true;
    for (Index k = a.offset[i]; k < a.offset[i + 1] && all_free; ++k)
      if (strong[k] && agg[a.col[k]] != kFree) all_free = false;
    if (!all_free) continue;
    agg[i] = nc;
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k)
      if (strong[k]) agg[a.col[k]] = nc;
    ++nc;
  }
  // 2. Every node still free has a strong neighbour aggregated in pass 1 (else it would have
  //    been a root): it joins the aggregate of its strongest such neighbour.
  first_pass = agg;
  for (Index i = 0; i < n; ++i) {
    if (agg[i] != kFree) continue;
    Real best = 0.0;
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k) {
      const Index j = a.col[k];
      if (strong[k] && first_pass[j] >= 0 && std::abs(a.val[k]) > best) {
        best = std::abs(a.val[k]);
        agg[i] = first_pass[j];
      }
    }
  }
  // 3. Safety net (not reached by the argument above): what is left forms aggregates of its own.
  for (Index i = 0; i < n; ++i) {
    if (agg[i] != kFree) continue;
    agg[i] = nc;
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k)
      if (strong[k] && agg[a.col[k]] == kFree) agg[a.col[k]] = nc;
    ++nc;
  }
  return nc;
}

// Builds the rows of c (n rows, column indices below cols) in nt contiguous blocks, one per
// thread: rows(t, r0, r1, marker, col, val, offset) appends rows [r0, r1) to col / val and writes
// the end of each into offset[i + 1] relative to col's start, with a marker of `cols` entries
// set to -1. Block 0 is built in c itself, block t > 0 in ws.col[t] / ws.val[t] and appended (as
// many blocks as the team that ran them had), so c is the same for any team when each row is.
// t is the block's index, for per-thread scratch of its own.
template <class Rows>
void build_blocks(Index n, Index cols, int nt, MultiplyScratch& ws, CsrMatrix& c, Rows&& rows) {
  c.n = n;
  c.offset.assign(static_cast<size_t>(n) + 1, 0);
  c.col.clear();
  c.val.clear();
  c.diag.clear();
  nt = std::max(1, nt);
  ws.marker.resize(static_cast<size_t>(nt));
  ws.col.resize(static_cast<size_t>(nt));
  ws.val.resize(static_cast<size_t>(nt));
  const int team = par::blocks(
      n,
      [&](const par::Block& blk) {
        const auto t = static_cast<size_t>(blk.t);
        auto& marker = ws.marker[t];
        marker.assign(static_cast<size_t>(cols), -1);
        auto& col = t == 0 ? c.col : ws.col[t];
        auto& val = t == 0 ? c.val : ws.val[t];
        col.clear();  // (c keeps its storage from the last setup)
        val.clear();
        rows(t, blk.b, blk.e, marker, col, val, c.offset);
      },
      nt);
  if (team == 1) return;
  size_t total = c.col.size();  // append blocks 1.. to block 0, shifting their row ends
  for (int t = 1; t < team; ++t) total += ws.col[static_cast<size_t>(t)].size();
  c.col.reserve(total);
  c.val.reserve(total);
  for (int t = 1; t < team; ++t) {
    Index r0 = 0, r1 = 0;
    par::block_range(n, t, team, r0, r1);
    const auto base = static_cast<Index>(c.col.size());
    for (Index i = r0; i < r1; ++i) c.offset[i + 1] += base;
    auto& col = ws.col[static_cast<size_t>(t)];
    auto& val = ws.val[static_cast<size_t>(t)];
    c.col.insert(c.col.end(), col.begin(), col.end());
    c.val.insert(c.val.end(), val.begin(), val.end());
    col = {};
    val = {};
  }
}

// The number of blocks for building rows from `work` entries of input (a threshold on the work:
// the rows of R (A P) are few but heavy).
int blocks_for(Index rows, size_t work) {
  return static_cast<int>(
      std::min<Index>(std::max<Index>(rows, 1), par::block_count(static_cast<Index>(work / 8))));
}

// P = (I - omega D_F^-1 A_F) P_tent with A_F the matrix with weak entries lumped onto the
// diagonal (the filtered diagonal dfilt keeps the row sums of A).
void smoothed_prolongator(const CsrMatrix& a, const std::vector<std::uint8_t>& strong,
                          const std::vector<Index>& agg, Index nc, std::vector<Real>& dfilt,
                          MultiplyScratch& ws, CsrMatrix& p) {
  const Index n = a.n;
  dfilt.resize(static_cast<size_t>(n));
  // Gershgorin bound of the spectral radius of D_F^-1 A_F (a maximum: the same for any threads).
  const Real rho = par::max(n, [&](Index i) -> Real {
    Real d = a.diag[i], off = 0.0;
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k) {
      if (a.col[k] == i) continue;
      if (strong[k])
        off += std::abs(a.val[k]);
      else
        d += a.val[k];
    }
    if (d <= 0.0) d = a.diag[i];  // lumping must not destroy the diagonal
    dfilt[i] = d;
    return (d + off) / d;
  });
  const Real omega = 4.0 / (3.0 * rho);

  build_blocks(n, nc, blocks_for(n, a.col.size()), ws, p,
               [&](size_t, Index r0, Index r1, std::vector<Index>& marker, std::vector<Index>& col,
                   std::vector<Real>& val, std::vector<Index>& offset) {
                 for (Index i = r0; i < r1; ++i) {
                   const Index start = static_cast<Index>(col.size());
                   auto add = [&](Index c, Real v) {
                     if (marker[c] < start) {
                       marker[c] = static_cast<Index>(col.size());
                       col.push_back(c);
                       val.push_back(v);
                     } else {
                       val[marker[c]] += v;
                     }
                   };
                   const Real s = omega / dfilt[i];
                   if (agg[i] >= 0) add(agg[i], 1.0 - s * dfilt[i]);
                   for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k) {
                     const Index j = a.col[k];
                     if (j != i && strong[k] && agg[j] >= 0) add(agg[j], -s * a.val[k]);
                   }
                   offset[i + 1] = static_cast<Index>(col.size());
                 }
               });
}

}  // namespace

// t = m^T, m having `cols` columns; rows of t list their columns in ascending order.
void transpose(const CsrMatrix& m, Index cols, CsrMatrix& t) {
  t.n = cols;
  t.offset.assign(static_cast<size_t>(cols) + 1, 0);
  for (const Index c : m.col) ++t.offset[c + 1];
  for (Index c = 0; c < cols; ++c) t.offset[c + 1] += t.offset[c];
  t.col.resize(m.col.size());
  t.val.resize(m.val.size());
  t.diag.clear();
  std::vector<Index> next(t.offset.begin(), t.offset.end() - 1);
  for (Index i = 0; i < m.n; ++i)
    for (Index k = m.offset[i]; k < m.offset[i + 1]; ++k) {
      const Index w = next[m.col[k]]++;
      t.col[w] = i;
      t.val[w] = m.val[k];
    }
}

namespace {

// Rows [r0, r1) of c = r a p, the Galerkin product P^T A P with r = P^T, one row at a time: row
// I of r a is summed into (rc, rv), its fine columns' positions kept in fmark (a.n entries, all
// -1 on entry and on return), then multiplied by p into col / val (marker: positions of the coarse
// columns, each below col's size at the row's start until the row sets it). A P is never
// stored: kept, it costs memory; released after each setup, as before, its pages came back every
// step (39 000 page faults a step, about 156 MB, in the 1e6-particle 3D dam break).
void galerkin_rows(const CsrMatrix& r, const CsrMatrix& a, const CsrMatrix& p, Index r0, Index r1,
                   std::vector<Index>& marker, std::vector<Index>& fmark, std::vector<Index>& rc,
                   std::vector<Real>& rv, std::vector<Index>& col, std::vector<Real>& val,
                   std::vector<Index>& offset) {
  for (Index i = r0; i < r1; ++i) {
    rc.clear();
    rv.clear();
    for (Index k = r.offset[i]; k < r.offset[i + 1]; ++k) {
      const Index f = r.col[k];
      const Real v = r.val[k];
      for (Index q = a.offset[f]; q < a.offset[f + 1]; ++q) {
        const Index j = a.col[q];
        if (fmark[j] < 0) {
          fmark[j] = static_cast<Index>(rc.size());
          rc.push_back(j);
          rv.push_back(v * a.val[q]);
        } else {
          rv[fmark[j]] += v * a.val[q];
        }
      }
    }
    const Index start = static_cast<Index>(col.size());
    for (size_t k = 0; k < rc.size(); ++k) {
      const Index j = rc[k];
      fmark[j] = -1;
      const Real v = rv[k];
      for (Index q = p.offset[j]; q < p.offset[j + 1]; ++q) {
        const Index cc = p.col[q];
        if (marker[cc] < start) {
          marker[cc] = static_cast<Index>(col.size());
          col.push_back(cc);
          val.push_back(v * p.val[q]);
        } else {
          val[marker[cc]] += v * p.val[q];
        }
      }
    }
    offset[i + 1] = static_cast<Index>(col.size());
  }
}

}  // namespace

void galerkin(const CsrMatrix& r, const CsrMatrix& a, const CsrMatrix& p, Index nc,
              MultiplyScratch& ws, CsrMatrix& c) {
  const int nt = blocks_for(nc, r.col.size() * (a.col.size() / std::max<size_t>(1, a.n)));
  ws.fine_mark.resize(static_cast<size_t>(std::max(1, nt)));
  build_blocks(nc, nc, nt, ws, c,
               [&](size_t t, Index r0, Index r1, std::vector<Index>& marker,
                   std::vector<Index>& col, std::vector<Real>& val, std::vector<Index>& offset) {
                 auto& fmark = ws.fine_mark[t];
                 fmark.assign(static_cast<size_t>(a.n), -1);
                 // The row of P^T A in the block's own vectors: their headers change on every
                 // entry, and side by side in a shared array they would share a cache line
                 // between threads.
                 std::vector<Index> rc;
                 std::vector<Real> rv;
                 galerkin_rows(r, a, p, r0, r1, marker, fmark, rc, rv, col, val, offset);
               });
  c.diag.assign(static_cast<size_t>(c.n), 0.0);
  for (Index i = 0; i < c.n; ++i)
    for (Index k = c.offset[i]; k < c.offset[i + 1]; ++k)
      if (c.col[k] == i) c.diag[i] = c.val[k];
}

namespace {

// The threads that sweep a level: by its nonzeros (a coarse level has few rows, but long ones).
int team(const Amg::Sweep& s) {
  return par::team_for_work(static_cast<size_t>(s.offset[s.n]));
}

// Forward Gauss-Seidel from x = 0, x = (D + L)^-1 b, and the residual it leaves,
// t = b - A x = -U x (exact in exact arithmetic: (D + L) x = b): one pass over the matrix for
// what would otherwise be a sweep and a product. Above the parallel threshold each thread sweeps
// its own block of rows and takes x = 0 outside it (hybrid Gauss-Seidel: Jacobi between the
// blocks), so L is the part of the lower triangle within the blocks and the residual also
// subtracts the lower entries outside them. On one thread this is the serial sweep. The rows
// that have such entries are few (next to the block's start): the sweep lists them in edge (the
// block's own list) and the residual visits only their lower entries.
void presmooth_rows(const Amg::Sweep& s, const par::Block& blk, const std::vector<Real>& b,
                    std::vector<Real>& x, std::vector<Real>& t, std::vector<Index>& edge) {
  const Index b0 = blk.b, b1 = blk.e;
  edge.clear();
  for (Index i = b0; i < b1; ++i) {
    Real v = b[i];
    bool outside = false;
    for (Index k = s.offset[i]; k < s.diag_pos[i]; ++k) {
      const Index j = s.col[k];
      if (j >= b0)
        v -= s.val[k] * x[j];
      else
        outside = true;
    }
    x[i] = v * s.inv_diag[i];
    if (outside) edge.push_back(i);
  }
  blk.sync();
  size_t next = 0;
  for (Index i = b0; i < b1; ++i) {
    Real v = 0.0;
    if (next < edge.size() && edge[next] == i) {
      ++next;
      for (Index k = s.offset[i]; k < s.diag_pos[i]; ++k) {
        const Index j = s.col[k];
        if (j < b0) v -= s.val[k] * x[j];
      }
    }
    for (Index k = s.diag_pos[i] + 1; k < s.offset[i + 1]; ++k) v -= s.val[k] * x[s.col[k]];
    t[i] = v;
  }
}

// Room for the edge rows of up to nt blocks of n rows before the loop: a body that waits at a
// barrier must not allocate (an exception in one thread would leave the other waiting). A block
// of a team of two or more has at most half the rows (rounded up), and a team of one none.
void reserve_edges(std::vector<std::vector<Index>>& edge, int nt, Index n) {
  if (edge.size() < static_cast<size_t>(nt)) edge.resize(static_cast<size_t>(nt));
  if (nt > 1)
    for (auto& e : edge) e.reserve(static_cast<size_t>((n + 1) / 2));
}

void presmooth(const Amg::Sweep& s, const std::vector<Real>& b, std::vector<Real>& x,
               std::vector<Real>& t, std::vector<std::vector<Index>>& edge) {
  const int nt = team(s);
  reserve_edges(edge, nt, s.n);
  par::blocks(
      s.n, [&](const par::Block& blk) { presmooth_rows(s, blk, b, x, t, edge[blk.t]); }, nt);
}

// acc += P^T t over the fine rows [b, e) (acc: the coarse level's size), each coarse entry
// summing its fine rows in ascending order.
void restrict_rows(const CsrMatrix& p, Index b, Index e, const std::vector<Real>& t,
                   std::vector<Real>& acc) {
  for (Index i = b; i < e; ++i) {
    const Real ti = t[i];
    for (Index k = p.offset[i]; k < p.offset[i + 1]; ++k) acc[p.col[k]] += p.val[k] * ti;
  }
}

// The coarse correction x += P xc, then the backward Gauss-Seidel sweep on x (the adjoint of the
// forward sweep), in one loop: each block corrects its own rows (each row on its own, so the
// same for any blocks) before it sweeps them. The sweep is hybrid as presmooth's, each block
// reading the values outside it from before the sweep (x_old, scratch of size n). The lower
// entries of a backward sweep read values not yet updated, so they read x_old throughout. With a
// single block nothing is outside it: x is read in place and x_old is not touched. With dots,
// each block also sums b_i x_i over its rows (ascending) into dots; returns the team.
int postsmooth(const Amg::Sweep& s, const CsrMatrix& p, const std::vector<Real>& xc,
               const std::vector<Real>& b, std::vector<Real>& x, std::vector<Real>& x_old,
               par::BlockSums* dots) {
  return par::blocks(
      s.n,
      [&](const par::Block& blk) {
        const Index b0 = blk.b, b1 = blk.e;
        for (Index i = b0; i < b1; ++i) {
          Real c = 0.0;
          for (Index k = p.offset[i]; k < p.offset[i + 1]; ++k) c += p.val[k] * xc[p.col[k]];
          x[i] += c;
        }
        if (blk.count > 1) std::copy(x.begin() + b0, x.begin() + b1, x_old.begin() + b0);
        const std::vector<Real>& xo = blk.count > 1 ? x_old : x;
        blk.sync();
        for (Index i = b1 - 1; i >= b0; --i) {
          Real v = b[i];
          for (Index k = s.offset[i]; k < s.diag_pos[i]; ++k) v -= s.val[k] * xo[s.col[k]];
          for (Index k = s.diag_pos[i] + 1; k < s.offset[i + 1]; ++k) {
            const Index j = s.col[k];
            v -= s.val[k] * (j < b1 ? x[j] : xo[j]);
          }
          x[i] = v * s.inv_diag[i];
        }
        if (dots) {
          Real acc = 0.0;
          for (Index i = b0; i < b1; ++i) acc += b[i] * x[i];
          dots->at(blk.t) = acc;
        }
      },
      team(s));
}

// Reorders every row of c, in place, to its entries left of the diagonal, the diagonal, the
// entries right of it (each part in its previous order): the layout the sweeps read in place.
void partition_rows(CsrMatrix& c, std::vector<Index>& col_tmp, std::vector<Real>& val_tmp) {
  for (Index i = 0; i < c.n; ++i) {
    const Index b = c.offset[i], e = c.offset[i + 1];
    col_tmp.clear();
    val_tmp.clear();
    Index w = b;
    for (Index k = b; k < e; ++k) {
      if (c.col[k] < i) {
        c.col[w] = c.col[k];
        c.val[w++] = c.val[k];
      } else {
        col_tmp.push_back(c.col[k]);
        val_tmp.push_back(c.val[k]);
      }
    }
    for (size_t q = 0; q < col_tmp.size(); ++q)  // the diagonal, then the rest in order
      if (col_tmp[q] == i) {
        c.col[w] = col_tmp[q];
        c.val[w++] = val_tmp[q];
      }
    for (size_t q = 0; q < col_tmp.size(); ++q)
      if (col_tmp[q] != i) {
        c.col[w] = col_tmp[q];
        c.val[w++] = val_tmp[q];
      }
  }
}

// Whether every row of a lists its entries left of the diagonal, the diagonal, then the entries
// right of it; diag_pos[i] is the diagonal's position when so.
bool partitioned(const CsrMatrix& a, std::vector<Index>& diag_pos) {
  diag_pos.resize(static_cast<size_t>(a.n));
  const Real bad = par::max(a.n, [&](Index i) -> Real {
    Index k = a.offset[i];
    const Index end = a.offset[i + 1];
    while (k < end && a.col[k] < i) ++k;
    if (k == end || a.col[k] != i) return 1.0;
    diag_pos[i] = k;
    for (Index q = k + 1; q < end; ++q)
      if (a.col[q] <= i) return 1.0;
    return 0.0;
  });
  return bad == 0.0;
}

void gauss_seidel_forward(const CsrMatrix& a, const std::vector<Real>& b, std::vector<Real>& x) {
  for (Index i = 0; i < a.n; ++i) {
    Real s = b[i];
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k)
      if (a.col[k] != i) s -= a.val[k] * x[a.col[k]];
    x[i] = s / a.diag[i];
  }
}

void gauss_seidel_backward(const CsrMatrix& a, const std::vector<Real>& b, std::vector<Real>& x) {
  for (Index i = a.n - 1; i >= 0; --i) {
    Real s = b[i];
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k)
      if (a.col[k] != i) s -= a.val[k] * x[a.col[k]];
    x[i] = s / a.diag[i];
  }
}

}  // namespace

void Amg::setup(const CsrMatrix& a) {
  fine_ = &a;
  nlev_ = 0;
  // Level objects are kept between setups so that their storage is reused; sized once so that
  // references to coarse operators stay valid while the hierarchy grows.
  if (levels_.size() < static_cast<size_t>(kMaxLevels)) levels_.resize(kMaxLevels);
  Real theta = kTheta;
  size_t nnz_total = a.col.size();
  Index rows_total = a.n;
  while (op(nlev_).n > kCoarsest && nlev_ < kMaxLevels) {
    const CsrMatrix& af = op(nlev_);
    strength(af, theta, strong_);
    const Index nc = aggregate(af, strong_, agg_, first_pass_);
    // Stalled coarsening (less than a 20 % reduction) would only add cost.
    if (nc == 0 || static_cast<double>(nc) > 0.8 * af.n) break;
    Level& L = levels_[static_cast<size_t>(nlev_)];
    smoothed_prolongator(af, strong_, agg_, nc, dfilt_, mul_, L.p);
    transpose(L.p, nc, L.r);
    galerkin(L.r, af, L.p, nc, mul_, L.a);
    L.r = CsrMatrix{};  // (the cycle restricts with P: R is not kept, its memory is P's again)
    partition_rows(L.a, row_col_, row_val_);
    ++nlev_;
    nnz_total += L.a.col.size();
    rows_total += L.a.n;
    theta *= 0.5;
  }
  coarse_factor(op(nlev_));
  split_.resize(static_cast<size_t>(nlev_));
  sweep_.resize(static_cast<size_t>(nlev_));
  fine_sorted_ = CsrMatrix{};
  for (int l = 0; l < nlev_; ++l) set_sweep(l);
  xw_.resize(static_cast<size_t>(nlev_) + 1);
  bw_.resize(static_cast<size_t>(nlev_) + 1);
  tw_.resize(static_cast<size_t>(nlev_) + 1);
  for (int l = 0; l <= nlev_; ++l) {
    const auto sz = static_cast<size_t>(op(l).n);
    xw_[l].resize(sz);
    bw_[l].resize(sz);
    tw_[l].resize(sz);
  }
  stats_.levels = nlev_ + 1;
  stats_.coarsest = op(nlev_).n;
  stats_.grid_complexity = a.n > 0 ? static_cast<double>(rows_total) / a.n : 0.0;
  stats_.operator_complexity =
      a.col.empty() ? 0.0 : static_cast<double>(nnz_total) / static_cast<double>(a.col.size());
}

void Amg::set_sweep(int l) {
  Split& s = split_[static_cast<size_t>(l)];
  // Every coarse operator is laid out for the sweeps (partition_rows), and so is the PPE's fine
  // matrix for AMG; another fine matrix is swept from a reordered copy.
  // A matrix that gives its diagonal's positions is laid out so by its writer (csr_matrix.hpp).
  const CsrMatrix* m = &op(l);
  const bool given = m->diag_pos.size() == static_cast<size_t>(m->n);
  if (!given && !partitioned(*m, s.diag_pos)) {
    fine_sorted_ = *m;
    fine_sorted_.diag_pos.clear();
    partition_rows(fine_sorted_, row_col_, row_val_);
    m = &fine_sorted_;
    if (!partitioned(*m, s.diag_pos))
      throw std::invalid_argument("Amg::setup: a matrix row without its diagonal entry");
  }
  s.inv_diag.resize(static_cast<size_t>(m->n));
  par::for_each(m->n, [&](Index i) { s.inv_diag[i] = 1.0 / m->diag[i]; });
  sweep_[static_cast<size_t>(l)] =
      Sweep{m->n,          m->offset.data(), given ? m->diag_pos.data() : s.diag_pos.data(),
            m->col.data(), m->val.data(),    s.inv_diag.data()};
}

bool Amg::reuse(const CsrMatrix& a, const std::vector<Index>& map) {
  if (nlev_ == 0) {
    setup(a);
    return false;
  }
  if (map.size() != static_cast<size_t>(a.n))
    throw std::invalid_argument("Amg::reuse: the row map does not match the matrix");
  fine_ = &a;
  // Row r of the new prolongation is row map[r] of the current one: counts, offsets, then the
  // rows copied (in parallel; each row is a copy, so the result is the same for any threads).
  const CsrMatrix& p = levels_[0].p;
  p_next_.n = a.n;
  p_next_.offset.assign(static_cast<size_t>(a.n) + 1, 0);
  for (Index r = 0; r < a.n; ++r) {
    const Index q = map[r];
    if (q >= p.n) throw std::invalid_argument("Amg::reuse: a row map entry beyond the hierarchy");
    p_next_.offset[r + 1] = p_next_.offset[r] + (q >= 0 ? p.offset[q + 1] - p.offset[q] : 0);
  }
  p_next_.col.resize(static_cast<size_t>(p_next_.offset[a.n]));
  p_next_.val.resize(p_next_.col.size());
  p_next_.diag.clear();
  par::for_each(a.n, [&](Index r) {
    const Index q = map[r];
    if (q < 0) return;
    std::copy(p.col.begin() + p.offset[q], p.col.begin() + p.offset[q + 1],
              p_next_.col.begin() + p_next_.offset[r]);
    std::copy(p.val.begin() + p.offset[q], p.val.begin() + p.offset[q + 1],
              p_next_.val.begin() + p_next_.offset[r]);
  });
  std::swap(levels_[0].p, p_next_);
  fine_sorted_ = CsrMatrix{};
  set_sweep(0);
  for (auto* w : {&xw_[0], &bw_[0], &tw_[0]}) w->resize(static_cast<size_t>(a.n));
  return true;
}

void Amg::coarse_factor(const CsrMatrix& a) {
  chol_n_ = 0;
  chol_.clear();
  const Index n = a.n;
  if (n > kDenseMax) return;
  chol_n_ = n;
  chol_.assign(static_cast<size_t>(n) * n, 0.0);
  auto at = [&](Index i, Index j) -> Real& { return chol_[static_cast<size_t>(i) * n + j]; };
  for (Index i = 0; i < n; ++i)
    for (Index k = a.offset[i]; k < a.offset[i + 1]; ++k)
      if (a.col[k] <= i) at(i, a.col[k]) += a.val[k];
  for (Index j = 0; j < n; ++j) {
    Real d = at(j, j);
    for (Index k = 0; k < j; ++k) d -= at(j, k) * at(j, k);
    // The coarse operator is SPD; a pivot lost to round-off is replaced by a small positive one.
    d = std::sqrt(std::max(d, 1e-12 * std::abs(a.diag[j]) + 1e-300));
    at(j, j) = d;
    for (Index i = j + 1; i < n; ++i) {
      Real s = at(i, j);
      for (Index k = 0; k < j; ++k) s -= at(i, k) * at(j, k);
      at(i, j) = s / d;
    }
  }
}

void Amg::coarse_solve(const std::vector<Real>& b, std::vector<Real>& x) const {
  const CsrMatrix& a = op(nlev_);
  if (chol_n_ != a.n) {  // large coarsest level: symmetric Gauss-Seidel sweeps from 0
    std::fill(x.begin(), x.end(), 0.0);
    for (int s = 0; s < kCoarseSweeps; ++s) {
      gauss_seidel_forward(a, b, x);
      gauss_seidel_backward(a, b, x);
    }
    return;
  }
  const Index n = chol_n_;
  auto at = [&](Index i, Index j) { return chol_[static_cast<size_t>(i) * n + j]; };
  for (Index i = 0; i < n; ++i) {
    Real s = b[i];
    for (Index k = 0; k < i; ++k) s -= at(i, k) * x[k];
    x[i] = s / at(i, i);
  }
  for (Index i = n - 1; i >= 0; --i) {
    Real s = x[i];
    for (Index k = i + 1; k < n; ++k) s -= at(k, i) * x[k];
    x[i] = s / at(i, i);
  }
}

void Amg::restrict_residual(const CsrMatrix& p, const std::vector<Real>& t, std::vector<Real>& bc) {
  // bc = P^T t by rows of P: on one thread each coarse entry sums its fine rows in ascending
  // order, as a product with R = P^T would, bit for bit. Threads each sum a block of fine rows
  // into their own vector, added in block order.
  const int nt = par::team_for_work(p.col.size());
  if (static_cast<int>(restrict_acc_.size()) < nt) restrict_acc_.resize(static_cast<size_t>(nt));
  const int team = par::blocks(
      p.n,
      [&](const par::Block& blk) {
        std::vector<Real>& acc = blk.count > 1 ? restrict_acc_[static_cast<size_t>(blk.t)] : bc;
        acc.assign(bc.size(), 0.0);
        restrict_rows(p, blk.b, blk.e, t, acc);
      },
      nt);
  if (team > 1) add_restricted(team, bc);
}

void Amg::add_restricted(int team, std::vector<Real>& bc) {
  par::for_each(static_cast<Index>(bc.size()), [&](Index c) {
    Real v = restrict_acc_[0][c];
    for (int q = 1; q < team; ++q) v += restrict_acc_[static_cast<size_t>(q)][c];
    bc[c] = v;
  });
}

int Amg::cycle(int l, const std::vector<Real>& b, std::vector<Real>& x, par::BlockSums* dots) {
  if (l == nlev_) {
    coarse_solve(b, x);
    return 0;
  }
  const Level& L = levels_[static_cast<size_t>(l)];
  const Sweep& s = sweep_[static_cast<size_t>(l)];
  std::vector<Real>& t = tw_[l];
  presmooth(s, b, x, t, edge_rows_);
  restrict_residual(L.p, t, bw_[l + 1]);
  cycle(l + 1, bw_[l + 1], xw_[l + 1], nullptr);
  // (t, the residual, is restricted already: scratch for the sweep.)
  return postsmooth(s, L.p, xw_[l + 1], b, x, t, dots);
}

Real Amg::apply(const std::vector<Real>& r, std::vector<Real>& z) {
  z.resize(r.size());
  const auto n = static_cast<Index>(r.size());
  // r.z from the fine level's last sweep when its blocks are par::sum's, else summed after it.
  const int sum_team = par::team_for(n);
  dots_.reset(std::max(1, par::max_threads()));  // (a sweep's team is at most this)
  if (nlev_ > 0 && cycle(0, r, z, &dots_) == sum_team) return dots_.total(sum_team);
  if (nlev_ == 0) cycle(0, r, z, nullptr);
  return par::sum(n, [&](Index i) { return r[i] * z[i]; });
}

bool Amg::split_cycle(int blocks) {
  split_restrict_ = false;
  split_team_ = blocks;
  if (nlev_ == 0 || team(sweep_[0]) != blocks || blocks != par::team_for(sweep_[0].n)) return false;
  // The restriction in the caller's blocks when restrict_residual would run it on as many.
  split_restrict_ = blocks > 1 && par::team_for_work(levels_[0].p.col.size()) == blocks;
  if (static_cast<int>(restrict_acc_.size()) < blocks)
    restrict_acc_.resize(static_cast<size_t>(blocks));
  for (auto& acc : restrict_acc_) acc.reserve(static_cast<size_t>(levels_[0].a.n));
  reserve_edges(edge_rows_, blocks, sweep_[0].n);
  dots_.reset(blocks);
  return true;
}

void Amg::begin_cycle(const par::Block& blk, const std::vector<Real>& r, std::vector<Real>& z) {
  presmooth_rows(sweep_[0], blk, r, z, tw_[0], edge_rows_[static_cast<size_t>(blk.t)]);
  if (!split_restrict_) return;
  auto& acc = restrict_acc_[static_cast<size_t>(blk.t)];
  acc.assign(static_cast<size_t>(levels_[0].a.n), 0.0);  // (reserved by split_cycle)
  restrict_rows(levels_[0].p, blk.b, blk.e, tw_[0], acc);
}

Real Amg::end_cycle(const std::vector<Real>& r, std::vector<Real>& z) {
  const Level& L = levels_[0];
  if (split_restrict_)
    add_restricted(split_team_, bw_[1]);
  else
    restrict_residual(L.p, tw_[0], bw_[1]);
  cycle(1, bw_[1], xw_[1], nullptr);
  const int team = postsmooth(sweep_[0], L.p, xw_[1], r, z, tw_[0], &dots_);
  return dots_.total(team);
}

}  // namespace talus::pressure
