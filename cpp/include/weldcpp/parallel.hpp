#pragma once
// Work split over the machine's cores: batch calls of the bindings (with the GIL
// released) and the postures of one seam evaluation. Small jobs stay on one thread:
// starting a thread costs ~20 µs.
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace weldcpp {

// Calls body(begin, end) on contiguous chunks of [0, n), one chunk per thread.
// At most `max_threads` threads (0: one per core).
template <class Body>
void parallel_for(std::ptrdiff_t n, Body&& body, std::ptrdiff_t min_chunk = 2048, unsigned max_threads = 0) {
  const std::ptrdiff_t cores = max_threads ? max_threads : std::max(1u, std::thread::hardware_concurrency());
  const std::ptrdiff_t threads = std::clamp<std::ptrdiff_t>(n / min_chunk, 1, cores);
  if (threads == 1) {
    body(std::ptrdiff_t(0), n);
    return;
  }
  std::vector<std::thread> pool;
  const std::ptrdiff_t chunk = (n + threads - 1) / threads;
  for (std::ptrdiff_t t = 1; t < threads; ++t)
    pool.emplace_back([&, t] { body(t * chunk, std::min(n, (t + 1) * chunk)); });
  body(std::ptrdiff_t(0), std::min(n, chunk));
  for (auto& th : pool) th.join();
}

}  // namespace weldcpp
