#pragma once
#include <string>
#include <vector>

namespace uavplan::plot {

/// A "nice" step (1, 2 or 5 times a power of ten) giving about target_count intervals
/// over [low, high].
double nice_tick_step(double low, double high, int target_count) noexcept;

/// The multiples of nice_tick_step that lie inside [low, high] (a small tolerance keeps
/// the ends). Empty for an empty or non-finite range.
std::vector<double> nice_ticks(double low, double high, int target_count);

/// Tick label with just enough decimals for the step ("0", "2.5", "0.25").
std::string format_tick(double value, double step);

}  // namespace uavplan::plot
