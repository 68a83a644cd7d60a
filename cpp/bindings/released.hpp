#pragma once
// Long C++ calls with the GIL released and Ctrl-C working (issue 16).
//
// A long call runs on a worker thread while the calling thread waits, waking every 20 ms
// to run Python's signal handlers (PyErr_CheckSignals, with the GIL, from the calling
// thread only: Python runs handlers in the main thread). On KeyboardInterrupt (or any
// exception a handler raises) it sets the stop flag that the core's loops poll
// (weldcpp::poll_stop), waits for the worker to stop and raises that exception. Whatever
// the work throws is caught on the worker and rethrown here, in the calling thread.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "weldcpp/parallel.hpp"

namespace weldcpp::bindings {

namespace py = pybind11;

// Below this many rows (or samples) a call runs on the calling thread: it is over before
// a Ctrl-C could matter, and a thread start (~20 µs) would cost more than the work.
constexpr py::ssize_t kLongCallRows = 4096;

// work(StopFlag) with the GIL released; on a worker thread with signal polling when `long_call`.
template <class Work>
void run_released(Work&& work, bool long_call) {
  std::atomic<bool> stop{false};
  if (!long_call) {
    py::gil_scoped_release release;
    work(StopFlag(&stop));
    return;
  }
  std::exception_ptr error;
  bool signalled = false;
  {
    py::gil_scoped_release release;
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    std::thread worker([&] {
      try {
        work(StopFlag(&stop));
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(m);
      done = true;
      cv.notify_one();
    });
    std::unique_lock<std::mutex> lock(m);
    while (!cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return done; })) {
      if (signalled) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        signalled = PyErr_CheckSignals() != 0;  // leaves the handler's exception set
      }
      if (signalled) stop.store(true, std::memory_order_relaxed);
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (signalled) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
}

}  // namespace weldcpp::bindings
