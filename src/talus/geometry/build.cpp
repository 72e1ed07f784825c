#include "talus/geometry/build.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>

#include "talus/core/error.hpp"

namespace talus::geometry {

namespace {
int cells(double a, double b, double l0) {
  return static_cast<int>(std::lround((b - a) / l0));
}

double block_count(const config::Case& c, const config::Block& b) {
  double n = 1.0;
  for (int k = 0; k < c.dimension; ++k)
    n *= std::max(0.0, std::round((b.max[k] - b.min[k]) / c.l0));
  return n;
}

double tank_count(const config::Case& c) {
  const int d = c.dimension;
  double total = 0.0;
  for (const auto& t : c.tanks) {
    const double layers = t.wall_layers + t.dummy_layers;
    double outer = 1.0, inner = 1.0;
    for (int k = 0; k < d; ++k) {
      const double m = std::max(0.0, std::round((t.max[k] - t.min[k]) / c.l0));
      inner *= m;
      outer *= m + (k == d - 1 ? layers : 2 * layers);
    }
    total += outer - inner;
  }
  return total;
}
}  // namespace

double count_particles(const config::Case& c) {
  double total = tank_count(c);
  for (const auto& b : c.blocks) total += block_count(c, b);
  return total;
}

std::vector<std::array<std::int64_t, 2>> block_id_ranges(const config::Case& c) {
  std::vector<std::array<std::int64_t, 2>> out;
  auto first = static_cast<std::int64_t>(tank_count(c));
  for (const auto& b : c.blocks) {
    const auto last = first + static_cast<std::int64_t>(block_count(c, b));
    out.push_back({first, last});
    first = last;
  }
  return out;
}

template <int D>
ParticleSet<D> build_particles(const config::Case& c) {
  const double count = count_particles(c);
  if (count > kMaxParticles)
    throw CaseError(fmt::format(
        "{}: the case would make {:.3g} particles (particle_spacing {} m), more than the limit "
        "of {:.0e}: check particle_spacing and the sizes of the blocks and tanks",
        c.source_file, count, c.l0, kMaxParticles));
  ParticleSet<D> ps;
  const double l0 = c.l0;
  std::int64_t next_id = 0;
  for (const auto& t : c.tanks) {
    const int mat = config::material_index(c, t.material);
    const int layers = t.wall_layers + t.dummy_layers;
    std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};  // site index range, inner box is [0, n)
    std::array<int, 3> inner{1, 1, 1};
    for (int d = 0; d < D; ++d) {
      inner[d] = cells(t.min[d], t.max[d], l0);
      lo[d] = -layers;
      hi[d] = inner[d] + layers;
    }
    hi[D - 1] = inner[D - 1];  // open top
    const int kz0 = D == 3 ? lo[2] : 0, kz1 = D == 3 ? hi[2] : 1;
    for (int k = kz0; k < kz1; ++k)
      for (int j = lo[1]; j < hi[1]; ++j)
        for (int i = lo[0]; i < hi[0]; ++i) {
          const std::array<int, 3> s{i, j, k};
          int depth = -1;  // layers outside the inner box; -1 = inside
          for (int d = 0; d < D; ++d) {
            if (s[d] < 0) depth = std::max(depth, -s[d] - 1);
            if (s[d] >= inner[d]) depth = std::max(depth, s[d] - inner[d]);
          }
          if (depth < 0) continue;
          Vec<D> x;
          for (int d = 0; d < D; ++d) x[d] = t.min[d] + (s[d] + 0.5) * l0;
          ps.add(x, depth < t.wall_layers ? Kind::Wall : Kind::Dummy, mat, next_id++);
        }
  }
  for (size_t bi = 0; bi < c.blocks.size(); ++bi) {
    const auto& b = c.blocks[bi];
    const int mat = config::material_index(c, b.material);
    // Jitter: each coordinate offset by a uniform random amount in [-jitter, jitter) l0, from a
    // fixed seed per block (the same layout on every run and machine).
    std::mt19937_64 rng(0x5EEDULL + bi);
    auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1.0; };
    const Kind kind = c.materials[static_cast<size_t>(mat)].kind;
    std::array<int, 3> m{1, 1, 1};
    for (int d = 0; d < D; ++d) m[d] = cells(b.min[d], b.max[d], l0);
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j)
        for (int i = 0; i < m[0]; ++i) {
          const std::array<int, 3> s{i, j, k};
          Vec<D> x;
          for (int d = 0; d < D; ++d) x[d] = b.min[d] + (s[d] + 0.5) * l0;
          if (b.jitter > 0.0)
            for (int d = 0; d < D; ++d) x[d] += b.jitter * l0 * uniform();
          ps.add(x, kind, mat, next_id++);
        }
  }
  return ps;
}

template ParticleSet<2> build_particles<2>(const config::Case&);
template ParticleSet<3> build_particles<3>(const config::Case&);

}  // namespace talus::geometry
