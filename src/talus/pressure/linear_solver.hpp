#pragma once
// Symmetric positive definite system in compressed rows and a preconditioned conjugate-gradient
// solver. The matrix of the pressure Poisson equation is built directly in this form.
#include <utility>
#include <vector>

#include "talus/config/case.hpp"
#include "talus/core/types.hpp"

namespace talus::pressure {

struct CsrMatrix {
  Index n = 0;
  std::vector<Index> offset;  // n + 1
  std::vector<Index> col;
  std::vector<Real> val;
  std::vector<Real> diag;  // A_ii, kept apart for the preconditioner

  void multiply(const std::vector<Real>& x, std::vector<Real>& y) const;
};

struct SolveReport {
  int iterations = 0;
  Real residual = 0.0;  // |b - A x| / |b| at exit (0 when b = 0)
  bool converged = false;
};

struct SolverOptions {
  Real tolerance = 1e-8;
  int max_iterations = 2000;
  config::Preconditioner preconditioner = config::Preconditioner::Jacobi;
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
  SolveReport solve(const CsrMatrix& a, const std::vector<Real>& b, std::vector<Real>& x,
                    const SolverOptions& opt);

 private:
  void factor_ic0(const CsrMatrix& a);
  void apply_preconditioner(const CsrMatrix& a, const std::vector<Real>& r, std::vector<Real>& z,
                            config::Preconditioner p) const;
  std::vector<Real> r_, z_, p_, q_;
  // Incomplete Cholesky IC(0): lower factor in the pattern of A's lower triangle.
  std::vector<Index> l_offset_, l_col_;
  std::vector<Real> l_val_, l_diag_;
};

}  // namespace talus::pressure
