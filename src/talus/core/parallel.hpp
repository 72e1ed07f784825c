#pragma once
// The one place where threads are started. Loops are over particle indices; every reduction is
// computed per-thread in a fixed static partition and combined in thread order, so results are
// reproducible for a given thread count.
//
// The threads are Talus's own (a persistent pool, parallel.cpp), not OpenMP's regions: on this
// project's virtual machines an OpenMP parallel region cost about 4 us and a barrier 2 us, against
// about 1 us and 0.7 us for the pool, and the paper-size cases run about a hundred loops a step.
// OpenMP's settings are kept: the thread count is OMP_NUM_THREADS (or set_threads, or --threads)
// within OMP_THREAD_LIMIT, and OMP_WAIT_POLICY chooses how an idle thread waits (parallel.cpp).
#include <algorithm>
#include <exception>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "talus/core/types.hpp"

namespace talus::par {

// Loops shorter than this run on the calling thread: starting the pool's threads for a loop costs
// about a microsecond, and on a loaded machine a thread that has lost its core costs milliseconds.
inline constexpr Index kParallelMin = 1024;

// The most threads a loop may have at all (OMP_THREAD_LIMIT; 1 in a build without OpenMP).
inline int thread_limit() {
#ifdef _OPENMP
  return std::max(1, omp_get_thread_limit());
#else
  return 1;
#endif
}

// The threads a loop may get: OMP_NUM_THREADS (or set_threads), within the thread limit
// (OMP_THREAD_LIMIT).
inline int max_threads() {
#ifdef _OPENMP
  return std::min(omp_get_max_threads(), thread_limit());
#else
  return 1;
#endif
}

inline void set_threads(int n) {
#ifdef _OPENMP
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

namespace detail {
// The team a loop asking for nt threads gets: nt, or 1 inside a run (a loop within a loop runs on
// the thread that meets it, as a nested OpenMP region would) and inside a OneThread scope.
int team(int nt);
// Runs fn(ctx, t) for t in [0, nt) at once, t = 0 on the calling thread and the others on the
// pool's threads, and returns when every one has returned, rethrowing the first exception (by
// order of arrival). nt must be team(nt) and at least 2.
void run(int nt, void (*fn)(void*, int), void* ctx);
// Waits until every thread of the current run has called it (the run's barrier).
void barrier();

// Whether the calling thread's loops run on it alone (inside a run, or a OneThread scope).
bool one_thread();
void set_one_thread(bool on);

template <class F>
void run(int nt, F& f) {
  run(
      nt, [](void* c, int t) { (*static_cast<F*>(c))(t); }, &f);
}
}  // namespace detail

// While it lives (and `on`), every loop the calling thread starts runs on that thread alone: for a
// phase whose heavy part is serial (the triangular sweeps of an incomplete-Cholesky solve), where
// vectors split between the threads' caches would have to cross between the cores at every
// serial pass.
class OneThread {
 public:
  explicit OneThread(bool on) : was_(detail::one_thread()) {
    if (on) detail::set_one_thread(true);
  }
  ~OneThread() { detail::set_one_thread(was_); }
  OneThread(const OneThread&) = delete;
  OneThread& operator=(const OneThread&) = delete;

 private:
  bool was_;
};

// The contiguous block [b, e) of [0, n) that block t of nt covers (the static partition of
// for_each, reduce and blocks).
inline void block_range(Index n, int t, int nt, Index& b, Index& e) {
  const Index chunk = (n + nt - 1) / nt;
  b = std::min<Index>(n, chunk * t);
  e = std::min<Index>(n, b + chunk);
}

// The team of a loop of n (for_each, reduce, and blocks(n, body)): one thread below the parallel
// threshold, inside another loop or in a OneThread scope.
inline int team_for(Index n) {
  return n < kParallelMin ? 1 : detail::team(max_threads());
}

// body(i) for i in [0, n), static schedule (one contiguous block of i per thread).
// A short loop runs on the calling thread: starting the pool's threads costs about a microsecond.
template <class F>
void for_each(Index n, F&& body) {
  const int nt = team_for(n);
  if (nt <= 1) {
    for (Index i = 0; i < n; ++i) body(i);
    return;
  }
  auto part = [&](int t) {
    Index b = 0, e = 0;
    block_range(n, t, nt, b, e);
    for (Index i = b; i < e; ++i) body(i);
  };
  detail::run(nt, part);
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

// One block of a `blocks` loop: rows [b, e), block t of count (the team that runs the loop).
struct Block {
  int t = 0, count = 1;
  Index b = 0, e = 0;
  // Waits for every block of the loop (between phases that read each other's blocks); nothing
  // with a single block.
  void sync() const {
    if (count > 1) detail::barrier();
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
// the calling thread without the pool); returns the number of blocks, the team's size, which is
// 1 inside another loop. For loops whose rows depend on each other within a
// block (Gauss-Seidel sweeps), whose result then depends on the thread count and is the serial
// one on one thread; and, with nt, for loops whose rows are too few for the threshold but heavy.
// An exception thrown by body is rethrown after the loop (the first one, by thread order of
// arrival); a body that throws must not call sync().
template <class F>
int blocks(Index n, F&& body, int nt) {
  nt = nt <= 1 ? 1 : detail::team(std::min(nt, thread_limit()));
  if (nt <= 1) {
    body(Block{0, 1, Index{0}, n});
    return 1;
  }
  auto part = [&](int t) {
    Block blk{t, nt, 0, 0};
    block_range(n, t, nt, blk.b, blk.e);
    body(blk);
  };
  detail::run(nt, part);
  return nt;
}
template <class F>
int blocks(Index n, F&& body) {
  return blocks(n, body, block_count(n));
}

// Deterministic reduction: each thread reduces a contiguous static block, blocks are combined in
// order. combine(a, b) must be associative.
template <class T, class F, class C>
T reduce(Index n, T init, F&& value, C&& combine) {
  const int nt = team_for(n);
  if (nt == 1) {  // the same arithmetic as one block below, without the threads or the vector
    T acc = init;
    for (Index i = 0; i < n; ++i) acc = combine(acc, value(i));
    return combine(init, acc);
  }
  std::vector<T> part(static_cast<size_t>(nt), init);
  auto one = [&](int t) {
    Index b = 0, e = 0;
    block_range(n, t, nt, b, e);
    T acc = init;
    for (Index i = b; i < e; ++i) acc = combine(acc, value(i));
    part[static_cast<size_t>(t)] = acc;
  };
  detail::run(nt, one);
  T acc = init;
  for (const T& p : part) acc = combine(acc, p);
  return acc;
}

// Per-block partial sums of a `blocks` loop, combined in block order as reduce combines its
// blocks: when the loop's blocks are reduce's (team_for(n) of them), the total is par::sum's bit
// for bit. Each block's entry on its own cache line (the threads write them side by side).
class BlockSums {
 public:
  static constexpr int kWidth = 4;  // sums a block holds
  // Room for `count` blocks, their sums zero.
  void reset(int count) { sums_.assign(static_cast<size_t>(count), Line{}); }
  Real& at(int block, int k = 0) { return sums_[static_cast<size_t>(block)].v[k]; }
  // Sum k over the first `count` blocks, in block order from 0.
  Real total(int count, int k = 0) const {
    Real acc = 0.0;
    for (int q = 0; q < count; ++q) acc += sums_[static_cast<size_t>(q)].v[k];
    return acc;
  }

 private:
  struct alignas(64) Line {
    Real v[kWidth] = {0.0, 0.0, 0.0, 0.0};
  };
  std::vector<Line> sums_;
};

template <class F>
Real sum(Index n, F&& value) {
  return reduce<Real>(n, 0.0, value, [](Real a, Real b) { return a + b; });
}
template <class F>
Real max(Index n, F&& value) {
  return reduce<Real>(n, 0.0, value, [](Real a, Real b) { return std::max(a, b); });
}

}  // namespace talus::par
