#pragma once
// Small helpers for unit tests: lattices of particles.
#include <random>
#include <vector>

#include "talus/core/types.hpp"

namespace talus::test {

// A full lattice of m^D sites of spacing l0 starting at the origin (site centres at i l0).
template <int D>
std::vector<Vec<D>> lattice(int m, Real l0) {
  std::vector<Vec<D>> x;
  const int mz = D == 3 ? m : 1;
  for (int k = 0; k < mz; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        Vec<D> p;
        p[0] = i * l0;
        p[1] = j * l0;
        if constexpr (D == 3) p[2] = k * l0;
        x.push_back(p);
      }
  return x;
}

template <int D>
std::vector<Vec<D>> random_points(int n, Real size, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> u(0.0, size);
  std::vector<Vec<D>> x(static_cast<size_t>(n));
  for (auto& p : x)
    for (int d = 0; d < D; ++d) p[d] = u(gen);
  return x;
}

}  // namespace talus::test
