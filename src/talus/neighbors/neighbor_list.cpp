#include "talus/neighbors/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "talus/core/parallel.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

namespace talus {

template <int D>
void NeighborSearch<D>::build(const std::vector<Vec<D>>& x, Real radius, NeighborList& out) {
  const Index n = static_cast<Index>(x.size());
  out.offset.assign(static_cast<size_t>(n) + 1, 0);
  out.index.clear();
  out.r2.clear();
  if (n == 0) return;

  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<Real>::max());
  Vec<D> hi = Vec<D>::Constant(std::numeric_limits<Real>::lowest());
  for (const auto& p : x) {
    if (!p.allFinite())  // a NaN cell index would be undefined: callers check first
      throw std::domain_error("neighbour search: a position is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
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
  cell_start_.assign(static_cast<size_t>(cells) + 1, 0);
  for (Index i = 0; i < n; ++i) ++cell_start_[static_cast<size_t>(cell_of_[i]) + 1];
  for (Index c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(static_cast<size_t>(n));
  {
    std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (Index i = 0; i < n; ++i) sorted_[static_cast<size_t>(fill[cell_of_[i]]++)] = i;
  }

  const Real r2max = radius * radius;
  // visit(i, f): call f(j, r2) for every neighbour j of i in deterministic order.
  auto visit = [&](Index i, auto&& f) {
    const auto& p = x[static_cast<size_t>(i)];
    std::array<Index, 3> c{0, 0, 0};
    for (int d = 0; d < D; ++d) c[d] = cell_coord(p, d);
    const Index z0 = (D == 3) ? std::max<Index>(0, c[2] - 1) : 0;
    const Index z1 = (D == 3) ? std::min<Index>(dims[2] - 1, c[2] + 1) : 0;
    for (Index cz = z0; cz <= z1; ++cz)
      for (Index cy = std::max<Index>(0, c[1] - 1); cy <= std::min<Index>(dims[1] - 1, c[1] + 1);
           ++cy)
        for (Index cx = std::max<Index>(0, c[0] - 1); cx <= std::min<Index>(dims[0] - 1, c[0] + 1);
             ++cx) {
          const Index cell = cx + dims[0] * (cy + dims[1] * cz);
          for (Index s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
            const Index j = sorted_[static_cast<size_t>(s)];
            if (j == i) continue;
            const Real r2 = (x[static_cast<size_t>(j)] - p).squaredNorm();
            if (r2 < r2max) f(j, r2);
          }
        }
  };
  // One visit per particle: each thread fills its own buffers for a contiguous block of rows,
  // and the blocks are concatenated in order (the same list for any thread count).
  const int nt = n >= par::kParallelMin ? par::max_threads() : 1;
  if (static_cast<int>(buf_index_.size()) < nt) {
    buf_index_.resize(static_cast<size_t>(nt));
    buf_r2_.resize(static_cast<size_t>(nt));
  }
#pragma omp parallel num_threads(nt) if (nt > 1)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num(), nth = omp_get_num_threads();
#else
    const int t = 0, nth = 1;
#endif
    const Index chunk = (n + nth - 1) / nth;
    const Index b0 = std::min<Index>(n, chunk * t), b1 = std::min<Index>(n, b0 + chunk);
    auto& bi = buf_index_[static_cast<size_t>(t)];
    auto& br = buf_r2_[static_cast<size_t>(t)];
    bi.clear();
    br.clear();
    for (Index i = b0; i < b1; ++i) {
      visit(i, [&](Index j, Real r2) {
        bi.push_back(j);
        br.push_back(r2);
      });
      out.offset[static_cast<size_t>(i) + 1] = static_cast<Index>(bi.size());
    }
#pragma omp barrier
#pragma omp single
    {
      // Turn the per-block counts into global offsets.
      Index base = 0;
      for (int q = 0; q < nth; ++q) {
        const Index q0 = std::min<Index>(n, chunk * q), q1 = std::min<Index>(n, q0 + chunk);
        for (Index i = q0; i < q1; ++i) out.offset[static_cast<size_t>(i) + 1] += base;
        base += static_cast<Index>(buf_index_[static_cast<size_t>(q)].size());
      }
      out.index.resize(static_cast<size_t>(base));
      out.r2.resize(static_cast<size_t>(base));
    }
    const Index start = out.offset[static_cast<size_t>(b0)];
    std::copy(bi.begin(), bi.end(), out.index.begin() + start);
    std::copy(br.begin(), br.end(), out.r2.begin() + start);
  }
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
template NeighborList brute_force_neighbors<2>(const std::vector<Vec<2>>&, Real);
template NeighborList brute_force_neighbors<3>(const std::vector<Vec<3>>&, Real);

}  // namespace talus
