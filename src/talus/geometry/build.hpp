#pragma once
// Particles of a case: blocks of moving material on the lattice, tanks of wall + dummy layers.
#include <array>
#include <cstdint>
#include <vector>

#include "talus/config/case.hpp"
#include "talus/particles/particle_set.hpp"

namespace talus::geometry {

// Block: particle centres at min + (i + 1/2) l0 along every axis, i = 0 .. round((max-min)/l0)-1.
// Tank: lattice sites outside the inner box [min, max], within wall_layers + dummy_layers of it,
// below the open top (the top is the max face of the last axis: y in 2D, z in 3D). A site's layer
// is how many spacings it lies outside the box (the largest over the axes); layers 0 ..
// wall_layers-1 are wall particles, the rest dummies.
// Throws CaseError when the case would make more than this many particles (about 10 GB): a
// mistyped spacing should fail at once, not fill the memory.
inline constexpr double kMaxParticles = 5.0e7;

// Number of particles the case makes (blocks and tanks), computed without building them.
double count_particles(const config::Case& c);

template <int D>
ParticleSet<D> build_particles(const config::Case& c);

// Ids [first, last) of the particles of each block, as build_particles numbers them (tanks
// first, then the blocks in order).
std::vector<std::array<std::int64_t, 2>> block_id_ranges(const config::Case& c);

}  // namespace talus::geometry
