#pragma once
// Long calls from Python run with the GIL released, on a worker thread, while the calling
// thread looks at Python's signals every 50 ms: Ctrl-C then raises KeyboardInterrupt
// within a second instead of waiting for the plan, flight or campaign to end. The library
// stops through its StopToken (core/stop_token.hpp), as the command line's SIGINT does,
// so the interrupted call leaves nothing half-written behind.
//
// Each calling thread keeps one worker for its whole life: a new thread per call would
// start every plan on a cold malloc arena and cost a page fault per fresh allocation,
// which measured up to a fifth of a city plan (bench/python/plan_overhead.py).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include <pybind11/pybind11.h>

#include "uavplan/core/stop_token.hpp"

namespace uavplan::python {

/// One thread that runs the calls of the thread that owns it, one at a time.
class CallWorker {
 public:
  CallWorker() : thread_([this] { serve(); }) {}
  ~CallWorker() {
    {
      const std::lock_guard lock(mutex_);
      closing_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  CallWorker(const CallWorker&) = delete;
  CallWorker& operator=(const CallWorker&) = delete;

  void start(std::function<void()> task) {
    {
      const std::lock_guard lock(mutex_);
      task_ = std::move(task);
      done_ = false;
    }
    wake_.notify_all();
  }
  /// True once the task has finished; waits at most `timeout`.
  bool wait_for(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return finished_.wait_for(lock, timeout, [this] { return done_; });
  }

 private:
  void serve() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return closing_ || task_; });
      if (!task_) return;  // closing, nothing left to run
      std::function<void()> task = std::move(task_);
      task_ = nullptr;
      lock.unlock();
      task();
      lock.lock();
      done_ = true;
      finished_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  std::function<void()> task_;
  bool done_ = true;
  bool closing_ = false;
  std::thread thread_;
};

template <class Work>
auto interruptible_call(Work&& work) -> decltype(work(StopToken{})) {
  using Result = decltype(work(StopToken{}));
  thread_local CallWorker worker;
  std::atomic<int> stop_flag{0};
  std::optional<Result> result;
  std::exception_ptr error;
  bool interrupted = false;
  {
    pybind11::gil_scoped_release released;
    worker.start([&] {
      try {
        result.emplace(work(StopToken(&stop_flag)));
      } catch (...) { error = std::current_exception(); }
    });
    while (!worker.wait_for(std::chrono::milliseconds(50))) {
      if (interrupted) continue;
      const pybind11::gil_scoped_acquire held;
      // Runs the Python-level handlers (only in the main thread); -1 when one raised.
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        stop_flag.store(SIGINT, std::memory_order_relaxed);
      }
    }
  }
  // The handler's exception (KeyboardInterrupt) is still set on this thread.
  if (interrupted) throw pybind11::error_already_set();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

}  // namespace uavplan::python
