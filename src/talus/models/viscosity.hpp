#pragma once
// Explicit viscous acceleration (Koshizuka & Oka 1996):
//   a_i = nu_i <lap u>_i            over every neighbour: wall and dummy velocities enter the
//                                   Laplacian (no-slip walls); nu_i the material's kinematic
//                                   viscosity (fluids only);
//       + nu_s <lap u>_i|moving     the case's stabilising viscosity (method 10.1; 0 by default),
//                                   over moving neighbours only, so that it damps particle-scale
//                                   noise inside the material without adding wall drag.
#include <vector>

#include "talus/config/case.hpp"
#include "talus/operators/mps.hpp"

namespace talus::models {

template <int D>
struct Viscosity {
  static constexpr const char* name = "viscosity (MPS Laplacian)";
  // Adds the acceleration to acc[i] for each i of `moving` (the fluid and solid particles: the
  // others get none; a list rather than a test of every particle's kind, so that the threads'
  // blocks hold equal shares of the work).
  static void add(const ops::Support<D>& s, const std::vector<config::Kind>& kind,
                  const std::vector<Index>& moving, const std::vector<Vec<D>>& u,
                  const std::vector<Real>& nu, Real nu_stab, std::vector<Vec<D>>& acc);
};

}  // namespace talus::models
