#pragma once
// Sparse matrix in compressed rows: the PPE matrix, and the operators and transfer matrices of the
// algebraic multigrid hierarchy (amg.hpp).
#include <vector>

#include "talus/core/types.hpp"

namespace talus::pressure {

struct CsrMatrix {
  Index n = 0;                // rows
  std::vector<Index> offset;  // n + 1
  std::vector<Index> col;
  std::vector<Real> val;
  std::vector<Real> diag;  // A_ii, kept apart for the preconditioner (square matrices only)
  // Optional (empty, or n entries): the position of A_ii in each row, set by a writer that lays
  // every row out as its entries left of the diagonal, the diagonal, those right of it (the layout
  // the multigrid's sweeps read in place), so that the sweeps need not check the layout again.
  std::vector<Index> diag_pos;

  // y = A x; y is resized to n.
  void multiply(const std::vector<Real>& x, std::vector<Real>& y) const;
};

}  // namespace talus::pressure
