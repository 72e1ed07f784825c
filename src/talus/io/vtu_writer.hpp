#pragma once
// ParaView output of one particle frame: XML VTK UnstructuredGrid, binary appended raw data.
//
// Layout (stable; scripts/talus_output.py reads it):
//   FieldData  TimeValue (Float64, 1 value, s)
//   Points     Float64 x 3 (z = 0 in 2D), m
//   Cells      one VTK_VERTEX per particle
//   PointData  id (Int64), kind (UInt8: 0 fluid, 1 solid, 2 wall, 3 dummy), material (Int16,
//              index into the case's materials), velocity (Float64 x 3, m/s), pressure
//              (Float64, Pa, gauge: 0 at the free surface), number_density (Float64, -),
//              free_surface (UInt8, 1 on Dirichlet surface particles), then the extra scalars
//              (Float64) in the order given.
// Each appended block is a UInt64 byte count followed by the raw native-endian values; the
// offset attribute of each DataArray counts bytes from the byte after the '_' marker.
#include <string>
#include <utility>
#include <vector>

#include "talus/particles/particle_set.hpp"

namespace talus::io {

// A named per-particle scalar indexed like the ParticleSet (size ps.size(), also with a subset).
using ExtraScalars = std::vector<std::pair<std::string, const std::vector<double>*>>;

// Writes `ps` at simulated time `time` (s) to `path` atomically (write_file_atomic). With
// `subset`, only those particle indices are written, in that order. Throws std::logic_error
// for an out-of-range subset index, a null or wrongly sized extra scalar, or a duplicate or
// empty array name; talus::IoError when the file cannot be written.
template <int D>
void write_vtu(const std::string& path, const ParticleSet<D>& ps, double time,
               const std::vector<Index>* subset = nullptr, const ExtraScalars& extra_scalars = {});

// The bytes write_vtu would write (for tests and for writers that batch their output).
template <int D>
std::string vtu_bytes(const ParticleSet<D>& ps, double time,
                      const std::vector<Index>* subset = nullptr,
                      const ExtraScalars& extra_scalars = {});

extern template void write_vtu<2>(const std::string&, const ParticleSet<2>&, double,
                                  const std::vector<Index>*, const ExtraScalars&);
extern template void write_vtu<3>(const std::string&, const ParticleSet<3>&, double,
                                  const std::vector<Index>*, const ExtraScalars&);
extern template std::string vtu_bytes<2>(const ParticleSet<2>&, double, const std::vector<Index>*,
                                         const ExtraScalars&);
extern template std::string vtu_bytes<3>(const ParticleSet<3>&, double, const std::vector<Index>*,
                                         const ExtraScalars&);

}  // namespace talus::io
