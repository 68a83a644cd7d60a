#pragma once
// Work split over the machine's cores: batch calls of the bindings (with the GIL
// released) and the postures of one seam evaluation. Small jobs stay on one thread:
// starting a thread costs ~20 µs.
//
// issue 16: no exception crosses a thread. An exception that escapes a std::thread calls
// std::terminate (the process aborts), so each worker catches what its chunk throws and
// the caller rethrows the first one after every thread has joined.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <stdexcept>
#include <thread>
#include <vector>

namespace weldcpp {

// Thrown by a long call whose caller asked it to stop (StopFlag): Ctrl-C in Python.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

// Set by the caller (another thread) to stop a long call early; loops poll it between
// samples. Null: never stopped.
using StopFlag = const std::atomic<bool>*;
inline void poll_stop(StopFlag stop) {
  if (stop && stop->load(std::memory_order_relaxed)) throw Interrupted();
}

// Calls body(begin, end) on contiguous chunks of [0, n), one chunk per thread.
// At most `max_threads` threads (0: one per core). What a chunk throws is rethrown here,
// in the calling thread, once every thread has finished.
template <class Body>
void parallel_for(std::ptrdiff_t n, Body&& body, std::ptrdiff_t min_chunk = 2048, unsigned max_threads = 0) {
  if (n <= 0) return;
  const std::ptrdiff_t cores = max_threads ? max_threads : std::max(1u, std::thread::hardware_concurrency());
  const std::ptrdiff_t threads = std::clamp<std::ptrdiff_t>(n / min_chunk, 1, cores);
  if (threads == 1) {
    body(std::ptrdiff_t(0), n);
    return;
  }
  const std::ptrdiff_t chunk = (n + threads - 1) / threads;
  std::vector<std::exception_ptr> errors(static_cast<size_t>(threads));
  auto run = [&](std::ptrdiff_t t) {
    try {
      body(t * chunk, std::min(n, (t + 1) * chunk));
    } catch (...) {
      errors[size_t(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(size_t(threads - 1));
  std::ptrdiff_t started = 1;
  try {
    for (; started < threads; ++started) pool.emplace_back(run, started);
  } catch (...) {
    // No thread to be had (std::system_error): the remaining chunks run here.
    for (std::ptrdiff_t t = started; t < threads; ++t) run(t);
  }
  run(0);
  for (auto& th : pool) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace weldcpp
