#include "talus/kernel/weight.hpp"

#include <cmath>

namespace talus::kernel {

template <int D>
Reference lattice_reference(Real l0, Real re) {
  const int m = static_cast<int>(std::ceil(re / l0)) + 1;
  Reference ref;
  Real sum_w = 0.0, sum_r2w = 0.0;
  const int kz = (D == 3) ? m : 0;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -kz; k <= kz; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const Real r2 = l0 * l0 * static_cast<Real>(i * i + j * j + k * k);
        const Real w = weight_r2(r2, re * re);
        if (r2 < re * re) ++ref.count;
        sum_w += w;
        sum_r2w += r2 * w;
      }
  ref.n0 = sum_w;
  ref.lambda = sum_r2w / sum_w;
  return ref;
}

Reference lattice_reference_classic_2d(Real l0, Real re) {
  const int m = static_cast<int>(std::ceil(re / l0)) + 1;
  Reference ref;
  Real sum_w = 0.0, sum_r2w = 0.0;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j) {
      if (i == 0 && j == 0) continue;
      const Real r = l0 * std::sqrt(static_cast<Real>(i * i + j * j));
      if (r >= re) continue;
      const Real w = re / r - 1.0;
      ++ref.count;
      sum_w += w;
      sum_r2w += r * r * w;
    }
  ref.n0 = sum_w;
  ref.lambda = sum_r2w / sum_w;
  return ref;
}

template Reference lattice_reference<2>(Real, Real);
template Reference lattice_reference<3>(Real, Real);

}  // namespace talus::kernel
