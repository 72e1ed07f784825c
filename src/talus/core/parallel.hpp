#pragma once
// The one place where OpenMP appears. Loops are over particle indices; every reduction is
// computed per-thread in a fixed static partition and combined in thread order, so results are
// reproducible for a given thread count.
#include <algorithm>
#include <exception>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "talus/core/types.hpp"

namespace talus::par {

// Loops shorter than this run on the calling thread: a parallel region costs microseconds, and
// on a loaded machine a spinning OpenMP thread that has lost its core costs milliseconds.
inline constexpr Index kParallelMin = 8192;

// The threads a parallel region may get: OMP_NUM_THREADS (or set_threads), within the thread
// limit (OMP_THREAD_LIMIT).
inline int max_threads() {
#ifdef _OPENMP
  return std::max(1, std::min(omp_get_max_threads(), omp_get_thread_limit()));
#else
  return 1;
#endif
}

// Whether the runtime may give a parallel region fewer threads than asked for (OMP_DYNAMIC).
inline bool dynamic_teams() {
#ifdef _OPENMP
  return omp_get_dynamic() != 0;
#else
  return false;
#endif
}

inline void set_threads(int n) {
#ifdef _OPENMP
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

// body(i) for i in [0, n), static schedule.
// A short loop does not enter the OpenMP runtime at all (a parallel region with a false `if`
// clause still costs a call into it, which shows at a few thousand particles).
template <class F>
void for_each(Index n, F&& body) {
  if (n < kParallelMin) {
    for (Index i = 0; i < n; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) body(i);
}

// The number of blocks `blocks` cuts [0, n) into: one below the parallel threshold.
inline int block_count(Index n) {
  return n >= kParallelMin ? max_threads() : 1;
}

// The team for a loop that does about `work` units in all (matrix entries, pairs): a loop of
// few rows may still be worth the threads when its rows are long. Below 4 kParallelMin units,
// one thread.
inline int team_for_work(size_t work) {
  return work >= 4 * static_cast<size_t>(kParallelMin) ? max_threads() : 1;
}

// The contiguous block [b, e) of [0, n) that block t of nt covers (the static partition of
// reduce, and of blocks below).
inline void block_range(Index n, int t, int nt, Index& b, Index& e) {
  const Index chunk = (n + nt - 1) / nt;
  b = std::min<Index>(n, chunk * t);
  e = std::min<Index>(n, b + chunk);
}

// One block of a `blocks` loop: rows [b, e), block t of count (the team that runs the loop).
struct Block {
  int t = 0, count = 1;
  Index b = 0, e = 0;
  // Waits for every block of the loop (between phases that read each other's blocks); nothing
  // with a single block, so a serial loop never enters the OpenMP runtime.
  void sync() const {
    if (count > 1) {
#pragma omp barrier
    }
  }
};

// Inside a `blocks` body: the sum of `value` over the blocks before this one (an exclusive scan
// across the team, in block order). Every block of the loop must call it, as it waits for all of
// them; shared[t] holds block t's value after it (shared: at least blk.count entries). It writes
// before its barrier and reads after it, so a second call on the same buffer in the same loop
// needs a blk.sync() between the two.
template <class T>
T sum_before(const Block& blk, std::vector<T>& shared, T value) {
  shared[static_cast<size_t>(blk.t)] = value;
  blk.sync();
  T base{};
  for (int q = 0; q < blk.t; ++q) base += shared[static_cast<size_t>(q)];
  return base;
}

// body(Block) once for each contiguous block of [0, n), block t on thread t of a team of at most
// nt threads (block_count(n) when nt is not given: one block below the parallel threshold, run on
// the calling thread without the OpenMP runtime); returns the number of blocks, the team's size,
// which the runtime may make smaller than nt. For loops whose rows depend on each other within a
// block (Gauss-Seidel sweeps), whose result then depends on the thread count and is the serial
// one on one thread; and, with nt, for loops whose rows are too few for the threshold but heavy.
// An exception thrown by body is rethrown after the region (the first one, by thread order of
// arrival); a body that throws must not call sync().
template <class F>
int blocks(Index n, F&& body, int nt) {
  if (nt <= 1) {
    body(Block{0, 1, Index{0}, n});
    return 1;
  }
  int team = 1;
  std::exception_ptr error;
#pragma omp parallel num_threads(nt)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num(), nth = omp_get_num_threads();
#else
    const int t = 0, nth = 1;
#endif
    if (t == 0) team = nth;
    Block blk{t, nth, 0, 0};
    block_range(n, t, nth, blk.b, blk.e);
    try {
      body(blk);
    } catch (...) {
#pragma omp critical(talus_par_blocks_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  return team;
}
template <class F>
int blocks(Index n, F&& body) {
  return blocks(n, body, block_count(n));
}

// Deterministic reduction: each thread reduces a contiguous static block, blocks are combined in
// order. combine(a, b) must be associative.
template <class T, class F, class C>
T reduce(Index n, T init, F&& value, C&& combine) {
  const int nt = n >= kParallelMin ? max_threads() : 1;
  if (nt == 1) {  // the same arithmetic as one block below, without the runtime or the vector
    T acc = init;
    for (Index i = 0; i < n; ++i) acc = combine(acc, value(i));
    return combine(init, acc);
  }
  std::vector<T> part(static_cast<size_t>(nt), init);
#pragma omp parallel num_threads(nt)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num();
    const int nth = omp_get_num_threads();
#else
    const int t = 0, nth = 1;
#endif
    const Index chunk = (n + nth - 1) / nth;
    const Index b = std::min<Index>(n, chunk * t), e = std::min<Index>(n, b + chunk);
    T acc = init;
    for (Index i = b; i < e; ++i) acc = combine(acc, value(i));
    part[static_cast<size_t>(t)] = acc;
  }
  T acc = init;
  for (const T& p : part) acc = combine(acc, p);
  return acc;
}

template <class F>
Real sum(Index n, F&& value) {
  return reduce<Real>(n, 0.0, value, [](Real a, Real b) { return a + b; });
}
template <class F>
Real max(Index n, F&& value) {
  return reduce<Real>(n, 0.0, value, [](Real a, Real b) { return std::max(a, b); });
}

}  // namespace talus::par
