#include "uavplan/reports/report_json.hpp"

#include <cmath>

namespace uavplan {

namespace {
// JSON has no infinity: an unbounded limit is written as null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

nlohmann::json to_json(const Violation& v) {
  return {{"kind", std::string(to_string(v.kind))},
          {"segment", v.segment},
          {"where", {finite_or_null(v.where.x()), finite_or_null(v.where.y()), finite_or_null(v.where.z())}},
          {"amount", finite_or_null(v.amount)}};
}

nlohmann::json to_json(const ValidationReport& report, std::size_t most_violations) {
  nlohmann::json violations = nlohmann::json::array();
  nlohmann::json by_kind = nlohmann::json::object();
  for (std::size_t i = 0; i < report.violations.size(); ++i) {
    const Violation& v = report.violations[i];
    if (i < most_violations) violations.push_back(to_json(v));
    const std::string kind(to_string(v.kind));
    by_kind[kind] = by_kind.value(kind, std::size_t{0}) + 1;
  }
  return {{"feasible", report.feasible()},
          {"validated", report.validated},
          {"violation_count", report.violations.size()},
          {"violations_by_kind", by_kind},
          {"violations", violations},
          {"length_m", report.length_m},
          {"max_range_m", finite_or_null(report.max_range_m)},
          {"min_clearance_m", finite_or_null(report.min_clearance_m)}};
}

nlohmann::json to_json(const CostBreakdown& cost) {
  return {{"length_m", cost.length_m}, {"exposure_m", cost.exposure_m}, {"cost_j", cost.total}};
}

nlohmann::json to_json(const PlanStats& s) {
  return {{"wall_time_s", s.wall_time_s},
          {"nodes_expanded", s.nodes_expanded},
          {"nodes_generated", s.nodes_generated},
          {"nodes_refused", s.nodes_refused},
          {"nodes_range_pruned", s.nodes_range_pruned},
          {"open_peak", s.open_peak}};
}

nlohmann::json to_json(const PlanResult& r) {
  return {{"status", std::string(to_string(r.status))},
          {"reason", r.reason},
          {"waypoints", r.trajectory.size()},
          {"stats", to_json(r.stats)},
          {"cost", to_json(r.cost)},
          {"verdict", to_json(r.verdict)}};
}

}  // namespace uavplan
