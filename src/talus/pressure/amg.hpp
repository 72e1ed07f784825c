#pragma once
// Smoothed-aggregation algebraic multigrid (after Vanek, Mandel & Brezina 1996) as a
// preconditioner of conjugate gradients for the symmetric positive definite PPE matrix.
//
// Setup, per level: strong connections |a_ij| >= theta sqrt(a_ii a_jj) (theta halves on each
// coarser level); greedy aggregation (a root and its free strong neighbours, then every left-over
// node joins the first-pass aggregate it is most strongly tied to); tentative prolongation
// constant on each aggregate (the near null space of a Poisson operator); one damped-Jacobi sweep
// on the filtered matrix (weak entries lumped onto the diagonal) smooths it,
//   P = (I - omega D_F^-1 A_F) P_tent,  omega = 4 / (3 rho),
// rho the Gershgorin bound of the spectral radius of D_F^-1 A_F;
// Galerkin coarse operator A_c = P^T A P (P^T A_F P, sparser, was tried: at the paper size it
// took 23 instead of 10 iterations per step over a run). Coarsening stops at kCoarsest unknowns
// (or when it stalls); the coarsest level is solved by dense Cholesky.
//
// Memory: the sweeps read every level in place, its rows laid out lower part, diagonal, upper part
// (every coarse operator is reordered so after its Galerkin product; the PPE writes the fine
// matrix so for AMG); another fine matrix is swept from a reordered copy. The Galerkin product
// is formed one coarse row at a time (a row of P^T A, then times P), so A P is never stored
// (docs/performance-notes.md, "Session 8"); R = P^T is formed for it and released after it.
//
// Reuse (reuse()): the coarse levels of the last setup kept for a new fine matrix of the next
// step, its rows taking the prolongation rows of the particles they belong to. The cycle is still
// symmetric positive definite with any SPD coarse operator: on two levels it is
// B = M^-T D M^-1 + X A_c^-1 X^T with M = D + L the forward sweep and X = (I - M^-T A) P, an SPD
// part plus a positive semi-definite one (and so on down the levels). An aged hierarchy is only a
// weaker preconditioner (docs/method-choices.md, "The coarse levels kept between steps").
//
// Application: one V(1,1) cycle with a forward Gauss-Seidel sweep before and a backward sweep
// after the coarse correction. The backward sweep is the adjoint of the forward one and every
// coarse operator is symmetric positive definite and solved the same way (exactly on the
// coarsest level), so the preconditioner is symmetric positive definite and CG stays valid.
//
// Threads: the Galerkin products run row blocks in parallel when their work is large enough
// (each row summed as on one thread: the hierarchy is the same for any thread count). On levels
// of at least 4 par::kParallelMin nonzeros (par::team_for_work; a coarse level has few rows but
// long ones) the sweeps are hybrid Gauss-Seidel: each thread sweeps its own block of rows, Jacobi
// between the blocks; the restriction P^T r sums blocks of P's rows into per-thread vectors,
// added in block order (on one thread, the product with P^T in the same order). The backward hybrid
// sweep is still the adjoint of the forward one, so the cycle stays symmetric; it stays positive
// definite while D - A_cross is (A_cross: the entries coupling different blocks), which holds for
// the diagonally dominant fine PPE matrix and, with a few blocks, in practice on the coarse levels
// (not guaranteed there). The cycle therefore depends on the thread count, is the serial one on one
// thread, and is bit for bit the same for a given thread count. Aggregation and the rest of the
// setup are serial.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "talus/core/parallel.hpp"
#include "talus/core/types.hpp"
#include "talus/pressure/csr_matrix.hpp"

namespace talus::pressure {

struct AmgStats {
  int levels = 0;                  // including the fine level
  Index coarsest = 0;              // unknowns on the coarsest level
  double grid_complexity = 0;      // sum of unknowns over levels / fine unknowns
  double operator_complexity = 0;  // sum of nonzeros over levels / fine nonzeros
};

// Per-thread scratch of the Galerkin products (amg.cpp).
struct MultiplyScratch {
  std::vector<std::vector<Index>> marker, col;
  std::vector<std::vector<Real>> val;
  std::vector<std::vector<Index>> fine_mark;  // P^T A P: positions in a row of P^T A
};

// t = m^T, m having `cols` columns; rows of t list their columns in ascending order.
void transpose(const CsrMatrix& m, Index cols, CsrMatrix& t);
// c = r a p with r = p^T (r: nc x n, a: n x n, p: n x nc), the Galerkin coarse operator P^T A P,
// its diagonal also in c.diag. Each row is summed in the same order for any thread count (bit for
// bit); the row blocks run on threads above the parallel threshold.
void galerkin(const CsrMatrix& r, const CsrMatrix& a, const CsrMatrix& p, Index nc,
              MultiplyScratch& ws, CsrMatrix& c);

class Amg {
 public:
  Amg() = default;
  // The sweeps hold pointers into the hierarchy (and into the fine matrix): a copy would point
  // into the original. Moving keeps every vector's storage, so it is allowed.
  Amg(const Amg&) = delete;
  Amg& operator=(const Amg&) = delete;
  Amg(Amg&&) = default;
  Amg& operator=(Amg&&) = default;
  ~Amg() = default;

  // Builds the hierarchy for a; a must stay alive and unchanged while apply() is used.
  void setup(const CsrMatrix& a);
  // Keeps the coarse levels and smooths a in place of the fine matrix: row r of a takes row
  // map[r] of the current fine prolongation (the last setup's or reuse's; no row when -1). a
  // must stay alive and unchanged while apply() is used. Without a coarse level it calls
  // setup(a) instead and returns false.
  bool reuse(const CsrMatrix& a, const std::vector<Index>& map);
  // z = M^-1 r (one V-cycle from z = 0); r and z have a.n entries. Returns r.z, summed as
  // par::sum sums it (bit for bit), taken from the cycle's last sweep where it can be.
  Real apply(const std::vector<Real>& r, std::vector<Real>& z);
  // The same cycle split around a caller's loop over the fine rows, so that its first sweep runs
  // in that loop (the conjugate gradients' vector updates) instead of a loop of its own:
  // split_cycle(blocks) says whether the caller's blocks (par::team_for(n) of them) are the fine
  // sweep's, and readies the split; then, in each block of the caller's loop once the block's
  // rows of r are final, begin_cycle(blk, r, z) (the block's forward sweep, a wait for every
  // block, its residual and its part of the restriction); after the loop, end_cycle(r, z) for the
  // rest, returning r.z. z and r.z are apply()'s bit for bit.
  bool split_cycle(int blocks);
  void begin_cycle(const par::Block& blk, const std::vector<Real>& r, std::vector<Real>& z);
  Real end_cycle(const std::vector<Real>& r, std::vector<Real>& z);
  const AmgStats& stats() const { return stats_; }

  static constexpr Index kCoarsest = 100;  // stop coarsening at this many unknowns
  static constexpr Real kTheta = 0.08;     // strength threshold on the fine level

  // What a Gauss-Seidel sweep of one level reads: a matrix whose row i holds the entries left of
  // the diagonal in [offset[i], diag_pos[i]), the diagonal, and those right of it up to
  // offset[i + 1]; and the inverse diagonal.
  struct Sweep {
    Index n = 0;
    const Index *offset = nullptr, *diag_pos = nullptr, *col = nullptr;
    const Real *val = nullptr, *inv_diag = nullptr;
  };

 private:
  struct Level {  // the transfer from level l to l + 1 and the operator of level l + 1
    CsrMatrix p;  // prolongation, n_l x n_{l+1}
    CsrMatrix r;  // P^T, n_{l+1} x n_l, for the Galerkin product of a setup only (then released)
    CsrMatrix a;  // A_{l+1} = P^T A_l P
  };
  // Per level except the coarsest: the diagonal's position in each row of the matrix swept (the
  // level's operator, or fine_sorted_) and the inverse diagonal.
  struct Split {
    std::vector<Index> diag_pos;
    std::vector<Real> inv_diag;
  };
  const CsrMatrix& op(int l) const { return l == 0 ? *fine_ : levels_[l - 1].a; }
  // The V-cycle from level l down; with dots (level l's sweep has the fine level's blocks), the
  // per-block sums of b.x after the last sweep. Returns the team of level l's last sweep (0 on
  // the coarsest level).
  int cycle(int l, const std::vector<Real>& b, std::vector<Real>& x, par::BlockSums* dots);
  void coarse_factor(const CsrMatrix& a);
  // What the sweeps of level l read (split_[l], sweep_[l]), from its operator.
  void set_sweep(int l);
  void coarse_solve(const std::vector<Real>& b, std::vector<Real>& x) const;
  // bc = P^T t (bc sized to the coarse level).
  void restrict_residual(const CsrMatrix& p, const std::vector<Real>& t, std::vector<Real>& bc);
  // bc = the sum of the first `team` vectors of restrict_acc_, in block order.
  void add_restricted(int team, std::vector<Real>& bc);

  const CsrMatrix* fine_ = nullptr;
  std::vector<Level> levels_;  // levels_[0 .. nlev_ - 1] in use
  int nlev_ = 0;               // coarse levels
  std::vector<Split> split_;   // per level except the coarsest
  std::vector<Sweep> sweep_;   // what each level's sweeps read
  CsrMatrix fine_sorted_;      // a fine matrix not laid out for the sweeps, reordered (else empty)
  std::vector<std::vector<Real>> xw_, bw_, tw_;  // per-level workspace
  std::vector<std::vector<Index>> edge_rows_;    // per block: its rows that read other blocks'
  // Dense Cholesky factor of the coarsest operator (row-major lower triangle), or empty when the
  // coarsest level is too large and is smoothed instead.
  std::vector<Real> chol_;
  Index chol_n_ = 0;
  // Setup scratch.
  std::vector<Index> agg_, first_pass_;
  std::vector<std::uint8_t> strong_;
  std::vector<Real> dfilt_;
  std::vector<Index> row_col_;  // one row being partitioned
  std::vector<Real> row_val_;
  CsrMatrix p_next_;  // reuse(): the remapped prolongation before it replaces the fine one
  MultiplyScratch mul_;
  std::vector<std::vector<Real>> restrict_acc_;  // per-thread sums of the restriction
  par::BlockSums dots_;          // apply() and end_cycle(): the fine blocks' sums of r.z
  bool split_restrict_ = false;  // split_cycle(): the restriction in the caller's blocks,
  int split_team_ = 1;           // of which there are this many
  AmgStats stats_;
};

}  // namespace talus::pressure
