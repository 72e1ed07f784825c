#pragma once
// Friction between solid (granular) particles, Kim, Yu & Ahn (2018) eqs. 6-10, method.md 7.
//
//   F_f,i = sum_j mu_ij N_ij t_ij,   mu_ij = (mu_i + mu_j)/2   (wall: the wall's coefficient)
//   N_ij  = N_weight,ij (+ N_inertia,ij when enabled)
//   N_weight,ij = p_s,ij sin(theta_ij) / S_ij,  p_s,ij = (p_h,i + p_h,j)/2      (eqs. 8-9)
//   p_h,i = sum over solids j above i (against gravity) within the strip of rho_j |g|   (eq. 7)
//   N_inertia,ij = max(0, -(rho_j a_j - rho_i a_i) . n_ij)                        (eq. 6)
//
// S_ij normalises the sum over neighbours (method 10.2): the sum of sin^2(theta) over the pairs
// that carry the upper particle of the pair (its neighbours below it). With it, a block on a
// floor tilted by beta starts to slide at tan(beta) = mu (the pair loads of a particle add up to
// its weight, and the horizontal share of each pair is sin(theta)).
//
// pair_load isotropic / pressure: every contact (also side by side) carries the stress tensor
// s (e_v e_v + K e_h e_h) resolved on it, N_ij = (s_i + s_j)/2 (sin^2(theta) + K cos^2(theta)),
// with K = lateral_load (default 0.7; 1 = the same load on every contact) and s_i = W_i / S_i,
// S_i the sum over the contacts below i of sin(theta) times that share (isotropic: the
// overburden; on a floor the loads of the supports again add up to the weight) or
// s_i = max(P_i, 0) / (l0 S_lattice) (pressure: the PPE pressure as the contact stress; S_lattice
// is that sum on the initial lattice). Side-by-side contacts then resist shear on vertical planes
// too, as a Coulomb material with lateral stress K times the vertical one does.
//
// Static limit: the friction acts as velocity-level pair impulses J_ij (momentum per volume)
// along the relative tangential velocity, found by projected Gauss-Seidel sweeps: each sweep
// adds the impulse that stops the pair's relative tangential sliding, and the accumulated
// impulse is clamped once to |J_ij| <= mu_ij N_ij dt, so friction may stop sliding but never
// reverses it.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "talus/config/case.hpp"
#include "talus/neighbors/neighbor_list.hpp"

namespace talus::models {

struct FrictionParams {
  config::Friction options;
  Real l0 = 0.0;  // m
  Real re = 0.0;  // m
};

struct FrictionReport {
  Index pairs = 0;        // pairs with a normal load
  Index limited = 0;      // pairs at the Coulomb limit (sliding)
  int cold_restarts = 0;  // steps whose warm start raised the kinetic energy, redone cold
  // What the last sweep still changed: the largest change of a pair's relative velocity in it
  // (m/s). Below 1e-9 when the sweeps stopped converged; otherwise a measure of what they left
  // unresolved (with slow convergence, less than the error that is left). 0 without pairs.
  Real residual = 0.0;
};

template <int D>
class Friction {
 public:
  static constexpr const char* name = "friction (Kim, Yu & Ahn 2018)";
  // From this many pairs the sweeps run on threads (par::max_threads()), in lateral strips.
  static constexpr Index kParallelPairs = 2048;

  // p_h of every solid and wall particle (N/m^3: rho g times the number of solids above it in
  // the strip), O(N log N): particles are sorted by height and swept top-down over a lateral
  // grid of spacing l0 (hat strip) or binned into columns (sharp strip).
  static void overburden(const std::vector<Vec<D>>& x, const std::vector<config::Kind>& kind,
                         const std::vector<Real>& rho, const Vec<D>& gravity,
                         const FrictionParams& par, std::vector<Real>& p_h);

  // Applies the friction impulses of one step to u (and moves x by dt du). mu: friction
  // coefficient per particle (solids: their own; walls: the wall friction). acc: acceleration of
  // the previous step (used only with the inertia part). pressure_acc: the last step's pressure
  // acceleration -grad P / rho (used only with the predicted-with-pressure stage).
  FrictionReport apply(const NeighborList& nl, const std::vector<config::Kind>& kind,
                       const std::vector<Real>& rho, const std::vector<Real>& mu,
                       const std::vector<Real>& p_h, const std::vector<Vec<D>>* acc,
                       const std::vector<Vec<D>>* pressure_acc, const Vec<D>& gravity,
                       const FrictionParams& par, Real dt, std::vector<Vec<D>>& x,
                       std::vector<Vec<D>>& u, const std::vector<Real>* pressure = nullptr,
                       const std::vector<std::int64_t>* ids = nullptr);

  // Warm start (numerics.friction.warm_start): the pair forces J/dt of the last step, keyed by
  // the two particle ids (lower id first, force on the lower-id particle), sorted by key. Part
  // of the run's state: checkpoints save and restore it.
  struct Memory {
    std::vector<std::uint64_t> key;
    std::vector<Vec<D>> force;  // N/m^3
  };
  const Memory& memory() const { return memory_; }
  void set_memory(Memory m) {
    if (m.key.size() != m.force.size())
      throw std::invalid_argument("Friction::set_memory: keys and forces of different lengths");
    // The warm start merges its own sorted keys with these: they must ascend strictly.
    if (std::adjacent_find(m.key.begin(), m.key.end(), std::greater_equal<>()) != m.key.end())
      throw std::invalid_argument("Friction::set_memory: keys not in strictly ascending order");
    memory_ = std::move(m);
  }

 private:
  struct Pair {
    Index i, j;
    Real jmax;  // |J| cap, mu N dt
    Real inv_mi, inv_mj;
    Vec<D> n;  // unit, i -> j
    Vec<D> J;  // accumulated impulse on i (j gets -J)
  };
  std::vector<Pair> pairs_;
  // Per step, kept for their storage: the pairs' keys in ascending order with their place in
  // pairs_ as built (and whether the lower id is j); for each pair as built, its memory entry
  // times 2 plus that flip (-1: none); the height order, each built pair's place in it, and
  // the scratch that moves the pairs there.
  struct Keyed {
    std::uint64_t key;
    std::uint32_t pair;
    bool flip;
  };
  std::vector<Keyed> keyed_;
  std::vector<std::int64_t> remembered_;
  std::vector<std::pair<Real, std::uint32_t>> height_order_;
  std::vector<std::uint32_t> place_, dest_;
  // The threads' lateral strip of each pair (the thread count: the boundary group), where each
  // group starts in the sweep order, and the threads' largest changes in a sweep.
  std::vector<int> group_;
  std::vector<Index> group_start_;
  std::vector<Real> change_;
  std::vector<Real> support_;  // S_i
  std::vector<Real> stress_;   // isotropic contact load of each particle, N/m^3
  Memory memory_;
};

// sin(theta_ij): |r_ij . up| / |r_ij|, the angle of the line i-j from the horizontal.
template <int D>
inline Real sin_from_horizontal(const Vec<D>& r, const Vec<D>& up) {
  return std::abs(r.dot(up)) / r.norm();
}

}  // namespace talus::models
