#pragma once
// Batch calls split their rows over the machine's cores (the GIL is released by the
// caller). Small batches stay on one thread: starting a thread costs ~20 µs.
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace weldcpp::bindings {

// Calls body(begin, end) on contiguous chunks of [0, n), one chunk per thread.
template <class Body>
void parallel_for(std::ptrdiff_t n, Body&& body, std::ptrdiff_t min_chunk = 2048) {
  const std::ptrdiff_t cores = std::max(1u, std::thread::hardware_concurrency());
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

}  // namespace weldcpp::bindings
