#include "uavplan/reports/simulation_json.hpp"

#include <algorithm>
#include <cmath>

#include "uavplan/reports/report_json.hpp"

namespace uavplan {

namespace {

nlohmann::json point(const Vec3& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }

}  // namespace

nlohmann::json to_json(const DetectionRecord& r) {
  return {{"name", r.name},
          {"kind", r.kind},
          {"detection", r.detection},
          {"time_s", r.time_s},
          {"position", point(r.position)},
          {"distance_m", r.distance_m},
          {"action", std::string(to_string(r.action))},
          {"added_exposure_m", r.added_exposure_m},
          {"violations_on_remaining_plan", r.violations},
          {"no_reaction_distance", r.no_reaction_distance}};
}

nlohmann::json to_json(const ContingencyRecord& r) {
  nlohmann::json out = {{"time_s", r.time_s},
                        {"position", point(r.position)},
                        {"action", std::string(to_string(r.action))},
                        {"reason", r.reason}};
  if (r.radius_m > 0.0) {
    out["hold_centre"] = point(r.centre);
    out["hold_radius_m"] = r.radius_m;
  }
  if (r.decision_s > 0.0) out["decision_s"] = r.decision_s;
  return out;
}

nlohmann::json to_json(const ReplanAttempt& a) {
  return {{"planner", a.planner},
          {"global", a.global},
          {"goal_index", a.goal_index},
          {"local_goal", point(a.local_goal)},
          {"max_length_m", a.max_length_m},
          {"status", a.status},
          {"stop_reason", a.stop_reason},
          {"latency_s", a.latency_s},
          {"iterations", a.iterations},
          {"evaluations", a.evaluations},
          {"detour_cost", to_json(a.detour_cost)},
          {"detour_points", a.detour_points},
          {"accepted", a.accepted},
          {"reason", a.reason}};
}

nlohmann::json to_json(const ReplanRecord& r) {
  nlohmann::json attempts = nlohmann::json::array();
  for (const auto& a : r.attempts) attempts.push_back(to_json(a));
  return {{"index", r.index},
          {"time_s", r.time_s},
          {"position", point(r.position)},
          {"causes", r.causes},
          {"cause_kinds", r.cause_kinds},
          {"trigger", r.trigger},
          {"local_start", point(r.local_start)},
          {"approach_from", point(r.approach_from)},
          {"lead_distance_m", r.lead_distance_m},
          {"accepted", r.accepted},
          {"reason", r.reason},
          {"latency_s", r.latency_s},
          {"decision_s", r.decision_s},
          {"decision_cpu_s", r.decision_cpu_s},
          {"late", r.late},
          {"asked_s", r.asked_s},
          {"contact_s", r.contact_s},
          {"budget_s", r.budget_s},
          {"iterations", r.iterations},
          {"detour_cost", to_json(r.detour_cost)},
          {"replaced_cost", to_json(r.replaced_cost)},
          {"attempts", attempts}};
}

nlohmann::json simulation_events_json(const SimulationResult& result) {
  nlohmann::json detections = nlohmann::json::array();
  for (const auto& d : result.detections) detections.push_back(to_json(d));
  nlohmann::json replans = nlohmann::json::array();
  for (const auto& r : result.replans) replans.push_back(to_json(r));
  nlohmann::json contingencies = nlohmann::json::array();
  for (const auto& c : result.contingencies) contingencies.push_back(to_json(c));
  return {{"detections", detections}, {"replans", replans}, {"contingencies", contingencies}};
}

nlohmann::json to_json(const ReplanStatistics& s) {
  return {{"events", s.events},
          {"accepted", s.accepted},
          {"failed", s.failed},
          {"replanner_calls", s.calls},
          {"latency_mean_s", s.latency_mean_s},
          {"latency_max_s", s.latency_max_s},
          {"call_latency_max_s", s.call_latency_max_s},
          {"decision_max_s", s.decision_max_s},
          {"iterations_total", s.iterations_total},
          {"late", s.late},
          {"global_fallbacks", s.global_fallbacks}};
}

nlohmann::json simulation_summary_json(const SimulationResult& r) {
  return {{"status", std::string(to_string(r.status))},
          {"reason", r.reason},
          {"success", r.success()},
          {"safe", r.safe()},
          {"unavoidable_event", r.had_unavoidable_event()},
          {"contingency",
           r.contingencies.empty() ? std::string("none") : std::string(to_string(r.contingencies.back().action))},
          {"flight_time_s", r.flight_time_s},
          {"max_range_m", r.max_range_m},
          {"flown",
           {{"samples", r.flown.size()},
            {"length_m", r.flown_length_m},
            {"cost", to_json(r.flown_cost)},
            {"verdict", to_json(r.flown_verdict)},
            {"max_cross_track_m", r.max_cross_track_m},
            {"max_above_plan_m", r.max_above_plan_m},
            {"max_below_plan_m", r.max_below_plan_m}}},
          {"final_waypoints",
           {{"waypoints", r.final_waypoints.size()},
            {"length_m", polyline_length_m(r.final_waypoints)},
            {"cost", to_json(r.final_waypoints_cost)},
            {"verdict", to_json(r.final_waypoints_verdict)}}},
          {"detections", r.detections.size()},
          {"replanning", to_json(replan_statistics(r))}};
}

}  // namespace uavplan
