#include "talus/neighbors/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "talus/core/parallel.hpp"
#include "talus/neighbors/compact_run.hpp"

namespace talus {

template <int D>
void NeighborSearch<D>::build(const std::vector<Vec<D>>& x, Real radius, NeighborList& out) {
  const Index n = static_cast<Index>(x.size());
  out.offset.assign(static_cast<size_t>(n) + 1, 0);
  if (n == 0) {
    out.index.clear();
    out.r2.clear();
    sorted_.clear();
    xs_.clear();
    return;
  }

  // The bounding box (minima and maxima are exact: the same for any threads).
  struct Box {
    Vec<D> lo, hi;
    bool finite;
  };
  const Box init{Vec<D>::Constant(std::numeric_limits<Real>::max()),
                 Vec<D>::Constant(std::numeric_limits<Real>::lowest()), true};
  const Box box = par::reduce<Box>(
      n, init,
      [&](Index i) {
        const auto& p = x[static_cast<size_t>(i)];
        return Box{p, p, p.allFinite()};
      },
      [](const Box& a, const Box& b) {
        return Box{a.lo.cwiseMin(b.lo), a.hi.cwiseMax(b.hi), a.finite && b.finite};
      });
  if (!box.finite)  // a NaN cell index would be undefined: callers check first
    throw std::domain_error("neighbour search: a position is not finite");
  const Vec<D> lo = box.lo, hi = box.hi;
  std::array<Index, 3> dims{1, 1, 1};
  for (int d = 0; d < D; ++d)
    dims[d] = std::max<Index>(1, static_cast<Index>(std::floor((hi[d] - lo[d]) / radius)) + 1);
  const Index cells = dims[0] * dims[1] * dims[2];

  auto cell_coord = [&](const Vec<D>& p, int d) {
    return std::min<Index>(dims[d] - 1, static_cast<Index>((p[d] - lo[d]) / radius));
  };
  cell_of_.resize(static_cast<size_t>(n));
  par::for_each(n, [&](Index i) {
    const auto& p = x[static_cast<size_t>(i)];
    Index c = cell_coord(p, 0) + dims[0] * cell_coord(p, 1);
    if constexpr (D == 3) c += dims[0] * dims[1] * cell_coord(p, 2);
    cell_of_[static_cast<size_t>(i)] = c;
  });
  sorted_.resize(static_cast<size_t>(n));
  xs_.resize(static_cast<size_t>(n));
  const int nt = par::block_count(n);
  if (nt == 1) {
    cell_start_.assign(static_cast<size_t>(cells) + 1, 0);
    for (Index i = 0; i < n; ++i) ++cell_start_[static_cast<size_t>(cell_of_[i]) + 1];
    for (Index c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    // The starts serve as the cursors (no second array of the grid's size): afterwards entry c
    // holds the start of cell c + 1, and one shift puts them back.
    for (Index i = 0; i < n; ++i) {
      const Index slot = cell_start_[static_cast<size_t>(cell_of_[i])]++;
      sorted_[static_cast<size_t>(slot)] = i;
      xs_[static_cast<size_t>(slot)] = x[static_cast<size_t>(i)];
    }
    for (Index c = cells; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;
  } else {
    // The same stable sort on threads. Each thread counts its block of particles per cell; the
    // cells are then split between the threads, and each turns its cells' counts into the
    // cursors of every block (block by block within a cell, so the order is the serial one);
    // finally each thread scatters its own block. The arrays are sized before the loop, which
    // then allocates nothing (a body that waits at a barrier must not throw).
    if (static_cast<int>(cursor_.size()) < nt) cursor_.resize(static_cast<size_t>(nt));
    for (auto& h : cursor_)
      if (h.size() < static_cast<size_t>(cells)) h.resize(static_cast<size_t>(cells));
    part_.resize(static_cast<size_t>(nt));
    cell_start_.resize(static_cast<size_t>(cells) + 1);
    par::blocks(
        n,
        [&](const par::Block& blk) {
          auto& mine = cursor_[static_cast<size_t>(blk.t)];
          std::fill(mine.begin(), mine.begin() + cells, Index{0});
          for (Index i = blk.b; i < blk.e; ++i) ++mine[static_cast<size_t>(cell_of_[i])];
          blk.sync();
          Index c0 = 0, c1 = 0;
          par::block_range(cells, blk.t, blk.count, c0, c1);
          Index total = 0;
          for (Index c = c0; c < c1; ++c)
            for (int q = 0; q < blk.count; ++q) total += cursor_[static_cast<size_t>(q)][c];
          Index base = par::sum_before(blk, part_, total);
          for (Index c = c0; c < c1; ++c) {
            cell_start_[static_cast<size_t>(c)] = base;
            for (int q = 0; q < blk.count; ++q) {
              Index& h = cursor_[static_cast<size_t>(q)][c];
              const Index k = h;
              h = base;
              base += k;
            }
          }
          if (blk.t == blk.count - 1) cell_start_[static_cast<size_t>(cells)] = n;
          blk.sync();
          for (Index i = blk.b; i < blk.e; ++i) {
            const Index slot = mine[static_cast<size_t>(cell_of_[i])]++;
            sorted_[static_cast<size_t>(slot)] = i;
            xs_[static_cast<size_t>(slot)] = x[static_cast<size_t>(i)];
          }
        },
        nt);
  }

  const Real r2max = radius * radius;
  const bool vector = neighbors::compact_run_vector_available();
  // visit(i, f): call f(j, r2) for every neighbour j of i in deterministic order (cell by cell,
  // x fastest, then by index within a cell). The cells cx-1..cx+1 of one grid row are adjacent
  // in the counting sort, so each row of the 3 x 3 (x 3) block is one contiguous run of the
  // sorted copy of the positions. The candidates are compacted (compact_run.hpp) into scratch
  // space of the run's length, then handed to f.
  auto visit = [&](Index i, auto&& f) {
    const Vec<D> p = x[static_cast<size_t>(i)];
    const Index c = cell_of_[static_cast<size_t>(i)];
    const Index cx = c % dims[0];
    const Index cy = (c / dims[0]) % dims[1];
    const Index cz = (D == 3) ? c / (dims[0] * dims[1]) : 0;
    const Index x0 = std::max<Index>(0, cx - 1), x1 = std::min<Index>(dims[0] - 1, cx + 1);
    const Index y0 = std::max<Index>(0, cy - 1), y1 = std::min<Index>(dims[1] - 1, cy + 1);
    const Index z0 = (D == 3) ? std::max<Index>(0, cz - 1) : 0;
    const Index z1 = (D == 3) ? std::min<Index>(dims[2] - 1, cz + 1) : 0;
    const Vec<D>* xs = xs_.data();
    const Index* sorted = sorted_.data();
    for (Index zz = z0; zz <= z1; ++zz)
      for (Index yy = y0; yy <= y1; ++yy) {
        const Index row = dims[0] * (yy + dims[1] * zz);
        const Index s0 = cell_start_[static_cast<size_t>(row + x0)];
        const Index s1 = cell_start_[static_cast<size_t>(row + x1) + 1];
        f(s1 - s0, [&](Index* oj, Real* orr) {
          return neighbors::compact_run<D>(vector, xs, sorted, s0, s1, p, i, r2max, oj, orr);
        });
      }
  };
  // Each thread appends the runs of a contiguous block of rows to arrays grown when a run would
  // not fit; the blocks are concatenated in order (the same list for any thread count). The first
  // block's arrays are `out` itself (on one thread the only block: no second copy of the list in
  // memory), the others' scratch (buf_index_[0] and buf_r2_[0] stay empty).
  if (static_cast<int>(buf_index_.size()) < nt) {
    buf_index_.resize(static_cast<size_t>(nt));
    buf_r2_.resize(static_cast<size_t>(nt));
    buf_used_.resize(static_cast<size_t>(nt));
  }
  // trim: cut the arrays to the entries written. Otherwise their size stays their capacity, so
  // that the next build does not zero them again before it writes them (a resize that grows
  // value-initialises, a memset of the whole block).
  auto fill_rows = [&](std::vector<Index>& bi, std::vector<Real>& br, Index b0, Index b1,
                       bool trim) {
    bi.resize(bi.capacity());  // use the storage kept from the last build
    br.resize(bi.size());
    size_t used = 0;
    for (Index i = b0; i < b1; ++i) {
      visit(i, [&](Index len, auto&& run) {
        if (bi.size() < used + static_cast<size_t>(len + neighbors::kRunPad)) {
          // Room for the rows left at the mean count so far, plus 10 %: a doubling would leave
          // up to half the list's memory unused, and the list is the largest array of a run.
          const auto done = static_cast<size_t>(i - b0 + 1), left = static_cast<size_t>(b1 - i);
          const size_t grow = used + static_cast<size_t>(len + neighbors::kRunPad) +
                              left * (used / done + 1) * 11 / 10;
          bi.reserve(grow);  // exactly this much (a bare resize would at least double)
          br.reserve(grow);
          bi.resize(grow);
          br.resize(grow);
        }
        used += static_cast<size_t>(run(bi.data() + used, br.data() + used));
      });
      out.offset[static_cast<size_t>(i) + 1] = static_cast<Index>(used);
    }
    if (trim) {
      bi.resize(used);
      br.resize(used);
    }
    return used;
  };
  if (nt == 1) {
    fill_rows(out.index, out.r2, 0, n, true);
    return;
  }
  // The first block fills `out` itself (its storage kept from the last build, which held every
  // block); the others fill their scratch and are then copied behind it.
  const int team = par::blocks(
      n,
      [&](const par::Block& blk) {
        const auto t = static_cast<size_t>(blk.t);
        buf_used_[t] = t == 0 ? fill_rows(out.index, out.r2, blk.b, blk.e, false)
                              : fill_rows(buf_index_[t], buf_r2_[t], blk.b, blk.e, false);
      },
      nt);
  part_.resize(static_cast<size_t>(team) + 1);
  part_[0] = 0;
  for (int q = 0; q < team; ++q)
    part_[static_cast<size_t>(q) + 1] =
        part_[static_cast<size_t>(q)] + static_cast<Index>(buf_used_[static_cast<size_t>(q)]);
  const auto total = static_cast<size_t>(part_[static_cast<size_t>(team)]);
  if (out.index.capacity() < total) {       // 5 % of room, so that a slowly growing list is not
    out.index.reserve(total + total / 20);  // copied at every build
    out.r2.reserve(out.index.capacity());
  }
  out.index.resize(total);  // (down from its capacity, unless the list outgrew it)
  out.r2.resize(total);
  // Each block's own thread copies it (the rows it has just written, from its own cache; with
  // the copy shared evenly instead, on this machine the neighbour search was 0.5 ms a step slower
  // at l0/4 on 2 threads on some days) and moves its rows' offsets by the block's base.
  par::blocks(
      team,
      [&](const par::Block& blk) {
        for (Index q = std::max<Index>(1, blk.b); q < blk.e; ++q) {
          const auto& bi = buf_index_[static_cast<size_t>(q)];
          const auto& br = buf_r2_[static_cast<size_t>(q)];
          const auto used = static_cast<std::ptrdiff_t>(buf_used_[static_cast<size_t>(q)]);
          const auto to = static_cast<std::ptrdiff_t>(part_[static_cast<size_t>(q)]);
          std::copy(bi.begin(), bi.begin() + used, out.index.begin() + to);
          std::copy(br.begin(), br.begin() + used, out.r2.begin() + to);
          Index qb = 0, qe = 0;
          par::block_range(n, static_cast<int>(q), team, qb, qe);
          const Index base = part_[static_cast<size_t>(q)];
          for (Index i = qb; i < qe; ++i) out.offset[static_cast<size_t>(i) + 1] += base;
        }
      },
      team);
}

template <int D>
Real NeighborSearch<D>::largest_displacement(const std::vector<Vec<D>>& x) const {
  if (x.size() != xs_.size()) return std::numeric_limits<Real>::infinity();
  // (xs_ holds the last build's positions in cell order, sorted_ their particles.)
  const Real d2 = par::max(static_cast<Index>(xs_.size()), [&](Index s) -> Real {
    const Vec<D> dx = x[static_cast<size_t>(sorted_[s])] - xs_[static_cast<size_t>(s)];
    return dx.allFinite() ? dx.squaredNorm() : std::numeric_limits<Real>::infinity();
  });
  return std::sqrt(d2);
}

template <int D>
std::vector<Vec<D>> NeighborSearch<D>::built_positions() const {
  std::vector<Vec<D>> x(xs_.size());
  for (size_t s = 0; s < xs_.size(); ++s) x[static_cast<size_t>(sorted_[s])] = xs_[s];
  return x;
}

template <int D>
void refresh_distances(NeighborList& nl, const std::vector<Vec<D>>& x) {
  if (nl.rows() != static_cast<Index>(x.size()))
    throw std::invalid_argument("refresh_distances: the list is not of these particles");
  par::for_each(nl.rows(), [&](Index i) {
    const Vec<D> p = x[static_cast<size_t>(i)];
    for (Index k = nl.begin(i); k < nl.end(i); ++k)
      nl.r2[static_cast<size_t>(k)] = (x[static_cast<size_t>(nl.index[k])] - p).squaredNorm();
  });
}

template <int D>
NeighborList brute_force_neighbors(const std::vector<Vec<D>>& x, Real radius) {
  NeighborList out;
  const Index n = static_cast<Index>(x.size());
  out.offset.assign(static_cast<size_t>(n) + 1, 0);
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j < n; ++j) {
      if (i == j) continue;
      const Real r2 = (x[static_cast<size_t>(j)] - x[static_cast<size_t>(i)]).squaredNorm();
      if (r2 < radius * radius) {
        out.index.push_back(j);
        out.r2.push_back(r2);
      }
    }
    out.offset[static_cast<size_t>(i) + 1] = static_cast<Index>(out.index.size());
  }
  return out;
}

template class NeighborSearch<2>;
template class NeighborSearch<3>;
template void refresh_distances<2>(NeighborList&, const std::vector<Vec<2>>&);
template void refresh_distances<3>(NeighborList&, const std::vector<Vec<3>>&);
template NeighborList brute_force_neighbors<2>(const std::vector<Vec<2>>&, Real);
template NeighborList brute_force_neighbors<3>(const std::vector<Vec<3>>&, Real);

}  // namespace talus
