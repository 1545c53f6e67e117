#pragma once
// What one flight's replanning came to, counted from its records (the "replanning" part
// of metrics.json, reports/simulation_json.hpp, and `uavplan compare`'s table).
#include <cstddef>

#include "uavplan/sim/flight_simulator.hpp"

namespace uavplan {

/// Replanning statistics over one flight: events, accepted, failed, replanner calls and
/// their latency (mean / max, seconds), iterations.
struct ReplanStatistics {
  std::size_t events = 0;
  std::size_t accepted = 0;
  std::size_t failed = 0;
  std::size_t calls = 0;
  double latency_mean_s = 0.0;  ///< per replanning event (all its attempts)
  double latency_max_s = 0.0;
  double call_latency_max_s = 0.0;  ///< slowest single replanner call
  /// Slowest whole decision (ReplanRecord::decision_s, a retry from a hold's too).
  double decision_max_s = 0.0;
  std::size_t iterations_total = 0;
  std::size_t late = 0;
  std::size_t global_fallbacks = 0;  ///< events solved by the global fallback
};
ReplanStatistics replan_statistics(const SimulationResult& result);

}  // namespace uavplan
