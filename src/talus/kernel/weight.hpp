#pragma once
// Weight function of Kim, Yu & Ahn (2018), eq. 4:
//   w(r) = (1 - r/re)^3 (1 + r/re)^3 = (1 - (r/re)^2)^3  for r < re, else 0.
// It is bounded (w(0) = 1), unlike the classic MPS kernel re/r - 1.
#include "talus/core/types.hpp"

namespace talus::kernel {

// w from the squared distance (no square root needed).
inline Real weight_r2(Real r2, Real re2) {
  if (r2 >= re2) return 0.0;
  const Real s = 1.0 - r2 / re2;
  return s * s * s;
}

inline Real weight(Real r, Real re) {
  return weight_r2(r * r, re * re);
}

// Reference values on the full initial lattice of spacing l0 (sum over lattice sites within re,
// centre excluded): n0 = sum w, lambda = sum r^2 w / sum w, N0 = number of sites (method 3).
struct Reference {
  Real n0 = 0.0;
  Real lambda = 0.0;  // m^2
  int count = 0;      // N0
};

template <int D>
Reference lattice_reference(Real l0, Real re);

// The same for the classic kernel re/r - 1 (regression value only).
Reference lattice_reference_classic_2d(Real l0, Real re);

}  // namespace talus::kernel
