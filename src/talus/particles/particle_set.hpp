#pragma once
// Struct of arrays: one vector per field. Loops index these directly.
#include <vector>

#include "talus/config/case.hpp"
#include "talus/core/types.hpp"

namespace talus {

using config::Kind;

inline bool is_moving(Kind k) {
  return k == Kind::Fluid || k == Kind::Solid;
}

template <int D>
struct ParticleSet {
  std::vector<Vec<D>> x;  // m, position
  std::vector<Vec<D>> u;  // m/s, velocity
  std::vector<Real> p;    // Pa, gauge pressure
  std::vector<Real> n;    // -, particle number density (last computed)
  std::vector<Kind> kind;
  std::vector<std::int16_t> material;  // index into Case::materials
  std::vector<std::uint8_t> surface;   // 1: free-surface (Dirichlet) particle
  std::vector<std::int64_t> id;        // stable identity from the initial layout

  Index size() const { return static_cast<Index>(x.size()); }

  void add(const Vec<D>& pos, Kind k, int mat, std::int64_t ident) {
    x.push_back(pos);
    u.push_back(Vec<D>::Zero());
    p.push_back(0.0);
    n.push_back(0.0);
    kind.push_back(k);
    material.push_back(static_cast<std::int16_t>(mat));
    surface.push_back(0);
    id.push_back(ident);
  }

  // Keep only particles with keep[i] true, in order.
  void compact(const std::vector<char>& keep) {
    Index w = 0;
    for (Index i = 0; i < size(); ++i) {
      if (!keep[static_cast<size_t>(i)]) continue;
      x[w] = x[i];
      u[w] = u[i];
      p[w] = p[i];
      n[w] = n[i];
      kind[w] = kind[i];
      material[w] = material[i];
      surface[w] = surface[i];
      id[w] = id[i];
      ++w;
    }
    x.resize(w);
    u.resize(w);
    p.resize(w);
    n.resize(w);
    kind.resize(w);
    material.resize(w);
    surface.resize(w);
    id.resize(w);
  }
};

}  // namespace talus
