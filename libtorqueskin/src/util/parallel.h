// A minimal deterministic parallel-for: [0, n) is cut into contiguous chunks, one per thread; each
// index is processed exactly once by fn(i), so results written per index do not depend on timing.
#pragma once
#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace tsk {

inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw ? static_cast<int>(hw) : 1;
}

template <typename Fn>
void parallel_for(size_t n, int threads, Fn fn) {
  const size_t t = std::min<size_t>(std::max(1, threads), std::max<size_t>(n, 1));
  if (t <= 1) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(t);
  for (size_t w = 0; w < t; ++w)
    pool.emplace_back([&, w] {
      try {
        for (size_t i = n * w / t; i < n * (w + 1) / t; ++i) fn(i);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace tsk
