#pragma once
// Pressure Poisson equation of the semi-implicit MPS step (method.md section 6):
//   (1/rho) <lap P>_i - (alpha/dt^2) P_i
//       = (1/dt) <div u*>_i - (gamma/dt^2) (n_i - n0)/n0 - (alpha/dt^2) P^n_i      (mixed)
//   or  = -(1/dt^2) (n*_i - n0)/n0 - (alpha/dt^2) P^n_i                              (density)
// The P^n term is optional (CompressibilityRhs). The system is assembled with the sign flipped,
//   sum_j c_ij (P_i - P_j) + (alpha/dt^2) P_i = b_i,   c_ij = (2d/(lambda n0)) w_ij
//   2/(rho_i+rho_j),
// which is symmetric positive definite over the unknowns (fluid, solid and wall particles that are
// not Dirichlet); Dirichlet (free-surface) particles hold P = 0, dummies take no part.
#include <vector>

#include "talus/config/case.hpp"
#include "talus/operators/mps.hpp"
#include "talus/pressure/linear_solver.hpp"

namespace talus::pressure {

// Lee et al. (2011) two conditions: surface when n*_i < beta n0 and N_i < beta_N N0. Applied to
// moving and wall particles; dummies never. When wall_above_surface is set, a wall particle with
// a surface moving particle within 1.5 l0 whose height (against gravity) is not above the wall
// particle's is also Dirichlet (method 10.1 (c)).
template <int D>
void detect_free_surface(const ops::Support<D>& s, const std::vector<config::Kind>& kind,
                         const std::vector<Real>& n_star, Real n0, int count0,
                         const config::Numerics& num, const Vec<D>& up, Real l0,
                         std::vector<std::uint8_t>& surface);

template <int D>
struct PpeInput {
  const ops::Support<D>& s;
  const std::vector<config::Kind>& kind;
  const std::vector<Vec<D>>& u_star;  // m/s, predicted velocity
  const std::vector<Real>& rho;       // kg/m^3 per particle
  const std::vector<Real>& n_star;    // number density at x*
  const std::vector<Real>& n_start;   // number density at x^n (mixed source, step-start)
  const std::vector<std::uint8_t>& dirichlet;
  const config::Numerics& num;
  Real dt;  // s
};

// Rows the pressure system can have: every non-dummy particle (its unknowns are those of them not
// on the free surface). numerics.preconditioner auto picks by this count, not by a step's
// unknowns, so that the pick does not follow the free surface (only lost particles change it).
inline Index pressure_rows(const std::vector<config::Kind>& kind) {
  Index rows = 0;
  for (const auto k : kind) rows += k != config::Kind::Dummy;
  return rows;
}

inline bool has_solids(const std::vector<config::Kind>& kind) {
  for (const auto k : kind)
    if (k == config::Kind::Solid) return true;
  return false;
}

// The preconditioner p stands for in a system of these particles (p itself unless auto).
template <int D>
config::Preconditioner pick_preconditioner(config::Preconditioner p,
                                           const std::vector<config::Kind>& kind) {
  if (p != config::Preconditioner::Auto) return p;
  return config::resolve_preconditioner(p, pressure_rows(kind), D, has_solids(kind));
}

struct PpeReport {
  Index unknowns = 0;
  config::Preconditioner preconditioner = config::Preconditioner::Jacobi;  // the one used
  SolveReport solve;
};

template <int D>
class PressureSolver {
 public:
  // p holds P^n on entry (warm start and the alpha P^n term), P^{n+1} on exit; negative
  // pressure is clamped to 0; Dirichlet and dummy particles get 0.
  PpeReport solve(const PpeInput<D>& in, std::vector<Real>& p);
  // The first half of solve(): the unknowns, the matrix, the right-hand side and the warm start
  // of this step (matrix(), rhs()), without the solve. For the micro benchmarks of the assembly;
  // resolve() then needs a solve() first (it throws std::logic_error otherwise).
  void assemble(const PpeInput<D>& in, const std::vector<Real>& p);

  // After solve() with the same input but for the velocity: the solve again for the predicted
  // velocity plus du (only the divergence part of the source changes, by div(du)/dt), from the
  // last solution, with the same matrix and preconditioner. p: P^{n+1} of the new right-hand side
  // on exit (clamped as by solve()). in.u_star is not read; du is.
  PpeReport resolve(const PpeInput<D>& in, const std::vector<Vec<D>>& du, std::vector<Real>& p);

  // After solve(): the particles whose rows of the system have the largest residual |b - A x|
  // at the solver's last iterate (before the clamp to P >= 0), largest first, at most `count`,
  // each with its residual relative to |b| (their squares sum to at most the solve's residual
  // squared).
  std::vector<std::pair<Index, Real>> largest_residuals(int count) const;

  // The next solve() builds a new multigrid hierarchy (restarts and checkpoints: what the solver
  // keeps from step to step beyond the particles would otherwise make a continued run differ).
  void drop_multigrid() { hierarchy_rows_.clear(); }
  // Solves with a new multigrid hierarchy, and with the coarse levels of an earlier one.
  long multigrid_setups() const { return multigrid_setups_; }
  long multigrid_reuses() const { return multigrid_reuses_; }

  const CsrMatrix& matrix() const { return a_; }
  const std::vector<Real>& rhs() const { return b_; }
  // Particle of each unknown (row) of matrix().
  const std::vector<Index>& unknown_particles() const { return particle_of_; }

 private:
  // p from the last iterate: the unknowns' values clamped to P >= 0, every other particle 0.
  void write_pressure(std::vector<Real>& p) const;
  // After a solve: what the next one may keep (the rows of a new or remapped hierarchy, its age;
  // a step that took too many iterations ages it out).
  void track_multigrid(const SolveReport& s, int interval);
  CsrMatrix a_;
  std::vector<Real> b_, xk_;
  std::vector<Index> unknown_of_, particle_of_;
  std::vector<Index> block_sum_;  // per-thread counts of the numbering and the row offsets
  config::Preconditioner pc_ = config::Preconditioner::Jacobi;  // of the last assemble()
  bool solved_ = false;  // solve() has run on the system assemble() built last
  ConjugateGradient cg_;
  // Multigrid reuse (numerics.amg_setup_interval): the row of each particle in the hierarchy's
  // fine level (empty: none to reuse), the solves since its setup (1: built by the last), and
  // the iterations of the solve that built it.
  std::vector<Index> hierarchy_rows_, reuse_map_;
  int hierarchy_age_ = 0, setup_iterations_ = 0;
  long multigrid_setups_ = 0, multigrid_reuses_ = 0;
};

// A step that takes more than kReuseGrowth times the iterations of the step that built the kept
// hierarchy, plus one, has the next step build a new one.
inline constexpr double kReuseGrowth = 1.2;

}  // namespace talus::pressure
