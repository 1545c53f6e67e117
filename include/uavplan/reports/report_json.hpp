#pragma once
// JSON forms of the report types, shared by every command that writes metrics.json, so
// the verdict and statistics read the same everywhere.
#include <limits>

#include <nlohmann/json.hpp>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/planners/global_planner.hpp"
#include "uavplan/vehicle/violation.hpp"

namespace uavplan {

nlohmann::json to_json(const Violation& v);
/// {"feasible": bool, "violation_count": n, "violations": [...], "length_m", ...}
/// The verdict, its violations listed up to most_violations (every one counted, by kind:
/// a 10^6-sample track breaking a limit everywhere is a count, not a 300 MB list).
nlohmann::json to_json(const ValidationReport& report,
                       std::size_t most_violations = std::numeric_limits<std::size_t>::max());
nlohmann::json to_json(const CostBreakdown& cost);
nlohmann::json to_json(const PlanStats& stats);
/// status, reason, stats, cost, verdict (not the trajectory itself).
nlohmann::json to_json(const PlanResult& result);

}  // namespace uavplan
