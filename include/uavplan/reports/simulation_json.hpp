#pragma once
// JSON forms of a flight simulation (events.json and the "flight" part of metrics.json
// written by `uavplan run`; docs/simulation.md describes every key).
#include <nlohmann/json.hpp>

#include "uavplan/sim/flight_simulator.hpp"

namespace uavplan {

nlohmann::json to_json(const DetectionRecord& record);
nlohmann::json to_json(const ReplanAttempt& attempt);
nlohmann::json to_json(const ReplanRecord& record);
nlohmann::json to_json(const ContingencyRecord& record);

/// {"detections": [...], "replans": [...], "contingencies": [...]}
nlohmann::json simulation_events_json(const SimulationResult& result);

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
nlohmann::json to_json(const ReplanStatistics& stats);

/// ExportedMission status, flown path (verdict, cost, length, time, deviations), final waypoints
/// (verdict, cost) and the replanning statistics.
nlohmann::json simulation_summary_json(const SimulationResult& result);

}  // namespace uavplan
