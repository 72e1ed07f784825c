#pragma once
// Neighbour list in compressed rows, built from a uniform cell grid (cell size = search radius)
// with a counting sort. Row i lists every j != i with |x_j - x_i| < radius, in a deterministic
// order (cell by cell, then by particle index), and the squared distance of the pair.
#include <cstddef>
#include <vector>

#include "talus/core/types.hpp"

namespace talus {

struct NeighborList {
  std::vector<Index> offset;  // size N + 1
  std::vector<Index> index;   // neighbour j
  std::vector<Real> r2;       // |x_j - x_i|^2, m^2

  Index rows() const { return offset.empty() ? 0 : static_cast<Index>(offset.size()) - 1; }
  Index begin(Index i) const { return offset[static_cast<size_t>(i)]; }
  Index end(Index i) const { return offset[static_cast<size_t>(i) + 1]; }
  Index count(Index i) const { return end(i) - begin(i); }
  size_t pairs() const { return index.size(); }
};

// Reusable builder: keeps its buffers between calls so a rebuild allocates nothing once warm.
template <int D>
class NeighborSearch {
 public:
  void build(const std::vector<Vec<D>>& x, Real radius, NeighborList& out);
  // Since the last build: the largest distance any particle has moved to positions x (the same
  // particles, in the same order), m; infinity when a position is not finite or x holds another
  // number of particles.
  Real largest_displacement(const std::vector<Vec<D>>& x) const;
  // The positions of the last build, in particle order (empty before the first).
  std::vector<Vec<D>> built_positions() const;

 private:
  std::vector<Index> cell_of_;                 // cell of each particle
  std::vector<Index> cell_start_;              // counting-sort offsets, size cells + 1
  std::vector<Index> sorted_;                  // particle indices ordered by cell
  std::vector<Vec<D>> xs_;                     // their positions, in the same order
  std::vector<std::vector<Index>> buf_index_;  // per-thread rows under construction
  std::vector<std::vector<Real>> buf_r2_;
  std::vector<size_t> buf_used_;
  std::vector<std::vector<Index>> cursor_;  // per-thread counts, then cursors, per cell (threads)
  std::vector<Index> part_;                 // per-thread sums between the phases of a build
};

// The squared distance of every pair of nl taken again at positions x (the same particles as the
// list's); the rows keep their pairs, also those now beyond the radius the list was built with.
template <int D>
void refresh_distances(NeighborList& nl, const std::vector<Vec<D>>& x);

// O(N^2) reference, for tests only.
template <int D>
NeighborList brute_force_neighbors(const std::vector<Vec<D>>& x, Real radius);

}  // namespace talus
