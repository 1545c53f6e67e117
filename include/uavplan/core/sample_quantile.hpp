#pragma once
// The two quantile rules the reports use, named so a table says which it printed.
#include <span>

namespace uavplan {

/// Linear interpolation between order statistics (Hyndman and Fan's type 7, NumPy's
/// default): the median of an even count is the mean of the middle two. For statistics of
/// J and ratios. NaN when `values` is empty.
double interpolated_quantile(std::span<const double> values, double q);

/// The smallest value with at least a fraction q of the values at or below it (the
/// nearest-rank rule, type 1): always a value that occurred, so a p99 latency is one a
/// replan really took. NaN when `values` is empty.
double nearest_rank_quantile(std::span<const double> values, double q);

}  // namespace uavplan
