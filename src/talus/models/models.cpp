#include "talus/core/parallel.hpp"
#include "talus/models/collision.hpp"
#include "talus/models/viscosity.hpp"

namespace talus::models {

using config::Kind;

template <int D>
void Viscosity<D>::add(const ops::Support<D>& s, const std::vector<Kind>& kind,
                       const std::vector<Index>& moving, const std::vector<Vec<D>>& u,
                       const std::vector<Real>& nu, Real nu_stab, std::vector<Vec<D>>& acc) {
  const Real a = 2.0 * D / (s.lambda * s.n0);
  par::for_each(static_cast<Index>(moving.size()), [&](Index m) {
    const Index i = moving[static_cast<size_t>(m)];
    if (nu[i] <= 0.0 && nu_stab <= 0.0) return;
    Vec<D> all = Vec<D>::Zero(), mov = Vec<D>::Zero();
    for (Index k = s.nl.begin(i); k < s.nl.end(i); ++k) {
      const Index j = s.nl.index[k];
      const Vec<D> t = (u[j] - u[i]) * s.w(k);
      all += t;
      if (kind[j] == Kind::Fluid || kind[j] == Kind::Solid) mov += t;
    }
    acc[i] += a * (nu[i] * all + nu_stab * mov);
  });
}

template <int D>
Index Collision<D>::apply(const NeighborList& nl, const std::vector<Kind>& kind,
                          const std::vector<Index>& moving, const std::vector<Real>& rho, Real l0,
                          const CollisionParams& par, Real dt, std::vector<Vec<D>>& x,
                          std::vector<Vec<D>>& u, Scratch& ws) {
  const Index m = static_cast<Index>(moving.size());
  const Real dist = par.distance * l0, d2 = par.distance * par.distance * l0 * l0;
  const bool separate = par.separation > 0.0;
  ws.du.resize(static_cast<size_t>(m));  // entry k for particle moving[k], every one written
  ws.dx.resize(static_cast<size_t>(m));
  ws.hit.resize(static_cast<size_t>(m));
  par::for_each(m, [&](Index q) {
    const Index i = moving[static_cast<size_t>(q)];
    Vec<D> du = Vec<D>::Zero(), dx = Vec<D>::Zero();
    std::uint8_t hit = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      if (nl.r2[k] >= d2) continue;
      const Index j = nl.index[k];
      const Real r = std::sqrt(nl.r2[k]);
      const Vec<D> nrm = (x[j] - x[i]) / r;
      const bool j_fixed = kind[j] == Kind::Wall || kind[j] == Kind::Dummy;
      const Real share = j_fixed ? 1.0 : rho[j] / (rho[i] + rho[j]);
      if (separate) {
        dx -= par.separation * share * (dist - r) * nrm;
        hit = 1;
      }
      const Real vn = (u[i] - u[j]).dot(nrm);
      if (vn <= 0.0) continue;  // separating
      du -= (1.0 + par.restitution) * share * vn * nrm;
      hit = 1;
    }
    ws.du[static_cast<size_t>(q)] = du;
    ws.dx[static_cast<size_t>(q)] = dx;
    ws.hit[static_cast<size_t>(q)] = hit;
  });
  // Applied once every velocity has been read (a count of 0/1 summed in floating point is exact).
  const Real changed = par::sum(m, [&](Index q) {
    if (!ws.hit[static_cast<size_t>(q)]) return 0.0;
    const Index i = moving[static_cast<size_t>(q)];
    u[i] += ws.du[static_cast<size_t>(q)];
    x[i] += dt * ws.du[static_cast<size_t>(q)] + ws.dx[static_cast<size_t>(q)];
    return 1.0;
  });
  return static_cast<Index>(changed);
}

template struct Viscosity<2>;
template struct Viscosity<3>;
template struct Collision<2>;
template struct Collision<3>;

}  // namespace talus::models
