#include "talus/pressure/ppe.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "talus/core/parallel.hpp"

namespace talus::pressure {

using config::Kind;

namespace {
inline bool moving(Kind k) {
  return k == Kind::Fluid || k == Kind::Solid;
}

// The divergence of u at particle i as the mixed source counts it (wall rows: the flux of the
// moving neighbours, twice; numerics.wall_row_flux): the factor of the pair with a neighbour of
// kind kj in a row that is a wall's or not.
inline Real flux_factor(bool row_flux, bool wall_row, Kind kj) {
  if (!row_flux) return 1.0;
  const bool jm = moving(kj);
  if (wall_row) return jm ? 2.0 : 0.0;
  return jm ? 1.0 : 0.0;
}

template <int D>
Real source_divergence(const PpeInput<D>& in, const std::vector<Vec<D>>& u, Index i) {
  const bool wall_row = in.kind[i] == Kind::Wall;
  return ops::divergence(
      in.s, u, i, [&](Index j) { return flux_factor(in.num.wall_row_flux, wall_row, in.kind[j]); });
}
}  // namespace

template <int D>
void detect_free_surface(const ops::Support<D>& s, const std::vector<Kind>& kind,
                         const std::vector<Real>& n_star, Real n0, int count0,
                         const config::Numerics& num, const Vec<D>& up, Real l0,
                         std::vector<std::uint8_t>& surface) {
  const Index n = static_cast<Index>(kind.size());
  surface.assign(static_cast<size_t>(n), 0);
  par::for_each(n, [&](Index i) {
    if (kind[i] == Kind::Dummy) return;
    surface[i] =
        (n_star[i] < num.surface_beta * n0 && s.nl.count(i) < num.surface_beta_count * count0) ? 1
                                                                                               : 0;
  });
  if (!num.wall_dirichlet_above_surface) return;
  const Real adj2 = 2.25 * l0 * l0;
  const Real tol = 1e-3 * l0;
  std::vector<std::uint8_t> extra(static_cast<size_t>(n), 0);
  par::for_each(n, [&](Index i) {
    if (kind[i] != Kind::Wall || surface[i]) return;
    const Real hi = s.x[i].dot(up);
    for (Index k = s.nl.begin(i); k < s.nl.end(i); ++k) {
      const Index j = s.nl.index[k];
      if (s.nl.r2[k] > adj2 || !moving(kind[j]) || !surface[j]) continue;
      if (hi >= s.x[j].dot(up) - tol) {
        extra[i] = 1;
        return;
      }
    }
  });
  for (Index i = 0; i < n; ++i) surface[i] |= extra[i];
}

template <int D>
void PressureSolver<D>::assemble(const PpeInput<D>& in, const std::vector<Real>& p) {
  solved_ = false;  // (the preconditioner is the last system's until solve() prepares it)
  const auto& s = in.s;
  const auto& num = in.num;
  const Index n = static_cast<Index>(in.kind.size());
  const Real dt = in.dt, dt2 = dt * dt;
  const Real a_lap = 2.0 * D / (s.lambda * s.n0);
  const Real alpha_dt2 = num.alpha / dt2;

  auto is_unknown = [&](Index i) { return in.kind[i] != Kind::Dummy && !in.dirichlet[i]; };
  // The unknowns numbered in particle order, on threads: each block counts its unknowns, then
  // numbers them from the sum of the blocks before it (the serial numbering for any threads).
  unknown_of_.resize(static_cast<size_t>(n));
  particle_of_.resize(static_cast<size_t>(n));  // (cut to m below)
  const int nt = par::block_count(n);
  block_sum_.assign(static_cast<size_t>(nt), 0);
  par::blocks(
      n,
      [&](const par::Block& blk) {
        Index c = 0;
        for (Index i = blk.b; i < blk.e; ++i) c += is_unknown(i) ? 1 : 0;
        Index next = par::sum_before(blk, block_sum_, c);
        for (Index i = blk.b; i < blk.e; ++i) {
          unknown_of_[i] = is_unknown(i) ? next : -1;
          if (unknown_of_[i] >= 0) particle_of_[next++] = i;
        }
      },
      nt);
  Index m = 0;
  for (const Index c : block_sum_) m += c;
  particle_of_.resize(static_cast<size_t>(m));
  const auto pc = pick_preconditioner<D>(num.preconditioner, in.kind);
  // Row layout. For IC(0), MIC(0) and Jacobi: the diagonal first, then the neighbours in list
  // order. For AMG: the neighbours of lower unknown index, the diagonal, the higher ones (each part
  // in list order), so that the multigrid's Gauss-Seidel sweeps read the fine level in place
  // instead of from a reordered copy (amg.hpp).
  const bool partitioned = pc == config::Preconditioner::Amg;
  a_.n = m;
  a_.offset.assign(static_cast<size_t>(m) + 1, 0);
  // For AMG, each row's diagonal position (csr_matrix.hpp), first its count of lower entries.
  a_.diag_pos.resize(partitioned ? static_cast<size_t>(m) : 0);
  // Row lengths, then their running sum: within each block, then moved by the blocks before.
  const int mt = par::block_count(m);
  block_sum_.assign(static_cast<size_t>(mt), 0);
  par::blocks(
      m,
      [&](const par::Block& blk) {
        Index sum = 0;
        for (Index r = blk.b; r < blk.e; ++r) {
          const Index i = particle_of_[r];
          Index c = 1, lo = 0;
          for (Index k = s.nl.begin(i); k < s.nl.end(i); ++k) {
            const Index u = unknown_of_[s.nl.index[k]];
            if (u >= 0 && s.w(k) > 0.0) {
              ++c;
              lo += u < r ? 1 : 0;
            }
          }
          sum += c;
          a_.offset[r + 1] = sum;
          if (partitioned) a_.diag_pos[r] = lo;
        }
        const Index base = par::sum_before(blk, block_sum_, sum);
        if (base != 0)
          for (Index r = blk.b; r < blk.e; ++r) a_.offset[r + 1] += base;
      },
      mt);
  a_.col.resize(static_cast<size_t>(a_.offset[m]));
  a_.val.resize(static_cast<size_t>(a_.offset[m]));
  a_.diag.resize(static_cast<size_t>(m));
  b_.resize(static_cast<size_t>(m));
  xk_.resize(static_cast<size_t>(m));

  const bool rhs_pn = num.compressibility_rhs == config::CompressibilityRhs::PreviousPressure;
  const bool mixed = num.source == config::SourceTerm::Mixed;
  const auto& n_src = (num.density_at == config::DensityAt::StepStart) ? in.n_start : in.n_star;

  // The rows read through plain pointers, taken once and captured by value: reached through the
  // references of in and s (or captured by reference), the compiler reloaded them at every pair
  // (paper/fluid2 on one thread: the assembly and solve 1.209 -> 1.165 s to t = 0.3 s).
  const Index* nb_begin = s.nl.offset.data();
  const Index* nb = s.nl.index.data();
  const Real* nb_r2 = s.nl.r2.data();
  const Kind* kind = in.kind.data();
  const Vec<D>* x = s.x.data();
  const Vec<D>* u_star = in.u_star.data();
  const Real* rho = in.rho.data();
  const Index* unknown = unknown_of_.data();
  const Index* row_begin = a_.offset.data();
  Index* lower = partitioned ? a_.diag_pos.data() : nullptr;
  Index* col = a_.col.data();
  Real* val = a_.val.data();
  const Real re2 = s.re2, inv_re2 = s.inv_re2;
  const bool row_flux = num.wall_row_flux;
  par::for_each(m, [&, nb_begin, nb, nb_r2, kind, x, u_star, rho, unknown, row_begin, lower, col,
                    val, re2, inv_re2, row_flux](Index r) {
    const Index i = particle_of_[r];
    Index w = row_begin[r];
    const Index diag_pos = partitioned ? w + lower[r] : w;
    Index w_hi = diag_pos + 1;  // next upper entry when partitioned
    if (!partitioned) ++w;
    Real diag = alpha_dt2;
    // The mixed source's divergence of u* is summed in the same pass over the neighbours, in
    // the order and with the terms of source_divergence (ops::divergence), bit for bit.
    const bool wall_row = kind[i] == Kind::Wall;
    const Vec<D> xi = x[i], ui = u_star[i];
    const Real rho_i = rho[i];
    Real div = 0.0;
    for (Index k = nb_begin[i]; k < nb_begin[i + 1]; ++k) {
      const Index j = nb[k];
      const Real r2 = nb_r2[k];
      const Real wk = kernel::weight_r2(r2, re2, inv_re2);
      const Kind kj = kind[j];
      if (mixed) {
        const Real f = flux_factor(row_flux, wall_row, kj);
        if (f != 0.0) div += ops::divergence_term<D>(f, u_star[j] - ui, x[j] - xi, wk, r2);
      }
      if (kj == Kind::Dummy) continue;
      if (wk <= 0.0) continue;
      const Real c = a_lap * wk * 2.0 / (rho_i + rho[j]);
      diag += c;
      const Index uj = unknown[j];
      if (uj >= 0) {
        Index& at = (partitioned && uj > r) ? w_hi : w;
        col[at] = uj;
        val[at] = -c;
        ++at;
      }
    }
    col[diag_pos] = r;
    val[diag_pos] = diag;
    a_.diag[r] = diag;
    if (partitioned) lower[r] = diag_pos;

    Real rhs;  // right-hand side of the original (unflipped) equation
    if (mixed) {
      const Real divergence = div * D / s.n0;  // as ops::divergence returns it
      rhs = divergence / dt - num.gamma / dt2 * (n_src[i] - s.n0) / s.n0;
    } else {
      rhs = -(in.n_star[i] - s.n0) / (s.n0 * dt2);
    }
    b_[r] = -rhs + (rhs_pn ? alpha_dt2 * p[i] : 0.0);
    xk_[r] = p[i];
  });
  pc_ = pc;
}

template <int D>
PpeReport PressureSolver<D>::solve(const PpeInput<D>& in, std::vector<Real>& p) {
  assemble(in, p);
  const auto& num = in.num;
  const Index n = static_cast<Index>(in.kind.size());
  const Index m = a_.n;
  PpeReport rep;
  rep.unknowns = m;
  rep.preconditioner = pc_;
  SolverOptions opt{num.ppe_tolerance, num.ppe_max_iterations, rep.preconditioner};
  const bool amg = pc_ == config::Preconditioner::Amg;
  if (!amg) hierarchy_rows_.clear();
  if (amg && hierarchy_rows_.size() == static_cast<size_t>(n) &&
      hierarchy_age_ < num.amg_setup_interval) {
    reuse_map_.resize(static_cast<size_t>(m));
    par::for_each(m, [&](Index r) { reuse_map_[r] = hierarchy_rows_[particle_of_[r]]; });
    opt.amg_reuse = &reuse_map_;
  }
  rep.solve = cg_.solve(a_, b_, xk_, opt);
  int spent = 0;
  if (rep.solve.multigrid == SolveReport::Multigrid::Reused && !rep.solve.converged) {
    // The kept levels did not get there: the solve again from the same start (P^n, which p
    // still holds), with a new hierarchy (the iterations of both counted).
    spent = rep.solve.iterations;
    par::for_each(m, [&](Index r) { xk_[r] = p[particle_of_[r]]; });
    opt.amg_reuse = nullptr;
    rep.solve = cg_.solve(a_, b_, xk_, opt);
  }
  track_multigrid(rep.solve, num.amg_setup_interval);
  rep.solve.iterations += spent;
  solved_ = true;
  write_pressure(p);
  return rep;
}

template <int D>
void PressureSolver<D>::track_multigrid(const SolveReport& s, int interval) {
  if (s.multigrid == SolveReport::Multigrid::Built) {
    ++multigrid_setups_;
    hierarchy_age_ = 1;
    setup_iterations_ = s.iterations;
    hierarchy_rows_ = unknown_of_;
  } else if (s.multigrid == SolveReport::Multigrid::Reused) {
    ++multigrid_reuses_;
    ++hierarchy_age_;
    hierarchy_rows_ = unknown_of_;
    if (s.iterations > kReuseGrowth * setup_iterations_ + 1) hierarchy_age_ = interval;
  }
}

template <int D>
void PressureSolver<D>::write_pressure(std::vector<Real>& p) const {
  std::fill(p.begin(), p.end(), 0.0);
  par::for_each(a_.n, [&](Index r) { p[particle_of_[r]] = std::max<Real>(0.0, xk_[r]); });
}

template <int D>
PpeReport PressureSolver<D>::resolve(const PpeInput<D>& in, const std::vector<Vec<D>>& du,
                                     std::vector<Real>& p) {
  const auto& num = in.num;
  const Index m = a_.n;
  PpeReport rep;
  rep.unknowns = m;
  rep.preconditioner = pc_;
  if (num.source != config::SourceTerm::Mixed) {  // no velocity in the source: p stands
    rep.solve.converged = true;
    return rep;
  }
  if (!solved_ || du.size() != in.kind.size() || b_.size() != static_cast<size_t>(m))
    throw std::logic_error("PressureSolver::resolve: no matching solve() before");
  // b = -rhs: the source's divergence term grows by div(du)/dt.
  par::for_each(m, [&](Index r) { b_[r] -= source_divergence(in, du, particle_of_[r]) / in.dt; });
  SolverOptions opt{num.ppe_tolerance, num.ppe_max_iterations, pc_};
  opt.prepared = true;
  rep.solve = cg_.solve(a_, b_, xk_, opt);
  // (A solve() that returned early for b = 0 left no preconditioner: this one built it.)
  track_multigrid(rep.solve, num.amg_setup_interval);
  write_pressure(p);
  return rep;
}

template <int D>
std::vector<std::pair<Index, Real>> PressureSolver<D>::largest_residuals(int count) const {
  Real bnorm = 0.0;
  for (const Real v : b_) bnorm += v * v;
  bnorm = std::sqrt(bnorm);
  auto rows = largest_residual_rows(a_, b_, xk_, count);
  for (auto& [row, r] : rows) {
    row = particle_of_[row];
    if (bnorm > 0.0) r /= bnorm;
  }
  return rows;
}

template void detect_free_surface<2>(const ops::Support<2>&, const std::vector<Kind>&,
                                     const std::vector<Real>&, Real, int, const config::Numerics&,
                                     const Vec<2>&, Real, std::vector<std::uint8_t>&);
template void detect_free_surface<3>(const ops::Support<3>&, const std::vector<Kind>&,
                                     const std::vector<Real>&, Real, int, const config::Numerics&,
                                     const Vec<3>&, Real, std::vector<std::uint8_t>&);
template class PressureSolver<2>;
template class PressureSolver<3>;

}  // namespace talus::pressure
