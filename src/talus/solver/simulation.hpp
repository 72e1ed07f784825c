#pragma once
// The semi-implicit MPS time step (method.md section 5) and the state it advances.
#include <array>
#include <string>
#include <vector>

#include "talus/config/case.hpp"
#include "talus/core/parallel.hpp"
#include "talus/kernel/weight.hpp"
#include "talus/models/collision.hpp"
#include "talus/models/friction.hpp"
#include "talus/neighbors/neighbor_list.hpp"
#include "talus/particles/particle_set.hpp"
#include "talus/particles/state.hpp"
#include "talus/pressure/ppe.hpp"

namespace talus {

// Values derived from the case once, printed by `talus check` and written to run.json.
struct Derived {
  Real re = 0.0;                         // m
  kernel::Reference ref;                 // n0, lambda (m^2), N0
  std::array<Index, 4> count_by_kind{};  // fluid, solid, wall, dummy
  Real dt_viscous = 0.0;                 // s, 0.125 l0^2 / nu_max (inf when inviscid)
  Real sound_speed = 0.0;  // m/s, 1/sqrt(rho alpha) (artificial, from the compressibility)
  Real first_dt = 0.0;     // s
};

struct StepReport {
  long step = 0;
  Real time = 0.0;  // s, after the step
  Real dt = 0.0;    // s, the step just taken
  int ppe_iterations = 0;
  Real ppe_residual = 0.0;
  Index ppe_unknowns = 0;
  config::Preconditioner preconditioner = config::Preconditioner::Jacobi;  // used by the solve
  Real max_speed = 0.0;                                                    // m/s, moving particles
  Real max_solid_speed = 0.0;    // m/s, solid particles (0 without solids)
  Index friction_pairs = 0;      // pairs carrying a normal load
  Index friction_sliding = 0;    // of those, pairs at the Coulomb limit
  Real friction_residual = 0.0;  // m/s, what the friction's last sweep still changed
  Real courant = 0.0;            // max|u| dt / l0
  Index collisions = 0;
  Index lost = 0;  // particles removed this step (left the domain)
  // Trouble the case asked to be warned about (numerics.on_*: warn) instead of stopping:
  // key (lost_particles, ppe_failure, courant_violation) and the message the stop would give.
  struct Warning {
    std::string key;
    std::string message;
  };
  std::vector<Warning> warnings;
};

// Wall time spent in each phase, seconds, accumulated over the run.
struct PhaseTimes {
  double friction = 0, overburden = 0, neighbors = 0, explicit_forces = 0, collision = 0,
         density_surface = 0, ppe_assemble_solve = 0, corrector = 0, diagnostics = 0;
};

template <int D>
class Simulation {
 public:
  explicit Simulation(const config::Case& c);

  // One step of length dt() (clipped so as not to step past `until`). Throws NumericalError on
  // NaN, a failed pressure solve or a collapsed time step.
  StepReport advance(Real until);

  Real time() const { return time_; }
  long steps() const { return steps_; }
  Real dt() const { return dt_; }
  const ParticleSet<D>& particles() const { return ps_; }
  ParticleSet<D>& particles() { return ps_; }
  const Derived& derived() const { return derived_; }
  const config::Case& case_() const { return case_cfg_; }
  const PhaseTimes& phase_times() const { return times_; }
  // Neighbour searches so far, and step starts that took the last step's list instead of one
  // (numerics.neighbor_reuse_weight).
  long neighbor_searches() const { return searches_; }
  long neighbor_reuses() const { return reuses_; }
  Index lost_total() const { return lost_total_; }
  const StepReport& last() const { return last_; }
  // Particles (indices) named by the last NumericalError, e.g. those with a NaN velocity; and,
  // when the error has one, a value per particle (size particles().size()) to write beside
  // them, with its name (e.g. the pressure equation's residual row of a failed solve).
  const std::vector<Index>& offenders() const { return offenders_; }
  const std::string& offender_value_name() const { return offender_value_name_; }
  const std::vector<Real>& offender_values() const { return offender_values_; }

  // Everything needed to continue this run bit for bit (checkpoints), and its inverse. restore()
  // expects a state of this case (same particles, materials); it throws std::invalid_argument
  // when the material indices do not fit.
  SimState<D> state() const;
  void restore(const SimState<D>& s);
  // Call when state() has been written as a checkpoint: the pressure solver drops what it keeps
  // from step to step beyond the state (the multigrid levels of numerics.amg_setup_interval), so
  // that this run and one restarted from the checkpoint go on bit for bit alike.
  void checkpointed() { ppe_.drop_multigrid(); }

  // Density of every particle from its material, kg/m^3.
  const std::vector<Real>& density() const { return rho_; }
  // Accumulated weight above each solid/wall particle (eq. 7), N/m^3, of the last step.
  const std::vector<Real>& overburden() const { return p_h_; }
  // The pressure system of the last step (benchmarks of the linear solver).
  const pressure::PressureSolver<D>& pressure_solver() const { return ppe_; }

 private:
  void refresh_material_arrays();
  void apply_friction(StepReport& rep, Real dt);
  // PPE at x* from the current u (steps 6-7): P into ps_.p, -grad P / rho into acc_. With du:
  // the last solve's system again for its velocity plus du (PressureSolver::resolve).
  void solve_pressure(StepReport& rep, Real dt, const std::vector<Vec<D>>* du = nullptr);
  // Whether particle i's position and velocity are finite.
  bool finite(Index i) const { return ps_.x[i].allFinite() && ps_.u[i].allFinite(); }
  // Throws NumericalError naming the particles whose position or velocity is not finite.
  void check_finite(const char* phase);
  // That error, once a pass has found such a particle.
  [[noreturn]] void throw_non_finite(const char* phase);
  void clear_offenders();
  // Trouble of a step: throws NumericalError(message) under Stop; under Warn records it in rep
  // (and forgets the offenders, which name particles only for an error).
  void trouble(config::OnTrouble policy, const char* key, const std::string& message,
               StepReport& rep);
  // The message part naming the particles (indices into ps_) of a failure: up to 10 ids with
  // their positions, then how many in all.
  std::string describe(const std::vector<Index>& which, bool positions) const;
  Real choose_dt(Real max_speed) const;
  ops::Support<D> support(const NeighborList& nl) const {
    return ops::Support<D>{ps_.x, nl, re_ * re_, derived_.ref.n0, derived_.ref.lambda};
  }

  config::Case case_cfg_;
  ParticleSet<D> ps_;
  Derived derived_;
  Real re_ = 0.0;
  Vec<D> gravity_, up_;
  Real time_ = 0.0, dt_ = 0.0;
  long steps_ = 0;
  Index lost_total_ = 0;
  std::vector<Real> rho_, nu_, mu_, p_h_;
  // The fluid and solid particles, in index order: the loops that skip walls and dummies run over
  // this list so that the threads' static shares hold equal numbers of moving particles (a tank
  // is built before its contents, so an equal share of all indices can be nearly all walls).
  std::vector<Index> moving_;
  template <class F>
  void for_each_moving(F&& body) const {
    par::for_each(static_cast<Index>(moving_.size()),
                  [&](Index k) { body(moving_[static_cast<size_t>(k)]); });
  }
  std::vector<Vec<D>> u_prev_, accel_prev_, pressure_acc_;
  models::Friction<D> friction_;
  bool has_solids_ = false;
  // Gates (wall blocks with a prescribed motion): the block index of each particle id, -1 for
  // none; empty when the case has no gate.
  std::vector<int> gate_of_id_;
  void set_gate_velocities();
  std::vector<Index> offenders_;
  std::string offender_value_name_;
  std::vector<Real> offender_values_;
  int courant_over_ = 0;
  std::vector<Real> n_start_;
  std::vector<Vec<D>> acc_;
  // The step-start neighbours (step 1): the last step's list at x*, its distances taken again at
  // x^n, while no particle has moved far enough since to bring in a pair the list lacks whose
  // weight could reach numerics.neighbor_reuse_weight; otherwise a new search.
  void neighbors_at_step_start();
  long searches_ = 0, reuses_ = 0;
  NeighborSearch<D> search_;
  typename models::Collision<D>::Scratch collision_ws_;  // the collision phase's storage
  NeighborList nl_;
  pressure::PressureSolver<D> ppe_;
  PhaseTimes times_;
  StepReport last_;
};

}  // namespace talus
