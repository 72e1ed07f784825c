#pragma once
// For unit tests: the thread count set for a scope and restored after it.
#include "talus/core/parallel.hpp"

namespace talus::test {

struct Threads {
  int before;
  explicit Threads(int n) : before(par::max_threads()) { par::set_threads(n); }
  ~Threads() { par::set_threads(before); }
  Threads(const Threads&) = delete;
  Threads& operator=(const Threads&) = delete;
};

}  // namespace talus::test
