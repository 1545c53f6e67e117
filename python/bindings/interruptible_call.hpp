#pragma once
// Long calls from Python run with the GIL released, on a worker thread, while the calling
// thread looks at Python's signals every 50 ms: Ctrl-C then raises KeyboardInterrupt
// within a second instead of waiting for the plan, flight or campaign to end. The library
// stops through its StopToken (core/stop_token.hpp), as the command line's SIGINT does,
// so the interrupted call leaves nothing half-written behind.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include <pybind11/pybind11.h>

#include "uavplan/core/stop_token.hpp"

namespace uavplan::python {

template <class Work>
auto interruptible_call(Work&& work) -> decltype(work(StopToken{})) {
  using Result = decltype(work(StopToken{}));
  std::atomic<int> stop_flag{0};
  std::optional<Result> result;
  std::exception_ptr error;
  bool interrupted = false;
  {
    pybind11::gil_scoped_release released;
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    std::thread worker([&] {
      try {
        result.emplace(work(StopToken(&stop_flag)));
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        pybind11::gil_scoped_acquire held;
        // Runs the Python-level handlers (only in the main thread); -1 when one raised.
        if (PyErr_CheckSignals() != 0) interrupted = true;
      }
      if (interrupted) stop_flag.store(SIGINT, std::memory_order_relaxed);
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  // The handler's exception (KeyboardInterrupt) is still set on this thread.
  if (interrupted) throw pybind11::error_already_set();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

}  // namespace uavplan::python
