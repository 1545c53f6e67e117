#pragma once
// JSON forms of a flight simulation (events.json and the "flight" part of metrics.json
// written by `uavplan run`; docs/simulation.md describes every key).
#include <nlohmann/json.hpp>

#include "uavplan/sim/flight_simulator.hpp"
#include "uavplan/sim/replan_statistics.hpp"

namespace uavplan {

nlohmann::json to_json(const DetectionRecord& record);
nlohmann::json to_json(const ReplanAttempt& attempt);
nlohmann::json to_json(const ReplanRecord& record);
nlohmann::json to_json(const ContingencyRecord& record);

/// {"detections": [...], "replans": [...], "contingencies": [...]}
nlohmann::json simulation_events_json(const SimulationResult& result);

nlohmann::json to_json(const ReplanStatistics& stats);

/// ExportedMission status, flown path (verdict, cost, length, time, deviations), final waypoints
/// (verdict, cost) and the replanning statistics.
nlohmann::json simulation_summary_json(const SimulationResult& result);

}  // namespace uavplan
