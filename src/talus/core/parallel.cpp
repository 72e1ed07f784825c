// The thread pool behind talus::par (parallel.hpp).
//
// The pool's threads stay alive between loops. A loop is published by a new generation, a
// counter with the loop's team size in its low bits; each thread of the team waits for the next
// generation, runs its part and counts itself done, and a thread outside the team (left from an
// earlier, larger team) waits on; the calling thread runs part 0 and waits for the count. How a
// waiting thread waits follows OMP_WAIT_POLICY, as OpenMP's own threads would:
//   - unset: it spins for 0.1-0.3 ms (kSpins pauses), then sleeps in the kernel
//     (std::atomic::wait, a futex) until it is woken, so that a step's loops (microseconds apart)
//     find the threads awake and an idle program, or one that has lost its cores to other
//     processes, does not burn them;
//   - `active`: it spins until there is work (the lowest latency on a machine of one's own);
//   - `passive`: it sleeps at once (the least CPU time on a shared machine).
#include "talus/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>

namespace talus::par::detail {

namespace {

enum class WaitPolicy { spin_then_sleep, active, passive };

WaitPolicy wait_policy_from_env() {
  const char* v = std::getenv("OMP_WAIT_POLICY");
  if (v == nullptr) return WaitPolicy::spin_then_sleep;
  std::string s(v);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (s == "active") return WaitPolicy::active;
  if (s == "passive") return WaitPolicy::passive;
  return WaitPolicy::spin_then_sleep;
}

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// Spins of cpu_relax() before a waiting thread sleeps: 0.1-0.3 ms (a pause is 10-40 ns).
constexpr int kSpins = 1 << 13;

// Waits until a holds a value other than old and returns it. A thread that goes to sleep counts
// itself in sleepers first, so that the writer, which changes a before it reads sleepers
// (both sequentially consistent), either sees the sleeper and wakes it or is seen by it.
template <class T>
T await_change(const std::atomic<T>& a, T old, std::atomic<int>& sleepers, WaitPolicy policy) {
  if (policy == WaitPolicy::active) {
    for (;;) {
      const T v = a.load(std::memory_order_acquire);
      if (v != old) return v;
      cpu_relax();
    }
  }
  if (policy == WaitPolicy::spin_then_sleep) {
    for (int i = 0; i < kSpins; ++i) {
      const T v = a.load(std::memory_order_acquire);
      if (v != old) return v;
      cpu_relax();
    }
  }
  sleepers.fetch_add(1, std::memory_order_seq_cst);
  T v;
  while ((v = a.load(std::memory_order_seq_cst)) == old) a.wait(old, std::memory_order_seq_cst);
  sleepers.fetch_sub(1, std::memory_order_seq_cst);
  return v;
}

// Wakes whoever sleeps on a, after a (sequentially consistent) change of a.
template <class T>
void wake(std::atomic<T>& a, std::atomic<int>& sleepers) {
  if (sleepers.load(std::memory_order_seq_cst) > 0) a.notify_all();
}

// Adds `by` to a and wakes whoever sleeps on it.
template <class T>
void bump(std::atomic<T>& a, T by, std::atomic<int>& sleepers) {
  a.fetch_add(by, std::memory_order_seq_cst);
  wake(a, sleepers);
}

thread_local bool t_in_run = false;

// A generation holds the loop's team size in its low bits: teams up to 65 535 threads.
constexpr int kTeamBits = 16;
constexpr std::uint64_t kTeamMask = (std::uint64_t{1} << kTeamBits) - 1;

class Pool {
 public:
  // Never destroyed: its threads wait (or sleep) until the process ends, so that a loop run
  // from a static destructor or an atexit handler, or a std::exit called inside a loop, finds
  // the pool still there instead of one being torn down (still reachable: no leak for the
  // leak checker).
  static Pool& instance() {
    static Pool& pool = *new Pool;
    return pool;
  }

  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  void run(int nt, void (*fn)(void*, int), void* ctx) {
    const std::lock_guard<std::mutex> lock(run_mutex_);
    grow(nt - 1);
    fn_ = fn;
    ctx_ = ctx;
    nt_ = nt;
    error_ = nullptr;
    done_.store(0, std::memory_order_relaxed);
    // The next generation, with the team in its low bits: a thread reads both in one load, so
    // one outside this team never mistakes a later loop's team for this one's. (Publishes the
    // fields above to the team.)
    const std::uint64_t next = ((gen_.load(std::memory_order_relaxed) >> kTeamBits) + 1)
                                   << kTeamBits |
                               static_cast<std::uint64_t>(nt);
    gen_.store(next, std::memory_order_seq_cst);
    wake(gen_, gen_sleepers_);
    part(0);
    const int helpers = nt - 1;
    int d = done_.load(std::memory_order_acquire);
    while (d != helpers) d = await_change(done_, d, done_sleepers_, policy_);
    if (error_) {
      std::exception_ptr e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
  }

  void barrier() {
    const std::uint32_t g = bar_gen_.load(std::memory_order_acquire);
    if (bar_count_.fetch_add(1, std::memory_order_acq_rel) == nt_ - 1) {
      bar_count_.store(0, std::memory_order_relaxed);
      bump(bar_gen_, 1u, bar_sleepers_);
    } else {
      await_change(bar_gen_, g, bar_sleepers_, policy_);
    }
  }

 private:
  Pool() : policy_(wait_policy_from_env()) {}

  void grow(int workers) {
    const std::uint64_t seen = gen_.load(std::memory_order_relaxed);
    while (static_cast<int>(threads_.size()) < workers) {
      const int w = static_cast<int>(threads_.size()) + 1;
      threads_.emplace_back([this, w, seen] { work(w, seen); });
      threads_.back().detach();  // (the pool is never destroyed; the process ends them)
    }
  }

  void part(int t) {
    t_in_run = true;
    try {
      fn_(ctx_, t);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
    t_in_run = false;
  }

  void work(int w, std::uint64_t seen) {
    for (;;) {
      seen = await_change(gen_, seen, gen_sleepers_, policy_);
      if (w >= static_cast<int>(seen & kTeamMask)) continue;  // not in this loop's team
      part(w);
      bump(done_, 1, done_sleepers_);
    }
  }

  const WaitPolicy policy_;
  std::mutex run_mutex_;  // one loop at a time, whichever thread starts it
  std::vector<std::thread> threads_;
  // The current loop: written by the calling thread before it publishes gen_, read by the team
  // after it.
  void (*fn_)(void*, int) = nullptr;
  void* ctx_ = nullptr;
  int nt_ = 0;
  std::mutex error_mutex_;
  std::exception_ptr error_;
  // Each counter on its own cache line: the threads spin on them.
  alignas(64) std::atomic<std::uint64_t> gen_{0};
  alignas(64) std::atomic<int> gen_sleepers_{0};
  alignas(64) std::atomic<int> done_{0};
  alignas(64) std::atomic<int> done_sleepers_{0};
  alignas(64) std::atomic<int> bar_count_{0};
  alignas(64) std::atomic<std::uint32_t> bar_gen_{0};
  alignas(64) std::atomic<int> bar_sleepers_{0};
};

}  // namespace

int team(int nt) {
  return t_in_run ? 1 : std::clamp(nt, 1, static_cast<int>(kTeamMask));
}

bool one_thread() {
  return t_in_run;
}

void set_one_thread(bool on) {
  t_in_run = on;
}

void run(int nt, void (*fn)(void*, int), void* ctx) {
  Pool::instance().run(nt, fn, ctx);
}

void barrier() {
  Pool::instance().barrier();
}

}  // namespace talus::par::detail
