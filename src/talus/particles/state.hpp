#pragma once
// Everything a run needs to continue bit for bit: the particles, the clock, the solver's
// history and the driver's counters. Written to and read from checkpoints by io/checkpoint.
#include <cstdint>
#include <vector>

#include "talus/particles/particle_set.hpp"

namespace talus {

template <int D>
struct SimState {
  ParticleSet<D> particles;
  double time = 0.0;  // s
  double dt = 0.0;    // s, the next step's dt
  long steps = 0;
  long lost = 0;                                         // particles removed so far
  std::vector<Vec<D>> u_prev, accel_prev, pressure_acc;  // solver history (may be empty)
  std::vector<double> driver;  // the run driver's own counters (frames written, ...)
  // Friction warm start: last step's pair forces (N/m^3), keyed by the two particle ids.
  std::vector<std::uint64_t> friction_keys;
  std::vector<Vec<D>> friction_forces;
  // Where the last step searched its neighbours (x*): the next step starts from that list
  // (numerics.neighbor_reuse_weight), searched again here on a restore. Empty: none to reuse.
  std::vector<Vec<D>> x_listed;
};

}  // namespace talus
