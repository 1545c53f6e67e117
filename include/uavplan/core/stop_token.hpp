#pragma once
// A request to stop long work early (the command line sets it on SIGINT/SIGTERM).
#include <atomic>

namespace uavplan {

/// Read-only view of a stop flag owned by the caller; default-constructed it never stops.
/// Any non-zero value is a stop request (the command line stores the signal number). Long
/// loops (searches, DE generations, simulation steps, campaign flights) poll it and end as
/// if their time budget had just run out, the way OMPL's termination condition ends a
/// solve: the result is incomplete and the caller who asked for the stop discards it.
/// Unlike std::stop_source::request_stop, setting the flag is async-signal-safe (a
/// lock-free atomic store), which is why the library takes this and not std::stop_token.
class StopToken {
 public:
  StopToken() = default;
  explicit StopToken(const std::atomic<int>* flag) noexcept : flag_(flag) {}

  bool stop_requested() const noexcept { return flag_ != nullptr && flag_->load(std::memory_order_relaxed) != 0; }

 private:
  const std::atomic<int>* flag_ = nullptr;
};

}  // namespace uavplan
