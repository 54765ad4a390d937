// A minimal deterministic parallel-for: [0, n) is cut into contiguous chunks, one per thread; each
// index is processed exactly once by fn(i), so results written per index do not depend on timing.
#pragma once
#include <algorithm>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace tsk {

inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw ? static_cast<int>(hw) : 1;
}

// `progress(fraction)`, when given, is called from the first worker about a hundred times: its share of
// the work stands for the whole (the chunks are equal).
template <typename Fn>
void parallel_for(size_t n, int threads, Fn fn, const std::function<void(double)>& progress = {}) {
  const size_t t = std::min<size_t>(std::max(1, threads), std::max<size_t>(n, 1));
  const size_t first_chunk = std::max<size_t>(n / t, 1);
  const size_t step = std::max<size_t>(1, first_chunk / 100);
  auto run = [&](size_t w) {
    const size_t begin = n * w / t, end = n * (w + 1) / t;
    for (size_t i = begin; i < end; ++i) {
      fn(i);
      if (w == 0 && progress && (i + 1) % step == 0) progress(static_cast<double>(i + 1) / first_chunk);
    }
  };
  if (t <= 1) {
    run(0);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(t);
  for (size_t w = 0; w < t; ++w)
    pool.emplace_back([&, w] {
      try {
        run(w);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace tsk
