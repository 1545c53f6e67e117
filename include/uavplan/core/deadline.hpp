#pragma once
// The steady clock in seconds: a deadline from a budget, and the time since or until an
// instant, for every budget and latency the planners, replanners and simulator keep.
#include <chrono>
#include <cmath>

namespace uavplan {

/// `start` plus `seconds`; the clock's last instant for an infinite, NaN or too large
/// budget (a plain duration_cast overflows there and lands in the past, which would turn
/// "no limit" into "already spent"), `start` for a negative one.
inline std::chrono::steady_clock::time_point deadline_after(std::chrono::steady_clock::time_point start,
                                                            double seconds) {
  using Clock = std::chrono::steady_clock;
  if (!(seconds > 0.0)) return seconds <= 0.0 ? start : Clock::time_point::max();
  // A century is beyond every budget here and far inside the clock's range.
  constexpr double century_s = 100.0 * 365.25 * 86400.0;
  if (!(seconds < century_s)) return Clock::time_point::max();
  return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

/// Seconds elapsed since `t0` on the steady clock.
inline double seconds_since(std::chrono::steady_clock::time_point t0) noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Seconds left until `t` (negative once it has passed).
inline double seconds_until(std::chrono::steady_clock::time_point t) noexcept {
  return std::chrono::duration<double>(t - std::chrono::steady_clock::now()).count();
}

}  // namespace uavplan
