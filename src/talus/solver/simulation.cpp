#include "talus/solver/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "talus/core/error.hpp"
#include "talus/core/parallel.hpp"
#include "talus/geometry/build.hpp"
#include "talus/kernel/weight.hpp"
#include "talus/models/collision.hpp"
#include "talus/models/viscosity.hpp"

namespace talus {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// v = n zero vectors, written on threads (assign would be a serial memset of the whole array).
template <int D>
void zero(std::vector<Vec<D>>& v, Index n) {
  v.resize(static_cast<size_t>(n));
  par::for_each(n, [&](Index i) { v[static_cast<size_t>(i)].setZero(); });
}
}  // namespace

template <int D>
Simulation<D>::Simulation(const config::Case& c) : case_cfg_(c) {
  if (c.dimension != D) throw std::logic_error("Simulation: dimension mismatch");
  ps_ = geometry::build_particles<D>(c);
  {
    const auto ranges = geometry::block_id_ranges(c);
    for (size_t b = 0; b < c.blocks.size(); ++b) {
      if (!c.blocks[b].motion.enabled) continue;
      gate_of_id_.resize(static_cast<size_t>(ps_.size()), -1);
      for (auto id = ranges[b][0]; id < ranges[b][1]; ++id)
        gate_of_id_[static_cast<size_t>(id)] = static_cast<int>(b);
    }
  }
  re_ = c.numerics.re_over_l0 * c.l0;
  derived_.re = re_;
  derived_.ref = kernel::lattice_reference<D>(c.l0, re_);
  for (int d = 0; d < D; ++d) gravity_[d] = c.gravity[d];
  const Real gnorm = gravity_.norm();
  up_ = gnorm > 0 ? Vec<D>(-gravity_ / gnorm) : Vec<D>::Unit(D - 1);
  refresh_material_arrays();
  for (auto k : ps_.kind) ++derived_.count_by_kind[static_cast<size_t>(k)];
  Real nu_max = 0.0, rho_max = 0.0;
  for (const auto& m : c.materials) {
    if (m.kind == Kind::Fluid) nu_max = std::max(nu_max, m.kinematic_viscosity);
    if (m.kind == Kind::Fluid || m.kind == Kind::Solid) rho_max = std::max(rho_max, m.density);
  }
  nu_max += c.numerics.stabilising_viscosity;
  derived_.dt_viscous = nu_max > 0 ? c.numerics.viscous_number * c.l0 * c.l0 / nu_max
                                   : std::numeric_limits<Real>::infinity();
  derived_.sound_speed = c.numerics.alpha > 0 && rho_max > 0
                             ? 1.0 / std::sqrt(rho_max * c.numerics.alpha)
                             : std::numeric_limits<Real>::infinity();
  dt_ = choose_dt(0.0);
  derived_.first_dt = dt_;
  // Initial number density (for the step-start source of the first step) and diagnostics.
  search_.build(ps_.x, re_, nl_);  // (the first step starts where this list was searched)
  ++searches_;
  const auto s = support(nl_);
  par::for_each(ps_.size(),
                [&](Index i) { ps_.n[i] = ops::number_density(s, i, [](Index) { return true; }); });
}

// nl_ holds the pairs of search_'s last search (refresh_distances changes only their distances).
// A pair missing from it was at least re apart there, so it weighs less than
// kernel::weight_bound_after_move(d) now (d: the largest displacement since; infinite when the
// particles are no longer as many as the search's, e.g. after lost ones were removed). The pairs
// the list holds have their distances taken again, and those now beyond re weigh 0.
template <int D>
void Simulation<D>::neighbors_at_step_start() {
  const Real d = search_.largest_displacement(ps_.x);
  const bool reuse = d < 0.5 * re_ && kernel::weight_bound_after_move(d, re_) <
                                          case_cfg_.numerics.neighbor_reuse_weight;
  if (reuse) {
    refresh_distances(nl_, ps_.x);
    ++reuses_;
  } else {
    search_.build(ps_.x, re_, nl_);
    ++searches_;
  }
}

template <int D>
void Simulation<D>::refresh_material_arrays() {
  const Index n = ps_.size();
  rho_.resize(static_cast<size_t>(n));
  nu_.resize(static_cast<size_t>(n));
  mu_.resize(static_cast<size_t>(n));
  // Wall friction: the wall material's coefficient where it gives one, else the solid's.
  Real mu_solid = 0.0;
  for (const auto& m : case_cfg_.materials)
    if (m.kind == Kind::Solid) mu_solid = std::max(mu_solid, m.friction_coefficient);
  has_solids_ = false;
  moving_.clear();
  for (Index i = 0; i < n; ++i) {
    if (is_moving(ps_.kind[i])) moving_.push_back(i);
    const auto& m = case_cfg_.materials[static_cast<size_t>(ps_.material[i])];
    rho_[i] = m.density;
    nu_[i] = 0.0;
    if (m.kind == Kind::Fluid) nu_[i] = m.kinematic_viscosity;
    mu_[i] = m.friction_coefficient;
    if (m.kind == Kind::Wall && !m.friction_given) mu_[i] = mu_solid;
    if (ps_.kind[i] == Kind::Solid) has_solids_ = true;
  }
}

// Gate particles take their block's velocity for the step that starts at time_ (zero outside
// [start, stop)); the predictor moves them with it.
template <int D>
void Simulation<D>::set_gate_velocities() {
  if (gate_of_id_.empty()) return;
  par::for_each(ps_.size(), [&](Index i) {
    const int b = gate_of_id_[static_cast<size_t>(ps_.id[i])];
    if (b < 0) return;
    const auto& mo = case_cfg_.blocks[static_cast<size_t>(b)].motion;
    const bool on = time_ >= mo.start && time_ < mo.stop;
    for (int d = 0; d < D; ++d) ps_.u[i][d] = on ? mo.velocity[static_cast<size_t>(d)] : 0.0;
  });
}

template <int D>
Real Simulation<D>::choose_dt(Real max_speed) const {
  const auto& num = case_cfg_.numerics;
  if (num.dt_fixed) return *num.dt_fixed;
  Real dt = std::min(num.dt_max, derived_.dt_viscous);
  if (max_speed > 0) dt = std::min(dt, num.courant * case_cfg_.l0 / max_speed);
  return dt;
}

template <int D>
void Simulation<D>::check_finite(const char* phase) {
  const Real bad = par::max(ps_.size(), [&](Index i) -> Real { return finite(i) ? 0.0 : 1.0; });
  if (bad != 0.0) throw_non_finite(phase);
}

template <int D>
void Simulation<D>::throw_non_finite(const char* phase) {
  const Index n = ps_.size();
  clear_offenders();
  std::ostringstream m;
  m << "non-finite position or velocity after " << phase << " at step " << steps_ + 1
    << ", t = " << time_ << " s; particle ids:";
  for (Index i = 0; i < n; ++i)
    if (!finite(i)) {
      if (offenders_.size() < 10) m << ' ' << ps_.id[i];
      offenders_.push_back(i);
    }
  if (offenders_.size() > 10) m << " ... (" << offenders_.size() << " in all)";
  m << " (likely cause: a time step too large for the viscosity or the pressure)";
  throw NumericalError(m.str());
}

template <int D>
void Simulation<D>::clear_offenders() {
  offenders_.clear();
  offender_values_.clear();
  offender_value_name_.clear();
}

template <int D>
void Simulation<D>::trouble(config::OnTrouble policy, const char* key, const std::string& message,
                            StepReport& rep) {
  if (policy == config::OnTrouble::Stop) throw NumericalError(message);
  clear_offenders();
  rep.warnings.push_back({key, message});
}

template <int D>
std::string Simulation<D>::describe(const std::vector<Index>& which, bool positions) const {
  std::ostringstream m;
  const size_t shown = std::min<size_t>(which.size(), 10);
  for (size_t k = 0; k < shown; ++k) {
    const Index i = which[k];
    m << (k ? ", " : " ") << ps_.id[i];
    if (!positions) continue;
    m << " at (";
    for (int d = 0; d < D; ++d) m << (d ? ", " : "") << ps_.x[i][d];
    m << ")";
  }
  if (which.size() > shown) m << " ... (" << which.size() << " in all)";
  return m.str();
}

template <int D>
void Simulation<D>::apply_friction(StepReport& rep, Real dt) {
  const auto t0 = Clock::now();
  const models::FrictionParams fp{case_cfg_.numerics.friction, case_cfg_.l0, re_};
  models::Friction<D>::overburden(ps_.x, ps_.kind, rho_, gravity_, fp, p_h_);
  times_.overburden += since(t0);
  const auto t1 = Clock::now();
  const auto fr =
      friction_.apply(nl_, ps_.kind, rho_, mu_, p_h_, accel_prev_.empty() ? nullptr : &accel_prev_,
                      &pressure_acc_, gravity_, fp, dt, ps_.x, ps_.u, &ps_.p, &ps_.id);
  rep.friction_pairs = fr.pairs;
  rep.friction_sliding = fr.limited;
  rep.friction_residual = fr.residual;
  times_.friction += since(t1);
}

template <int D>
void Simulation<D>::solve_pressure(StepReport& rep, Real dt, const std::vector<Vec<D>>* du) {
  const auto& num = case_cfg_.numerics;
  const Index n = ps_.size();
  auto s = support(nl_);
  // 6. Pressure Poisson equation.
  auto t0 = Clock::now();
  const pressure::PpeInput<D> in{s, ps_.kind, ps_.u, rho_, ps_.n, n_start_, ps_.surface, num, dt};
  const auto prep = du ? ppe_.resolve(in, *du, ps_.p) : ppe_.solve(in, ps_.p);
  times_.ppe_assemble_solve += since(t0);
  rep.ppe_iterations += prep.solve.iterations;  // both solves of a `projected` step
  rep.ppe_residual = prep.solve.residual;
  rep.ppe_unknowns = prep.unknowns;
  rep.preconditioner = prep.preconditioner;
  if (!prep.solve.converged) {
    // Name the particles whose equations are furthest from satisfied, and guess why.
    const auto worst = ppe_.largest_residuals(10);
    clear_offenders();
    offender_value_name_ = "ppe_row_residual";
    offender_values_.assign(static_cast<size_t>(n), 0.0);
    int sparse = 0;
    std::ostringstream m;
    m << "pressure solve did not converge at step " << steps_ + 1 << ", t = " << time_ + dt
      << " s: residual " << prep.solve.residual << " after " << prep.solve.iterations
      << " iterations (cap " << num.ppe_max_iterations << ", tolerance " << num.ppe_tolerance
      << ", " << prep.unknowns << " unknowns); particle ids with the largest residual rows"
      << " (|b - A x|_i / |b|):";
    for (const auto& [i, r] : worst) {
      offenders_.push_back(i);
      offender_values_[i] = r;
      if (ps_.n[i] < num.surface_beta * derived_.ref.n0) ++sparse;
      m << (offenders_.size() > 1 ? ", " : " ") << ps_.id[i] << " ("
        << config::to_string(ps_.kind[i]) << " at (";
      for (int d = 0; d < D; ++d) m << (d ? ", " : "") << ps_.x[i][d];
      m << "): " << r << ")";
    }
    if (!std::isfinite(prep.solve.residual)) {
      m << "; likely cause: the system holds NaN or infinity (a blow-up in the step before); "
           "reduce the time step";
    } else if (sparse > 0) {
      m << "; likely cause: " << sparse << " of these particles have sparse neighbourhoods "
        << "(n < surface_beta n0) but are not on the free surface, which makes the system "
        << "ill-conditioned (a splash or particles separating); reduce the time step or check "
        << "numerics.surface_beta / surface_beta_count";
    } else {
      m << "; likely cause: the iteration cap is too low for this system, or the time step too "
        << "large; raise numerics.ppe_max_iterations or reduce the time step";
    }
    trouble(num.on_ppe_failure, "ppe_failure", m.str(), rep);
  }

  // 7. Corrector u' = -(dt/rho) <grad P>, minimum-pressure reference (weighted).
  t0 = Clock::now();
  const bool corrected = num.gradient == config::Gradient::Corrected;
  auto uses_pressure = [&](Index j) { return ps_.kind[j] != Kind::Dummy; };
  zero(acc_, n);
  for_each_moving([&](Index i) {
    Real pmin = ps_.p[i];
    for (Index k = nl_.begin(i); k < nl_.end(i); ++k) {
      const Index j = nl_.index[k];
      if (uses_pressure(j)) pmin = std::min(pmin, ps_.p[j]);
    }
    const Real pref = ps_.p[i] - num.pmin_weight * (ps_.p[i] - pmin);
    acc_[i] =
        -ops::gradient(s, ps_.p, pref, i, corrected, uses_pressure, num.gradient_floor) / rho_[i];
  });
  times_.corrector += since(t0);
}

template <int D>
StepReport Simulation<D>::advance(Real until) {
  const auto& num = case_cfg_.numerics;
  const Index n = ps_.size();
  Real dt = dt_;
  // The run ends exactly at `until`: within the last 100 steps before it, what is left is cut
  // into equal steps no longer than dt_, so the step shrinks by at most 1 % at a time instead of
  // ending on a sliver (a sudden short step jolts a pile whose friction holds part of its
  // weight: the PPE's density term goes as 1/dt^2). A step that reaches `until` within
  // round-off (1e-9 dt) ends on it.
  bool reaches_until = false;
  if (!num.dt_fixed && until > time_ && dt_ >= num.dt_min) {
    const Real left = until - time_;
    if (left < 100 * dt) {
      const Real k = std::max<Real>(1, std::ceil(left / dt * (1 - 1e-9)));
      dt = left / k;
      reaches_until = k == 1;
    }
  }
  if (dt < num.dt_min) {
    clear_offenders();
    std::ostringstream m;
    m << "time step " << dt << " s fell below dt_min = " << num.dt_min << " s at step " << steps_
      << ", t = " << time_ << " s (max speed " << last_.max_speed
      << " m/s): the run is blowing up; try a smaller courant number or check the geometry";
    throw NumericalError(m.str());
  }
  StepReport rep;

  // 1. Neighbours at x^n; number density at the start of the step.
  auto t0 = Clock::now();
  neighbors_at_step_start();
  times_.neighbors += since(t0);
  auto s = support(nl_);
  t0 = Clock::now();
  n_start_.resize(static_cast<size_t>(n));
  par::for_each(
      n, [&](Index i) { n_start_[i] = ops::number_density(s, i, [](Index) { return true; }); });

  // 2. Explicit accelerations: gravity and viscosity.
  zero(acc_, n);
  models::Viscosity<D>::add(s, ps_.kind, moving_, ps_.u, nu_,
                            case_cfg_.numerics.stabilising_viscosity, acc_);
  // 3. Predictor u* = u + dt a, x* = x + dt u* (moving particles only; gates move with their
  // prescribed velocity).
  set_gate_velocities();
  for_each_moving([&](Index i) {
    ps_.u[i] += dt * (acc_[i] + gravity_);
    ps_.x[i] += dt * ps_.u[i];
  });
  if (!gate_of_id_.empty())
    par::for_each(n, [&](Index i) {
      if (!is_moving(ps_.kind[i]) && gate_of_id_[static_cast<size_t>(ps_.id[i])] >= 0)
        ps_.x[i] += dt * ps_.u[i];
    });
  times_.explicit_forces += since(t0);

  check_finite("the predictor (gravity and viscosity)");

  // Neighbours at x*.
  t0 = Clock::now();
  search_.build(ps_.x, re_, nl_);
  ++searches_;
  times_.neighbors += since(t0);  // s refers to nl_ and x, now at x*

  // 4. Collisions.
  t0 = Clock::now();
  rep.collisions = models::Collision<D>::apply(
      nl_, ps_.kind, moving_, rho_, case_cfg_.l0,
      models::CollisionParams{num.collision_distance, num.restitution, num.collision_separation},
      dt, ps_.x, ps_.u, collision_ws_);
  times_.collision += since(t0);

  // Friction of solid particles (method 7), on u* before the pressure solve.
  const auto stage = num.friction.stage;
  const bool friction_after =
      stage == config::FrictionStage::Corrected || stage == config::FrictionStage::Projected;
  if (has_solids_ && !friction_after) apply_friction(rep, dt);

  // 5. Number density at x*, free surface.
  t0 = Clock::now();
  par::for_each(n,
                [&](Index i) { ps_.n[i] = ops::number_density(s, i, [](Index) { return true; }); });
  pressure::detect_free_surface<D>(s, ps_.kind, ps_.n, derived_.ref.n0, derived_.ref.count, num,
                                   up_, case_cfg_.l0, ps_.surface);
  times_.density_surface += since(t0);

  // 6-7. Pressure and correction u^{n+1} = u* + G, G = -(dt/rho) <grad P>.
  solve_pressure(rep, dt);
  const bool projected = has_solids_ && stage == config::FrictionStage::Projected;
  std::vector<Vec<D>> u_star, x_star;
  if (projected) u_star = ps_.u, x_star = ps_.x;
  t0 = Clock::now();
  // Kept for the friction stage predicted-with-pressure (the next step's), and so in a
  // checkpoint, in every case with solid particles; a fluid case has no friction to read it.
  if (has_solids_)
    pressure_acc_ = acc_;
  else
    pressure_acc_.clear();
  for_each_moving([&](Index i) {
    const Vec<D> du = dt * acc_[i];
    ps_.u[i] += du;
    ps_.x[i] += dt * du;
  });
  times_.corrector += since(t0);
  // ... or friction on u^{n+1}, after the pressure has resolved the normal motion.
  if (has_solids_ && friction_after) apply_friction(rep, dt);
  if (projected) {
    // The friction's velocity change F alters the divergence the pressure had just made right
    // (a pair impulse is tangential to its pair but not to the neighbours'): the same system
    // solved again for u* + F gives G', and u^{n+1} = u* + F + G'. In an uneven packing the
    // pressure no longer rings from step to step (docs/solid-model.md, session 6).
    // The second solve at x*, where the neighbour list's weights were taken, as the first.
    std::vector<Vec<D>> f(static_cast<size_t>(n), Vec<D>::Zero());
    par::for_each(n, [&](Index i) {
      if (ps_.kind[i] == Kind::Solid) f[i] = ps_.u[i] - u_star[i] - dt * acc_[i];
      ps_.x[i] = x_star[i];
    });
    const Real first_residual = rep.ppe_residual;
    solve_pressure(rep, dt, &f);
    rep.ppe_residual = std::max(rep.ppe_residual, first_residual);
    t0 = Clock::now();
    for_each_moving([&](Index i) {
      const Vec<D> du = f[i] + dt * acc_[i];
      ps_.u[i] = u_star[i] + du;
      ps_.x[i] = x_star[i] + dt * du;
    });
    times_.corrector += since(t0);
  }

  // One pass for what the end of the step reads: whether every position and velocity is finite,
  // the largest speeds (moving, solid) and the moving particles outside the domain. Maxima and a
  // count of 0/1 in floating point: exact on any partition, as the separate passes were.
  auto outside = [&](Index i) {
    if (!is_moving(ps_.kind[i])) return false;
    for (int d = 0; d < D; ++d)
      if (ps_.x[i][d] < case_cfg_.domain_min[d] || ps_.x[i][d] > case_cfg_.domain_max[d])
        return true;
    return false;
  };
  struct EndScan {
    Real bad = 0.0, moving2 = 0.0, solid2 = 0.0, outside = 0.0;
  };
  const EndScan scan = par::reduce<EndScan>(
      n, EndScan{},
      [&](Index i) {
        const Real u2 = ps_.u[i].squaredNorm();
        const bool mv = is_moving(ps_.kind[i]);
        return EndScan{finite(i) ? 0.0 : 1.0, mv ? u2 : 0.0, ps_.kind[i] == Kind::Solid ? u2 : 0.0,
                       outside(i) ? 1.0 : 0.0};
      },
      [](const EndScan& a, const EndScan& b) {
        return EndScan{std::max(a.bad, b.bad), std::max(a.moving2, b.moving2),
                       std::max(a.solid2, b.solid2), a.outside + b.outside};
      });
  if (scan.bad != 0.0) throw_non_finite("the pressure correction");

  // Diagnostics, lost particles, next dt.
  t0 = Clock::now();
  time_ = reaches_until ? until : time_ + dt;  // (equal steps add up to until only to round-off)
  ++steps_;
  const Real vmax = std::sqrt(scan.moving2);
  rep.max_solid_speed = std::sqrt(scan.solid2);
  if (has_solids_ && num.friction.inertia) {  // (u^{n+1} - u^n)/dt for eq. 6 of the next step
    accel_prev_.resize(static_cast<size_t>(n));
    if (u_prev_.size() != ps_.u.size()) u_prev_ = ps_.u;
    par::for_each(n, [&](Index i) { accel_prev_[i] = (ps_.u[i] - u_prev_[i]) / dt; });
    u_prev_ = ps_.u;
  }
  const auto lost = static_cast<Index>(scan.outside);  // (the mask below only when one left)
  std::vector<char> keep;
  if (lost > 0) {
    keep.assign(static_cast<size_t>(n), 1);
    for (Index i = 0; i < n; ++i)
      if (outside(i)) keep[i] = 0;
  }
  if (lost > 0 && lost_total_ + lost > num.max_lost_particles) {
    clear_offenders();
    for (Index i = 0; i < n; ++i)
      if (!keep[i]) offenders_.push_back(i);
    std::ostringstream m;
    m << lost_total_ + lost << " particles have left the domain at step " << steps_
      << ", t = " << time_ << " s (numerics.max_lost_particles = " << num.max_lost_particles
      << "); ids of the " << lost << " of this step:" << describe(offenders_, true)
      << " (likely cause: a domain too small for the splash, or a blow-up; enlarge the domain"
      << (num.on_lost_particles == config::OnTrouble::Stop
              ? ", or raise max_lost_particles / set on_lost_particles: warn)"
              : ")");
    trouble(num.on_lost_particles, "lost_particles", m.str(), rep);
  }
  if (lost > 0) {
    ps_.compact(keep);  // (the next step searches: the list's particles are those before)
    u_prev_.clear();
    accel_prev_.clear();
    pressure_acc_.clear();
    refresh_material_arrays();
    lost_total_ += lost;
  }
  rep.step = steps_;
  rep.time = time_;
  rep.dt = dt;
  rep.max_speed = vmax;
  rep.courant = vmax * dt / case_cfg_.l0;
  // A fixed step that the flow has outgrown: stop after 10 steps in a row above Courant 1.
  courant_over_ = (num.dt_fixed && rep.courant > 1.0) ? courant_over_ + 1 : 0;
  if (courant_over_ >= 10) {
    clear_offenders();
    for (Index i = 0; i < ps_.size(); ++i)
      if (is_moving(ps_.kind[i]) && ps_.u[i].norm() * dt > case_cfg_.l0) offenders_.push_back(i);
    std::stable_sort(offenders_.begin(), offenders_.end(), [&](Index a, Index b) {
      return ps_.u[a].squaredNorm() > ps_.u[b].squaredNorm();  // the fastest first
    });
    std::ostringstream m;
    m << "Courant number " << rep.courant << " above 1 for " << courant_over_
      << " steps in a row at step " << steps_ << ", t = " << time_ << " s (fixed dt " << dt
      << " s, max speed " << vmax << " m/s, " << offenders_.size()
      << " particles moving more than l0 per step; ids:" << describe(offenders_, true)
      << "; likely cause: the flow has outgrown the fixed step): reduce numerics.dt_fixed or "
      << "remove it to use the Courant-limited step";
    trouble(num.on_courant_violation, "courant_violation", m.str(), rep);
  }
  rep.lost = lost;
  dt_ = choose_dt(vmax);
  times_.diagnostics += since(t0);
  last_ = rep;
  return rep;
}

template <int D>
SimState<D> Simulation<D>::state() const {
  SimState<D> s;
  s.particles = ps_;
  s.time = time_;
  s.dt = dt_;
  s.steps = steps_;
  s.lost = lost_total_;
  s.u_prev = u_prev_;
  s.accel_prev = accel_prev_;
  s.pressure_acc = pressure_acc_;
  s.friction_keys = friction_.memory().key;
  s.friction_forces = friction_.memory().force;
  s.x_listed = search_.built_positions();
  return s;
}

template <int D>
void Simulation<D>::restore(const SimState<D>& s) {
  for (auto m : s.particles.material)
    if (m < 0 || static_cast<size_t>(m) >= case_cfg_.materials.size())
      throw std::invalid_argument("restore: a particle's material is not in this case");
  ps_ = s.particles;
  // The list the run would start its next step from: searched again where it was searched (or,
  // without those positions, where the particles are).
  search_.build(s.x_listed.size() == ps_.x.size() ? s.x_listed : ps_.x, re_, nl_);
  ++searches_;
  ppe_.drop_multigrid();
  time_ = s.time;
  dt_ = s.dt;
  steps_ = s.steps;
  lost_total_ = static_cast<Index>(s.lost);
  u_prev_ = s.u_prev;
  accel_prev_ = s.accel_prev;
  pressure_acc_ = s.pressure_acc;
  friction_.set_memory({s.friction_keys, s.friction_forces});
  refresh_material_arrays();
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace talus
