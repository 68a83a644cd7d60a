#pragma once
// Long calls that cannot poll a stop flag, with the GIL released and Ctrl-C working
// (issue 16, audit gap 6): loading a mesh (assimp's import, then FCL's BVH build: a
// 2-million-triangle STL took 40 s holding the GIL, SIGINT ignored), parsing a URDF,
// building a robot's collision model. None of them can stop half-way, so they cannot use
// run_released (released.hpp), which waits for its worker to stop.
//
// Here the work runs on a detached worker thread that owns everything it touches (its
// inputs are copied in, its result is handed over through a shared job). The calling
// thread waits with the GIL released, waking every 20 ms to run Python's signal handlers.
// On KeyboardInterrupt it gives the work up and raises at once; the worker finishes
// alone and frees its result; nothing it did reaches the caller (a mesh given up on is
// never added to the scene). The module's exit hook waits for such workers (a worker
// still inside assimp while the libraries' statics are destroyed could call assimp's
// destroyed logger); a second Ctrl-C stops that wait.
#include <pybind11/pybind11.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

namespace weldcpp::bindings {

namespace py = pybind11;

// Workers given up on and still running. Never destroyed: it must outlive every worker.
struct AbandonedWorkers {
  std::mutex m;
  std::condition_variable cv;
  int running = 0;
  static AbandonedWorkers& get() {
    static AbandonedWorkers* a = new AbandonedWorkers;
    return *a;
  }
};

// work() (returning a Result; it must not touch Python) on a worker thread, as above.
// What work throws is rethrown here, in the calling thread.
template <class Result, class Work>
Result run_abandonable(Work work) {
  struct Job {
    std::mutex m;
    std::condition_variable cv;
    bool done = false, abandoned = false;
    std::optional<Result> result;
    std::exception_ptr error;
  };
  auto job = std::make_shared<Job>();
  std::thread([job, work = std::move(work)]() mutable {
    std::optional<Result> result;
    std::exception_ptr error;
    try {
      result.emplace(work());
    } catch (...) {
      error = std::current_exception();
    }
    bool abandoned = false;
    {
      std::lock_guard<std::mutex> lock(job->m);
      job->done = true;
      abandoned = job->abandoned;
      if (!abandoned) {
        job->result = std::move(result);
        job->error = error;
      }
      job->cv.notify_one();
    }
    if (abandoned) {
      result.reset();  // freed here: the caller is gone
      auto& a = AbandonedWorkers::get();
      std::lock_guard<std::mutex> lock(a.m);
      --a.running;
      a.cv.notify_all();
    }
  }).detach();

  bool signalled = false;
  {
    py::gil_scoped_release release;
    std::unique_lock<std::mutex> lock(job->m);
    while (!job->cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return job->done; })) {
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        signalled = PyErr_CheckSignals() != 0;  // leaves the handler's exception set
      }
      lock.lock();
      if (signalled) {
        if (!job->done) {
          job->abandoned = true;
          auto& a = AbandonedWorkers::get();
          std::lock_guard<std::mutex> count(a.m);
          ++a.running;
        }
        break;
      }
    }
  }
  if (signalled) throw py::error_already_set();
  if (job->error) std::rethrow_exception(job->error);
  return std::move(*job->result);
}

// The exit hook: wait for the abandoned workers, or until a second Ctrl-C.
inline void wait_for_abandoned_workers() {
  auto& a = AbandonedWorkers::get();
  py::gil_scoped_release release;
  std::unique_lock<std::mutex> lock(a.m);
  while (!a.cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return a.running == 0; })) {
    lock.unlock();
    bool signalled = false;
    {
      py::gil_scoped_acquire gil;
      signalled = PyErr_CheckSignals() != 0;
      if (signalled) PyErr_Clear();  // the user insists: exit now
    }
    if (signalled) return;
    lock.lock();
  }
}

}  // namespace weldcpp::bindings
