#include "talus/models/friction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "talus/core/parallel.hpp"

namespace talus::models {

using config::Kind;

namespace {
inline bool takes_friction(Kind k) {
  return k == Kind::Solid || k == Kind::Wall;
}

// An orthonormal frame: up (against gravity) and D-1 lateral axes.
template <int D>
std::array<Vec<D>, D> frame(const Vec<D>& gravity) {
  std::array<Vec<D>, D> f;
  const Real g = gravity.norm();
  f[D - 1] = g > 0 ? Vec<D>(-gravity / g) : Vec<D>::Unit(D - 1);
  // Gram-Schmidt from the coordinate axes.
  int k = 0;
  for (int a = 0; a < D && k < D - 1; ++a) {
    Vec<D> e = Vec<D>::Unit(a);
    for (int b = 0; b < k; ++b) e -= e.dot(f[b]) * f[b];
    e -= e.dot(f[D - 1]) * f[D - 1];
    if (e.norm() < 0.3) continue;
    f[k++] = e.normalized();
  }
  return f;
}
}  // namespace

template <int D>
void Friction<D>::overburden(const std::vector<Vec<D>>& x, const std::vector<Kind>& kind,
                             const std::vector<Real>& rho, const Vec<D>& gravity,
                             const FrictionParams& par, std::vector<Real>& p_h) {
  const Index n = static_cast<Index>(x.size());
  p_h.assign(static_cast<size_t>(n), 0.0);
  const auto f = frame<D>(gravity);
  const Real g = gravity.norm();
  const Real l0 = par.l0;
  std::vector<Index> idx;
  for (Index i = 0; i < n; ++i)
    if (takes_friction(kind[i])) idx.push_back(i);
  if (idx.empty()) return;
  std::vector<Real> h(static_cast<size_t>(n));
  for (Index i : idx) h[i] = x[i].dot(f[D - 1]);
  // Top-down; equal heights (within 1e-6 l0) read before any of them deposits.
  std::sort(idx.begin(), idx.end(),
            [&](Index a, Index b) { return h[a] != h[b] ? h[a] > h[b] : a < b; });
  // Lateral coordinates relative to the first particle, in units of l0: the grid is aligned
  // with the lattice, so a lattice column maps onto one grid line.
  const Vec<D> x0 = x[idx.front()];
  auto lateral = [&](Index i, int a) { return (x[i] - x0).dot(f[a]) / l0; };
  using Key = long long;
  auto key = [](long long a, long long b) { return a * 4000037LL + b; };
  std::unordered_map<Key, Real> grid;  // accumulated weight at lateral grid nodes (or columns)
  grid.reserve(idx.size());
  const bool hat = par.options.strip == config::Strip::Hat;
  const Real a_half = par.options.strip_half_width;

  // read(i): weight above i; deposit(i): add i's weight rho g.
  auto visit = [&](Index i, bool deposit, Real value) -> Real {
    Real s[2] = {lateral(i, 0), D == 3 ? lateral(i, 1) : 0.0};
    Real acc = 0.0;
    if (hat) {
      // Cloud-in-cell on nodes spaced l0: linear weights, a partition of unity.
      const long long b0 = static_cast<long long>(std::floor(s[0]));
      const long long b1 = D == 3 ? static_cast<long long>(std::floor(s[1])) : 0;
      const Real t0 = s[0] - b0, t1 = D == 3 ? s[1] - b1 : 0.0;
      for (int da = 0; da < 2; ++da)
        for (int db = 0; db < (D == 3 ? 2 : 1); ++db) {
          Real w = (da ? t0 : 1 - t0);
          if (D == 3) w *= (db ? t1 : 1 - t1);
          if (w == 0.0) continue;
          const Key k = key(b0 + da, b1 + db);
          if (deposit)
            grid[k] += w * value;
          else if (auto it = grid.find(k); it != grid.end())
            acc += w * it->second;
        }
    } else {
      // Sharp strip |dx| < a l0 (paper): particles are binned into columns of width l0 by their
      // rounded lateral coordinate and counted when they lie within a l0 of that column's line;
      // exact on a lattice (where a = 0.65 selects exactly one column).
      const long long b0 = std::llround(s[0]);
      const long long b1 = D == 3 ? std::llround(s[1]) : 0;
      const Real d0 = s[0] - b0, d1 = s[1] - b1;
      if (std::sqrt(d0 * d0 + d1 * d1) >= a_half) return 0.0;
      const Key k = key(b0, b1);
      if (deposit)
        grid[k] += value;
      else if (auto it = grid.find(k); it != grid.end())
        acc = it->second;
    }
    return acc;
  };
  size_t a = 0;
  while (a < idx.size()) {
    size_t b = a;
    while (b < idx.size() && h[idx[a]] - h[idx[b]] < 1e-6 * l0) ++b;
    for (size_t k = a; k < b; ++k) p_h[idx[k]] = visit(idx[k], false, 0.0);
    for (size_t k = a; k < b; ++k)
      if (kind[idx[k]] == Kind::Solid) visit(idx[k], true, rho[idx[k]] * g);
    a = b;
  }
}

template <int D>
FrictionReport Friction<D>::apply(const NeighborList& nl, const std::vector<Kind>& kind,
                                  const std::vector<Real>& rho, const std::vector<Real>& mu,
                                  const std::vector<Real>& p_h, const std::vector<Vec<D>>* acc,
                                  const std::vector<Vec<D>>* pressure_acc, const Vec<D>& gravity,
                                  const FrictionParams& par, Real dt, std::vector<Vec<D>>& x,
                                  std::vector<Vec<D>>& u, const std::vector<Real>* pressure,
                                  const std::vector<std::int64_t>* ids) {
  FrictionReport rep;
  const Index n = static_cast<Index>(x.size());
  const Real g = gravity.norm();
  const Vec<D> up = g > 0 ? Vec<D>(-gravity / g) : Vec<D>::Unit(D - 1);
  const Real flat = 1e-6;  // |sin(theta)| below this: a horizontal pair, carries no weight
  // Only contacts (pairs closer than contact_distance l0) carry weight: a particle's load goes
  // to its nearest supports, not also to the particles two rows down, which would count the
  // weight of a row twice (once through the row below it, once directly).
  const Real contact2 = std::pow(par.options.contact_distance * par.l0, 2);

  const auto mode = par.options.pair_load;
  const bool isotropic = config::loads_every_contact(mode);
  // sin^2(theta) + K cos^2(theta): the share of the stress a contact at theta carries (only
  // the isotropic loads use it).
  const Real K = par.options.lateral_load;
  auto lateral = [K](Real sn) { return K == 1.0 ? Real(1) : sn * sn + K * (1 - sn * sn); };
  // S_i: sum of sin^2(theta) (sin(theta) times that share for the isotropic loads) over the
  // solid/wall contacts below solid particle i.
  support_.assign(static_cast<size_t>(n), 0.0);
  par::for_each(n, [&](Index i) {
    if (kind[i] != Kind::Solid) return;
    Real s = 0.0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.index[k];
      if (!takes_friction(kind[j]) || nl.r2[k] >= contact2) continue;
      const Vec<D> r = x[j] - x[i];
      const Real sn = r.dot(up) / std::sqrt(nl.r2[k]);
      if (sn < -flat) s += isotropic ? -sn * lateral(sn) : sn * sn;  // j below i
    }
    support_[i] = s;
  });
  if (isotropic) {
    stress_.assign(static_cast<size_t>(n), 0.0);
    if (mode == config::PairLoad::Pressure) {
      if (!pressure || pressure->size() != static_cast<size_t>(n))
        throw std::logic_error("Friction::apply: pair_load pressure needs the pressure field");
      // S on the lattice: the contacts below a particle of a perfect lattice, gravity along -z.
      Real s_lat = 0.0;
      const int m = static_cast<int>(std::ceil(par.options.contact_distance));
      for (int a = -m; a <= m; ++a)
        for (int b = -m; b <= m; ++b)
          for (int c = (D == 3 ? -m : 0); c <= (D == 3 ? m : 0); ++c) {
            const Real dz = D == 3 ? c : b;
            const Real r2 = a * a + b * b + (D == 3 ? c * c : 0);
            if (dz >= 0 || r2 * par.l0 * par.l0 >= contact2) continue;
            const Real sn = -dz / std::sqrt(r2);
            s_lat += sn * lateral(sn);
          }
      for (Index i = 0; i < n; ++i)
        if (takes_friction(kind[i]))
          stress_[i] = std::max<Real>((*pressure)[i], 0) / (par.l0 * s_lat);
    } else {
      for (Index i = 0; i < n; ++i)
        if (kind[i] == Kind::Solid && support_[i] > 0)
          stress_[i] = (p_h[i] + rho[i] * g) / support_[i];
    }
  }

  pairs_.clear();
  for (Index i = 0; i < n; ++i) {
    if (!takes_friction(kind[i])) continue;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.index[k];
      if (j <= i || !takes_friction(kind[j])) continue;
      if (kind[i] != Kind::Solid && kind[j] != Kind::Solid) continue;
      const Real r = std::sqrt(nl.r2[k]);
      const Vec<D> nij = (x[j] - x[i]) / r;
      const Real sn = nij.dot(up);
      Real load = 0.0;
      const bool contact = nl.r2[k] < contact2;
      if (contact && isotropic) {
        // Solid-solid: the mean of the two. Solid-wall: the solid's stress, and only when the
        // wall particle lies below it (a wall carries the solids resting on it; a solid beside
        // a wall is not pressed onto it by its own weight). With the pressure, the mean.
        const bool both = kind[i] == Kind::Solid && kind[j] == Kind::Solid;
        if (both || mode == config::PairLoad::Pressure) {
          load = 0.5 * (stress_[i] + stress_[j]) * lateral(sn);
        } else {
          const bool wall_below = kind[i] == Kind::Solid ? sn < -flat : sn > flat;
          if (wall_below) load = (kind[i] == Kind::Solid ? stress_[i] : stress_[j]) * lateral(sn);
        }
      } else if (contact && std::abs(sn) > flat) {
        const Index upper = sn > 0 ? j : i;  // the particle carried by this pair
        const Real s = support_[upper];
        if (kind[upper] == Kind::Solid && s > 0) {
          const Real carried = par.options.pair_load == config::PairLoad::Upper
                                   ? p_h[upper] + rho[upper] * g
                                   : 0.5 * (p_h[i] + p_h[j]);
          load = carried * std::abs(sn) / s;
        }
      }
      if (par.options.inertia && acc) {
        const Real press = -(rho[j] * (*acc)[j].dot(nij) - rho[i] * (*acc)[i].dot(nij));
        load += std::max<Real>(0.0, press);
      }
      if (load <= 0.0) continue;
      // Solid-solid: the mean of the two; solid-wall: the wall's coefficient (the wall
      // material's, or the solid's when the wall gives none).
      const Real mu_ij = kind[i] == Kind::Wall   ? mu[i]
                         : kind[j] == Kind::Wall ? mu[j]
                                                 : 0.5 * (mu[i] + mu[j]);
      if (mu_ij <= 0.0) continue;
      Pair p;
      p.i = i;
      p.j = j;
      p.jmax = mu_ij * load * dt;
      p.inv_mi = kind[i] == Kind::Solid ? 1.0 / rho[i] : 0.0;
      p.inv_mj = kind[j] == Kind::Solid ? 1.0 / rho[j] : 0.0;
      p.n = nij;
      p.J = Vec<D>::Zero();
      pairs_.push_back(p);
    }
  }
  rep.pairs = static_cast<Index>(pairs_.size());
  const bool warm = par.options.warm_start && ids && ids->size() == x.size();
  auto pair_key = [&](const Pair& p, bool& flip) {
    const auto a = static_cast<std::uint64_t>((*ids)[p.i]);
    const auto b = static_cast<std::uint64_t>((*ids)[p.j]);
    flip = a > b;
    return flip ? (b << 32) | (a & 0xffffffffULL) : (a << 32) | (b & 0xffffffffULL);
  };
  if (pairs_.empty()) {
    memory_ = {};
    return rep;
  }

  // Velocities the friction acts on: u* (optionally less this step's gravity increment).
  const bool no_g = par.options.stage == config::FrictionStage::PredictedWithoutGravity;
  std::vector<Vec<D>> v(u);
  if (no_g)
    for (Index i = 0; i < n; ++i)
      if (kind[i] == Kind::Solid) v[i] -= dt * gravity;
  if (par.options.stage == config::FrictionStage::PredictedWithPressure && pressure_acc &&
      pressure_acc->size() == v.size())
    for (Index i = 0; i < n; ++i)
      if (kind[i] == Kind::Solid) v[i] += dt * (*pressure_acc)[i];
  const std::vector<Vec<D>> v0 = v;

  // The pairs' keys in ascending order (unique: one pair per two ids), with each pair's place in
  // pairs_ as built: merged with the memory's sorted keys for the warm start, and the order in
  // which the memory is written at the end.
  if (pairs_.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("Friction::apply: more than 2^32 friction pairs");
  keyed_.resize(warm ? pairs_.size() : 0);
  for (size_t q = 0; q < keyed_.size(); ++q) {
    bool flip = false;
    keyed_[q] = {pair_key(pairs_[q], flip), static_cast<std::uint32_t>(q), flip};
  }
  std::sort(keyed_.begin(), keyed_.end(),
            [](const Keyed& a, const Keyed& b) { return a.key < b.key; });

  // Warm start: each pair begins from last step's force (times this dt), its normal part taken
  // out and capped, so a pile at rest needs only the change of its friction, not all of it.
  bool warm_used = false;
  if (warm && !memory_.key.empty()) {
    // The memory's entry of each pair (-1: none), by one merge of the two sorted key lists.
    remembered_.assign(pairs_.size(), -1);
    size_t at = 0;
    for (const Keyed& kq : keyed_) {
      while (at < memory_.key.size() && memory_.key[at] < kq.key) ++at;
      if (at == memory_.key.size()) break;
      if (memory_.key[at] == kq.key)
        remembered_[kq.pair] = 2 * static_cast<std::int64_t>(at) + (kq.flip ? 1 : 0);
    }
    for (size_t q = 0; q < pairs_.size(); ++q) {  // in the order built (the sums into v)
      if (remembered_[q] < 0) continue;
      auto& p = pairs_[q];
      Vec<D> J = memory_.force[static_cast<size_t>(remembered_[q] / 2)] * dt;
      if (remembered_[q] % 2 == 1) J = -J;  // (the memory holds the force on the lower id)
      J -= J.dot(p.n) * p.n;
      const Real len = J.norm();
      if (len > p.jmax) J *= p.jmax / len;
      p.J = J;
      v[p.i] += p.inv_mi * J;
      v[p.j] -= p.inv_mj * J;
      warm_used = true;
    }
  }

  // Pairs in order of height (the lower particle's, along gravity), swept alternately upwards
  // and downwards (symmetric Gauss-Seidel): what the floor holds reaches the top of a pile within
  // one sweep, and what the top carries reaches the floor within the next, whatever the depth.
  const bool by_height = par.options.ordering == config::FrictionOrdering::Height;
  // On threads (from kParallelPairs pairs), the pairs are split into lateral strips, one per
  // thread, cut at quantiles of the pairs' lateral midpoints: a pair whose two particles lie in
  // one strip belongs to it, one that straddles a cut to the boundary group (a few per cent of
  // the pairs). The strips touch no particle in common, so the threads sweep them at once, each
  // in height order, and thread 0 then sweeps the boundary pairs; a downward sweep runs the same
  // order backwards. This is Gauss-Seidel in another order than one thread's, so the result
  // depends on the thread count (as the pressure solve's does). The strips follow
  // par::max_threads(): where the loop gets a team of one (inside another loop, or a
  // par::OneThread scope) one thread sweeps the same strip order, with the same result.
  const int nt = pairs_.size() >= static_cast<size_t>(kParallelPairs) ? par::max_threads() : 1;
  if (nt > 1) {
    group_.resize(pairs_.size());
    const Vec<D> side_axis = frame<D>(gravity)[0];
    std::vector<Real> mid(pairs_.size());
    for (size_t q = 0; q < pairs_.size(); ++q)
      mid[q] = 0.5 * (x[pairs_[q].i] + x[pairs_[q].j]).dot(side_axis);
    std::vector<Real> cuts(static_cast<size_t>(nt) - 1);
    for (int t = 1; t < nt; ++t) {
      auto at = mid.begin() + static_cast<std::ptrdiff_t>(pairs_.size() * t / nt);
      std::nth_element(mid.begin(), at, mid.end());
      cuts[static_cast<size_t>(t) - 1] = *at;
    }
    std::sort(cuts.begin(), cuts.end());
    auto strip = [&](Index i) {
      return static_cast<int>(std::upper_bound(cuts.begin(), cuts.end(), x[i].dot(side_axis)) -
                              cuts.begin());
    };
    for (size_t q = 0; q < pairs_.size(); ++q) {
      const int a = strip(pairs_[q].i), b = strip(pairs_[q].j);
      group_[q] = a == b ? a : nt;
    }
    group_start_.assign(static_cast<size_t>(nt) + 2, 0);
    for (const int g : group_) ++group_start_[static_cast<size_t>(g) + 1];
    for (size_t g = 1; g < group_start_.size(); ++g) group_start_[g] += group_start_[g - 1];
  }
  // place_[q]: where pair q of the built order now is.
  place_.resize(pairs_.size());
  if (by_height || nt > 1) {
    // Sorted by (group, height, place as built): the heights and places side by side, not
    // looked up through an index array.
    height_order_.resize(pairs_.size());
    for (size_t k = 0; k < pairs_.size(); ++k)
      height_order_[k] = {
          by_height ? std::min(x[pairs_[k].i].dot(up), x[pairs_[k].j].dot(up)) : Real{0},
          static_cast<std::uint32_t>(k)};
    std::sort(height_order_.begin(), height_order_.end(), [&](const auto& a, const auto& b) {
      if (nt > 1 && group_[a.second] != group_[b.second])
        return group_[a.second] < group_[b.second];
      return a.first != b.first ? a.first < b.first : a.second < b.second;
    });
    for (size_t k = 0; k < pairs_.size(); ++k)
      place_[height_order_[k].second] = static_cast<std::uint32_t>(k);
    // The pairs moved to their places in pairs_ itself, cycle by cycle (no second array of
    // pairs): dest[q] is where the pair now at q goes.
    dest_.assign(place_.begin(), place_.end());
    for (size_t q = 0; q < pairs_.size(); ++q)
      while (dest_[q] != q) {
        const size_t t = dest_[q];
        std::swap(pairs_[q], pairs_[t]);
        std::swap(dest_[q], dest_[t]);
      }
  } else {
    for (size_t k = 0; k < place_.size(); ++k) place_[k] = static_cast<std::uint32_t>(k);
  }
  // One pass over the pairs [b, e), forwards or backwards; returns the largest squared velocity
  // change, (m/s)^2 (squared norms, so that a pair takes a square root only when its impulse
  // is clamped).
  auto pass = [&](size_t b, size_t e, bool down) {
    Real change2 = 0.0;
    for (size_t q = b; q < e; ++q) {
      auto& p = pairs_[down ? e - 1 - (q - b) : q];
      const Vec<D> rel = v[p.j] - v[p.i];
      const Vec<D> vt = rel - rel.dot(p.n) * p.n;  // relative tangential velocity of j wrt i
      const Real m = p.inv_mi + p.inv_mj;
      // Impulse on i that would stop the sliding: i speeds up along vt, j slows down.
      Vec<D> jn = p.J + vt / m;
      const Real len2 = jn.squaredNorm();
      if (len2 > p.jmax * p.jmax) jn *= p.jmax / std::sqrt(len2);
      const Vec<D> dj = jn - p.J;
      p.J = jn;
      v[p.i] += p.inv_mi * dj;
      v[p.j] -= p.inv_mj * dj;
      change2 = std::max(change2, dj.squaredNorm() * (m * m));
    }
    return change2;
  };
  const Real converged2 = 1e-18;  // every change below 1 nm/s
  // One thread sweeps the groups in their order (strips, then the boundary; backwards down).
  auto serial = [&] {
    for (int sweep = 0; sweep < par.options.iterations; ++sweep) {
      const Real change2 = pass(0, pairs_.size(), by_height && sweep % 2 == 1);
      rep.residual = std::sqrt(change2);
      if (change2 < converged2) break;
    }
  };
  auto sweeps = [&] {
    if (nt == 1) return serial();
    // Each thread's largest change of a sweep. A thread writes its entry only after the next
    // sweep's first sync, which every thread reaches only once it has read this sweep's entries.
    change_.assign(static_cast<size_t>(nt), 0.0);
    const auto boundary_b = static_cast<size_t>(group_start_[static_cast<size_t>(nt)]);
    const auto boundary_e = static_cast<size_t>(group_start_[static_cast<size_t>(nt) + 1]);
    par::blocks(
        nt,
        [&](const par::Block& blk) {
          if (blk.count == 1) return serial();  // (inside another loop: a team of one)
          const auto t = static_cast<size_t>(blk.t);
          const auto sb = static_cast<size_t>(group_start_[t]);
          const auto se = static_cast<size_t>(group_start_[t + 1]);
          for (int sweep = 0; sweep < par.options.iterations; ++sweep) {
            const bool down = by_height && sweep % 2 == 1;
            Real c = 0.0;
            if (!down) {
              c = pass(sb, se, false);
              blk.sync();
              if (t == 0) c = std::max(c, pass(boundary_b, boundary_e, false));
            } else {
              if (t == 0) c = pass(boundary_b, boundary_e, true);
              blk.sync();
              c = std::max(c, pass(sb, se, true));
            }
            change_[t] = c;
            blk.sync();
            const Real all = *std::max_element(change_.begin(), change_.end());
            if (t == 0) rep.residual = std::sqrt(all);
            if (all < converged2) break;
          }
        },
        nt);
  };
  // Kinetic energy (per unit volume, times 2) of the solids: friction must not raise it.
  auto energy = [&](const std::vector<Vec<D>>& w) {
    Real e = 0.0;
    for (Index i = 0; i < n; ++i)
      if (kind[i] == Kind::Solid) e += rho[i] * w[i].squaredNorm();
    return e;
  };
  sweeps();
  // A warm start from forces that no longer fit the motion (a splash, a particle thrown off)
  // can leave the pairs with more kinetic energy than they had: then this step starts cold.
  if (warm_used && energy(v) > energy(v0) * (1 + 1e-12)) {
    ++rep.cold_restarts;
    v = v0;
    for (auto& p : pairs_) p.J = Vec<D>::Zero();
    sweeps();
  }
  for (const auto& p : pairs_)
    if (p.J.norm() >= p.jmax * (1 - 1e-9)) ++rep.limited;
  if (warm) {  // in key order (keyed_), as the next step's merge reads it
    memory_.key.resize(keyed_.size());
    memory_.force.resize(keyed_.size());
    for (size_t k = 0; k < keyed_.size(); ++k) {
      const Pair& p = pairs_[place_[keyed_[k].pair]];
      memory_.key[k] = keyed_[k].key;
      memory_.force[k] = (keyed_[k].flip ? -p.J : p.J) / dt;
    }
  } else {
    memory_ = {};
  }
  for (Index i = 0; i < n; ++i) {
    if (kind[i] != Kind::Solid) continue;
    const Vec<D> du = v[i] - v0[i];
    u[i] += du;
    x[i] += dt * du;
  }
  return rep;
}

template class Friction<2>;
template class Friction<3>;

}  // namespace talus::models
