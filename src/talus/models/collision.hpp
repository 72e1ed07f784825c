#pragma once
// Collision model (Koshizuka & Oka style, method 5 step 4): a pair closer than alpha_c l0 that is
// approaching exchanges an impulse along the line of centres with restitution e:
//   du_i = -(1 + e) m_j/(m_i + m_j) ((u_i - u_j) . n) n,   n = r_ij/|r_ij|,
// wall and dummy particles have infinite mass. Evaluated in gather form from the velocities at
// the start of the phase, so the result does not depend on the loop order; positions move by
// dt du_i.
// A pair inside alpha_c l0 that is not approaching is left alone by that impulse, so two solid
// particles that friction holds together can rest on top of each other (their pressure is 0 at
// the free surface) until a pressure between them throws them apart. With separation s > 0 every
// pair inside alpha_c l0 is also moved apart by the share s of its overlap, positions only:
//   dx_i = -s m_j/(m_i + m_j) (alpha_c l0 - |r_ij|) n   (the whole share against a wall).
#include <cstdint>
#include <vector>

#include "talus/config/case.hpp"
#include "talus/neighbors/neighbor_list.hpp"

namespace talus::models {

struct CollisionParams {
  Real distance = 0.5;     // -, alpha_c (times l0)
  Real restitution = 0.2;  // -
  Real separation = 0.0;   // -, share of the overlap undone per step (0: none)
};

template <int D>
struct Collision {
  static constexpr const char* name = "collision";
  // Storage kept between calls by the caller (a step allocates nothing once it is warm).
  struct Scratch {
    std::vector<Vec<D>> du, dx;
    std::vector<std::uint8_t> hit;
  };
  // Acts on the particles of `moving` (the fluid and solid ones, listed as for the viscosity);
  // returns the number of particles whose velocity or position (separation) was changed.
  static Index apply(const NeighborList& nl, const std::vector<config::Kind>& kind,
                     const std::vector<Index>& moving, const std::vector<Real>& rho, Real l0,
                     const CollisionParams& par, Real dt, std::vector<Vec<D>>& x,
                     std::vector<Vec<D>>& u, Scratch& ws);
};

}  // namespace talus::models
