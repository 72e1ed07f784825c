#pragma once
// Basic numeric types. Dimension D (2 or 3) is a compile-time parameter everywhere.
#include <Eigen/Core>
#include <Eigen/LU>
#include <cstdint>

namespace talus {

using Real = double;
using Index = std::int32_t;

template <int D>
using Vec = Eigen::Matrix<Real, D, 1>;
template <int D>
using Mat = Eigen::Matrix<Real, D, D>;

}  // namespace talus
