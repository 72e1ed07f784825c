#pragma once
// Weight function of Kim, Yu & Ahn (2018), eq. 4:
//   w(r) = (1 - r/re)^3 (1 + r/re)^3 = (1 - (r/re)^2)^3  for r < re, else 0.
// It is bounded (w(0) = 1), unlike the classic MPS kernel re/r - 1.
#include "talus/core/types.hpp"

namespace talus::kernel {

// w from the squared distance and 1 / re^2: no square root and no division (a loop over pairs
// takes the reciprocal once, ops::Support). Every weight is this expression, the reference
// values of the initial lattice too.
inline Real weight_r2(Real r2, Real re2, Real inv_re2) {
  if (r2 >= re2) return 0.0;
  // r2 < re2 keeps the rounded r2 * inv_re2 at or below 1 (inv_re2 is 1 / re2 to half an ulp, r2
  // at least an ulp below re2), so s is never negative: at worst 0, within an ulp of re.
  const Real s = 1.0 - r2 * inv_re2;
  return s * s * s;
}
inline Real weight_r2(Real r2, Real re2) {
  return weight_r2(r2, re2, 1.0 / re2);
}

// The largest weight a pair can have that was at least re apart before its two particles moved
// by at most d each: it is then at least re - 2 d apart, and w(re - 2 d) = (4 d/re - 4 d^2/re^2)^3
// is below (4 d / re)^3. (The bound for a list kept from positions the particles have since
// left by at most d: what the pairs it lacks can weigh.)
inline Real weight_bound_after_move(Real d, Real re) {
  const Real b = 4.0 * d / re;
  return b * b * b;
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
