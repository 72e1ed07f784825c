// The thread pool behind talus::par: every index once, reductions in block order, the barrier,
// exceptions, loops within loops, and teams that change between loops.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../threads.hpp"
#include "talus/core/parallel.hpp"

namespace talus {
namespace {

using test::Threads;

TEST(Parallel, ForEachVisitsEveryIndexOnceOnEveryTeam) {
  // Teams of 1-4 threads (more than the cores is allowed), below and above the threshold: each
  // index is visited exactly once, and above the threshold by more than one thread.
  for (const int nt : {1, 2, 3, 4}) {
    const Threads threads(nt);
    for (const Index n : {Index{0}, Index{7}, par::kParallelMin - 1, 3 * par::kParallelMin + 5}) {
      std::vector<int> hits(static_cast<size_t>(n), 0);
      std::vector<std::thread::id> who(static_cast<size_t>(n));
      par::for_each(n, [&](Index i) {
        ++hits[static_cast<size_t>(i)];
        who[static_cast<size_t>(i)] = std::this_thread::get_id();
      });
      for (Index i = 0; i < n; ++i) ASSERT_EQ(hits[static_cast<size_t>(i)], 1) << nt << " " << n;
      if (n > 0) {  // (a thread limit may give fewer threads than asked for)
        const bool several = who.front() != who.back();
        EXPECT_EQ(several, par::max_threads() > 1 && n >= par::kParallelMin)
            << nt << " threads, n = " << n;
      }
    }
  }
}

TEST(Parallel, ReduceCombinesTheBlocksInOrder) {
  // A floating-point sum depends on its order in the last bits: the team's sum must equal, bit
  // for bit, the blocks' sums added in block order, computed here on one thread.
  const Index n = 2 * par::kParallelMin + 3;
  auto digit = [](Index i) { return static_cast<double>(i % 2); };
  auto value = [](Index i) { return 1e-3 * static_cast<double>(i) + 1e-9 / (1.0 + i); };
  for (const int nt : {1, 2, 3}) {
    const Threads threads(nt);
    const double got = par::sum(n, value);
    double want = 0.0;
    const int blocks = par::block_count(n);
    for (int t = 0; t < blocks; ++t) {
      Index b = 0, e = 0;
      par::block_range(n, t, blocks, b, e);
      double acc = 0.0;
      for (Index i = b; i < e; ++i) acc += value(i);
      want += acc;
    }
    EXPECT_EQ(got, want) << nt << " threads";
    EXPECT_EQ(par::max(n, digit), 1.0);
  }
}

TEST(Parallel, BlockSumsOfTheLoopsBlocksAreParSumBitForBit) {
  // The conjugate gradients sum their dot products inside their own loops, per block, and take
  // the totals from BlockSums: on the blocks of par::blocks(n, ...) the total must equal
  // par::sum's bit for bit (the summands' last bits depend on the order), on every team.
  const Index n = 2 * par::kParallelMin + 3;
  auto value = [](Index i) { return 1e-3 * static_cast<double>(i) + 1e-9 / (1.0 + i); };
  for (const int nt : {1, 2, 3}) {
    const Threads threads(nt);
    const int team = par::team_for(n);
    par::BlockSums sums;
    sums.reset(team);
    const int ran = par::blocks(n, [&](const par::Block& blk) {
      double acc = 0.0;
      for (Index i = blk.b; i < blk.e; ++i) acc += value(i);
      sums.at(blk.t, 2) = acc;
    });
    ASSERT_EQ(ran, team) << nt << " threads";
    EXPECT_EQ(sums.total(team, 2), par::sum(n, value)) << nt << " threads";
    EXPECT_EQ(sums.total(team, 0), 0.0);
  }
}

TEST(Parallel, BlocksSyncSeesEveryBlocksWritesAndCountsTheTeam) {
  // Each block writes its rows, syncs, then reads the rows of the next block: only a barrier
  // that waits for every block makes every read see the written value. Repeated, so that a
  // barrier that let one thread through early would show. Three threads first, then two: the
  // pool keeps its third thread, which then sits out each loop (and its barriers).
  const Index n = 4 * par::kParallelMin;
  for (const int nt : {3, 2}) {
    const Threads threads(nt);
    std::vector<int> a(static_cast<size_t>(n));
    for (int round = 1; round <= 200; ++round) {
      std::atomic<int> wrong{0};
      const int team = par::blocks(
          n,
          [&](const par::Block& blk) {
            for (Index i = blk.b; i < blk.e; ++i) a[static_cast<size_t>(i)] = round;
            blk.sync();
            const Index next = blk.e % n;
            if (a[static_cast<size_t>(next)] != round) ++wrong;
            blk.sync();
            for (Index i = blk.b; i < blk.e; ++i) a[static_cast<size_t>(i)] = -round;
          },
          nt);
      ASSERT_EQ(team, std::min(nt, par::thread_limit()));
      ASSERT_EQ(wrong.load(), 0) << nt << " threads, round " << round;
    }
  }
}

TEST(Parallel, AnExceptionInAnyBlockIsRethrownAndThePoolGoesOn) {
  const Threads threads(2);
  if (par::max_threads() < 2) GTEST_SKIP() << "no second thread (a thread limit)";
  const Index n = 2 * par::kParallelMin;
  for (const int thrower : {0, 1}) {
    EXPECT_THROW(par::blocks(
                     n,
                     [&](const par::Block& blk) {
                       if (blk.t == thrower) throw std::runtime_error("block failed");
                     },
                     2),
                 std::runtime_error)
        << "thrown by block " << thrower;
    std::atomic<Index> count{0};
    par::for_each(n, [&](Index) { ++count; });
    EXPECT_EQ(count.load(), n) << "the loop after block " << thrower << " threw";
  }
}

TEST(Parallel, ALoopWithinALoopRunsOnTheThreadThatMeetsIt) {
  // As a nested OpenMP region would: the inner loop gets a team of one (so an inner `blocks`
  // with sync cannot wait for threads that are busy in the outer loop), and every index of both
  // loops is still visited once.
  const Threads threads(2);
  if (par::max_threads() < 2) GTEST_SKIP() << "no second thread (a thread limit)";
  const Index n = par::kParallelMin;
  std::vector<std::atomic<int>> inner_hits(static_cast<size_t>(2 * n));
  std::atomic<int> inner_teams{0};
  const int outer = par::blocks(
      2 * n,
      [&](const par::Block& blk) {
        const int team = par::blocks(
            blk.e - blk.b,
            [&](const par::Block& in) {
              for (Index i = in.b; i < in.e; ++i) ++inner_hits[static_cast<size_t>(blk.b + i)];
              in.sync();
            },
            2);
        inner_teams += team;
      },
      2);
  EXPECT_EQ(outer, 2);
  EXPECT_EQ(inner_teams.load(), 2);  // two outer blocks, each inner loop a team of one
  for (const auto& h : inner_hits) ASSERT_EQ(h.load(), 1);
}

TEST(Parallel, OneThreadScopeKeepsLoopsOnTheCallingThreadUntilItEnds) {
  const Threads threads(2);
  if (par::max_threads() < 2) GTEST_SKIP() << "no second thread (a thread limit)";
  const Index n = 4 * par::kParallelMin;
  auto threads_used = [&] {
    std::vector<std::thread::id> who(static_cast<size_t>(n));
    par::for_each(n, [&](Index i) { who[static_cast<size_t>(i)] = std::this_thread::get_id(); });
    return who.front() == who.back() ? 1 : 2;
  };
  EXPECT_EQ(threads_used(), 2);
  {
    const par::OneThread one(true);
    EXPECT_EQ(threads_used(), 1);
    EXPECT_EQ(par::blocks(n, [](const par::Block& blk) { blk.sync(); }), 1);
    {
      const par::OneThread inner(false);  // off: leaves the outer scope's setting alone
      EXPECT_EQ(threads_used(), 1);
    }
    EXPECT_EQ(threads_used(), 1);
  }
  EXPECT_EQ(threads_used(), 2);
  {
    const par::OneThread off(false);
    EXPECT_EQ(threads_used(), 2);
  }
}
}  // namespace
}  // namespace talus
