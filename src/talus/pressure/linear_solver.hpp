#pragma once
// Symmetric positive definite system in compressed rows and a preconditioned conjugate-gradient
// solver. The matrix of the pressure Poisson equation is built directly in this form.
#include <utility>
#include <vector>

#include "talus/config/case.hpp"
#include "talus/core/parallel.hpp"
#include "talus/core/types.hpp"
#include "talus/pressure/amg.hpp"
#include "talus/pressure/csr_matrix.hpp"

namespace talus::pressure {

struct SolveReport {
  int iterations = 0;
  Real residual = 0.0;  // |b - A x| / |b| at exit (0 when b = 0)
  bool converged = false;
  // The multigrid of this solve: a new hierarchy, or the last one's coarse levels reused
  // (SolverOptions::amg_reuse); None for another preconditioner, a prepared solve, or b = 0.
  enum class Multigrid { None, Built, Reused } multigrid = Multigrid::None;
};

struct SolverOptions {
  Real tolerance = 1e-8;
  int max_iterations = 2000;
  config::Preconditioner preconditioner = config::Preconditioner::Jacobi;
  // The preconditioner of the last solve() or prepare() was built for this matrix: use it as it
  // is (a second right-hand side).
  bool prepared = false;
  // AMG, not prepared: keep the last hierarchy's coarse levels, row r of this matrix taking row
  // (*amg_reuse)[r] of its fine prolongation (Amg::reuse), instead of building a new one.
  const std::vector<Index>* amg_reuse = nullptr;
};

// The rows of A x = b with the largest |b_i - (A x)_i|, largest first, at most `count` of them,
// each with that residual (a non-finite residual ranks above every finite one). Names the
// particles of a pressure solve that did not converge.
std::vector<std::pair<Index, Real>> largest_residual_rows(const CsrMatrix& a,
                                                          const std::vector<Real>& b,
                                                          const std::vector<Real>& x, int count);

// Solves A x = b starting from x (warm start). Deterministic for a given thread count.
class ConjugateGradient {
 public:
  // Calls prepare(a, opt.preconditioner), then iterates. Auto is resolved by the matrix size with
  // the 2D threshold here (the pressure solver resolves it by the particle kinds first).
  SolveReport solve(const CsrMatrix& a, const std::vector<Real>& b, std::vector<Real>& x,
                    const SolverOptions& opt);
  // Builds the preconditioner for a (IC(0) factor, multigrid hierarchy; nothing for Jacobi).
  // Public so that its cost can be measured on its own.
  void prepare(const CsrMatrix& a, config::Preconditioner p);
  // The multigrid hierarchy of the last prepare() with Preconditioner::Amg.
  const Amg& amg() const { return amg_; }

 private:
  // Copies A's strict lower triangle into l_offset_ / l_col_ / l_val_ (columns ascending).
  void lower_pattern(const CsrMatrix& a);
  void order_rcm(const CsrMatrix& a);  // perm_, perm_inv_
  void factor_ic0(const CsrMatrix& a);
  void factor_mic0(const CsrMatrix& a);
  // z = M^-1 r; returns r.z (summed as par::sum sums it).
  Real apply_preconditioner(const CsrMatrix& a, const std::vector<Real>& r, std::vector<Real>& z,
                            config::Preconditioner p);
  std::vector<Real> r_, z_, p_, q_;
  // The blocks' partial sums of solve()'s fused loops and of Jacobi's r.z; each loop writes its
  // blocks' entries before it reads them, so they share it.
  par::BlockSums sums_;
  // Incomplete Cholesky IC(0): lower factor in the pattern of A's lower triangle.
  std::vector<Index> l_offset_, l_col_;
  // IC(0)'s pivots in l_diag_; MIC(0)'s inverse pivots in l_inv_diag_ (IC(0) divides: its
  // results stay bit for bit).
  std::vector<Real> l_val_, l_diag_, l_inv_diag_;
  std::vector<Index> pos_;  // factorisation scratch
  // MIC(0): the factor by columns (column k: rows c_row_, values c_val_ from c_offset_[k]),
  // in the order of perm_ (factor row k is matrix row perm_[k]).
  std::vector<Index> c_offset_, c_row_;
  std::vector<Real> c_val_;
  std::vector<Real> m_diag_;  // the diagonal being reduced
  std::vector<Index> perm_, perm_inv_;
  std::vector<Index> rcm_start_, rcm_seeds_;  // ordering scratch
  std::vector<Real> perm_work_;               // the sweeps' vector in the factor's order
  Amg amg_;
  bool ready_ = false;  // prepare() has run since the last solve() that returned early
};

}  // namespace talus::pressure
