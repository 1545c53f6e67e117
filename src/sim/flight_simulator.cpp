#include "uavplan/sim/flight_simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "uavplan/sim/event_monitor.hpp"
#include "uavplan/sim/plan_repair.hpp"
#include "uavplan/sim/point_mass.hpp"

namespace uavplan {

std::string_view to_string(MissionStatus status) noexcept {
  switch (status) {
    case MissionStatus::GoalReached: return "goal-reached";
    case MissionStatus::MissedGoal: return "missed-goal";
    case MissionStatus::TimeLimit: return "time-limit";
    case MissionStatus::Crashed: return "crashed";
  }
  return "unknown";
}

std::uint64_t replan_seed(std::uint64_t mission_seed, std::size_t event_index,
                          std::size_t attempt) noexcept {
  // splitmix64 finaliser over the three inputs: distinct, well-mixed seeds per call.
  std::uint64_t z = mission_seed + 0x9E3779B97F4A7C15ULL * (event_index + 1) +
                    0xBF58476D1CE4E5B9ULL * (attempt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

using Clock = std::chrono::steady_clock;

std::string_view local_status_name(LocalStatus status) noexcept {
  switch (status) {
    case LocalStatus::Success: return "success";
    case LocalStatus::Infeasible: return "infeasible";
    case LocalStatus::Budget: return "budget";
    case LocalStatus::InvalidProblem: return "invalid-problem";
  }
  return "unknown";
}

std::string describe(const std::vector<Violation>& violations) {
  std::ostringstream out;
  std::size_t shown = 0;
  for (const Violation& v : violations) {
    if (shown++ == 3) {
      out << ", ...";
      break;
    }
    if (shown > 1) out << ", ";
    out << to_string(v.kind) << " at (" << std::lround(v.where.x()) << ", " << std::lround(v.where.y())
        << ", " << std::lround(v.where.z()) << ") by " << v.amount;
  }
  return out.str();
}

MapBounds footprint_of(const PopUpEvent& event, double min_probability, double unit_m) {
  if (event.no_fly_zone) return event.no_fly_zone->footprint_bounds();
  const Threat& t = *event.threat;
  // p = (b / (b + c dx^2 + d dy^2))^n >= P  <=>  c dx^2 + d dy^2 <= b (P^(-1/n) - 1).
  const double p = std::clamp(min_probability, 1e-9, 1.0);
  const double reach = std::max(0.0, t.b * (std::pow(p, -1.0 / t.n) - 1.0));
  const double hx = std::sqrt(reach / std::max(t.c, 1e-12)) * unit_m;
  const double hy = std::sqrt(reach / std::max(t.d, 1e-12)) * unit_m;
  return {t.x_m - hx, t.x_m + hx, t.y_m - hy, t.y_m + hy};
}

/// Everything one run mutates, so run() itself stays const and re-entrant.
struct Mission {
  std::shared_ptr<EquivalentDigitalMap> map;
  TrajectoryValidator validator;
  CostModel cost;
  std::vector<Vec3> plan;
  std::size_t target = 1;
  double max_range_m = 0.0;

  Mission(const EquivalentDigitalMap& initial, const VehicleLimits& vehicle, CostWeights weights)
      : map(std::make_shared<EquivalentDigitalMap>(initial)),
        validator(*map, vehicle),
        cost(*map, weights) {}
};

class Replanning {
 public:
  Replanning(Mission& mission, const VehicleLimits& vehicle, const SimulationOptions& options,
             const WaypointGuidance& guidance, LocalReplanner* local, GlobalPlanner* fallback,
             std::uint64_t seed)
      : m_(mission), vehicle_(vehicle), options_(options), guidance_(guidance), local_(local),
        fallback_(fallback), seed_(seed) {}

  /// Fuses the newly known events and repairs the plan if it has become unacceptable.
  void handle(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found,
              const VehicleState& state, const EventMonitor& monitor, SimulationResult& result) {
    const PlanPosition where = guidance_.locate(state.position, m_.plan, m_.target);
    const double exposure_before = check_remaining(m_.validator, m_.cost, m_.plan, where).exposure_m;
    std::vector<MapBounds> footprints;
    const std::size_t first_record = result.detections.size();
    for (std::size_t i : found) {
      const PopUpEvent& e = events[i];
      if (e.threat) m_.map->add_threat(*e.threat);
      if (e.no_fly_zone) m_.map->add_no_fly_zone(*e.no_fly_zone);
      footprints.push_back(footprint_of(e, options_.threat_influence_probability, m_.map->spec().horizontal_unit_m));
      DetectionRecord rec;
      rec.name = e.name;
      rec.kind = e.threat ? "threat" : "no-fly zone";
      rec.detection = e.detection == PopUpEvent::Detection::Sensor ? "sensor" : "broadcast";
      rec.time_s = state.time_s;
      rec.position = state.position;
      rec.distance_m = monitor.distance_m(i, state.position);
      result.detections.push_back(rec);
    }

    RemainingCheck check = check_remaining(m_.validator, m_.cost, m_.plan, where);
    const double added = check.exposure_m - exposure_before;
    std::string trigger;
    if (!check.safe()) {
      trigger = describe(check.safety);
    } else if (added > options_.exposure_threshold_fraction * remaining_length(where)) {
      trigger = "exposure +" + std::to_string(std::lround(added)) + " m over the threshold";
    }
    std::string action = "none";
    if (!trigger.empty()) {
      action = repair(events, found, state, where, check, trigger, footprints, result) ? "replanned"
                                                                                        : "replan-failed";
    }
    for (std::size_t r = first_record; r < result.detections.size(); ++r) {
      result.detections[r].action = action;
      result.detections[r].added_exposure_m = added;
      result.detections[r].violations = check.safety.size();
    }
  }

 private:
  double remaining_length(const PlanPosition& where) const {
    return polyline_length_m(m_.plan) - where.s_m;
  }

  bool repair(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found,
              const VehicleState& state, const PlanPosition& where, const RemainingCheck& check,
              const std::string& trigger, const std::vector<MapBounds>& footprints,
              SimulationResult& result) {
    ReplanRecord rec;
    rec.index = result.replans.size();
    rec.time_s = state.time_s;
    rec.position = state.position;
    for (std::size_t i : found) {
      rec.causes.push_back(events[i].name);
      rec.cause_kinds.push_back(events[i].threat ? "threat" : "no-fly zone");
    }
    rec.trigger = trigger;

    const double step_m = vehicle_.speed_mps * options_.time_step_s;
    const double lead_m = vehicle_.speed_mps * options_.replan_lead_time_s;
    std::string why;
    const auto start = choose_detour_start(m_.plan, where, lead_m, 2.0 * step_m,
                                           vehicle_.min_leg_length_m, check.first_bad_s_m, why);
    if (!start) {
      rec.reason = why;
      result.replans.push_back(std::move(rec));
      return false;
    }
    rec.local_start = start->point;
    rec.approach_from = start->approach_from;
    rec.lead_distance_m = start->s_m - where.s_m;
    const double margin = options_.influence_margin_m > 0.0 ? options_.influence_margin_m
                                                            : vehicle_.min_leg_length_m;
    const std::vector<double> s = cumulative_length_m(m_.plan);
    // Past the unsafe part by a margin, and outside every new no-fly zone; a threat's
    // footprint only counts when it made the plan too exposed rather than unsafe (its
    // reach in clearance is what the unsafe part already measures).
    std::vector<MapBounds> avoid;
    for (std::size_t k = 0; k < found.size(); ++k) {
      if (events[found[k]].no_fly_zone || check.safe()) avoid.push_back(footprints[k]);
    }
    std::optional<double> past;
    if (check.last_bad_s_m) past = *check.last_bad_s_m + margin;
    const std::vector<std::size_t> goals = candidate_local_goals(
        m_.plan, *start, past, avoid, margin, std::max<std::size_t>(options_.max_local_goal_tries, 1));

    std::size_t attempt_no = 0;
    if (local_ != nullptr) {
      for (std::size_t g : goals) {
        ReplanAttempt attempt;
        attempt.planner = std::string(local_->name());
        attempt.goal_index = g;
        attempt.local_goal = m_.plan[g];
        const Vec3 depart = depart_point(m_.plan, g, m_.validator);
        // Range left for the detour: l_max less the plan before the start and after the goal.
        attempt.max_length_m = m_.max_range_m - start->s_m - (s.back() - s[g]);
        LocalProblem problem{*m_.map,        vehicle_,  m_.validator, m_.cost,
                             start->approach_from, start->point, m_.plan[g], depart,
                             attempt.max_length_m};
        problem.time_budget_s = options_.local_time_budget_s;
        problem.seed = replan_seed(seed_, rec.index, attempt_no++);
        const auto t0 = Clock::now();
        LocalResult local = local_->replan(problem);
        attempt.latency_s = std::chrono::duration<double>(Clock::now() - t0).count();
        attempt.status = std::string(local_status_name(local.status));
        attempt.stop_reason = local.stop_reason;
        attempt.iterations = local.iterations;
        attempt.evaluations = local.evaluations;
        attempt.detour_cost = local.cost;
        attempt.detour_points = local.detour.size();
        rec.latency_s += attempt.latency_s;
        if (local.status != LocalStatus::Success) {
          attempt.reason = local.reason.empty() ? attempt.status : local.reason;
        } else {
          attempt.reason = accept_detour(local.detour, *start, g, depart, attempt.max_length_m);
          attempt.accepted = attempt.reason.empty();
          if (attempt.accepted) attempt.reason = "validator accepts the detour and the rest of the plan";
        }
        const bool ok = attempt.accepted;
        if (ok) {
          rec.replaced_cost = replaced_cost(*start, g);
          splice(*start, local.detour, g, state, rec, attempt);
        }
        rec.attempts.push_back(std::move(attempt));
        if (ok) break;
      }
    }
    if (!rec.accepted && fallback_ != nullptr && options_.global_fallback) {
      try_global(*start, state, rec);
    }
    if (!rec.accepted) {
      rec.reason = local_ == nullptr && (fallback_ == nullptr || !options_.global_fallback)
                       ? "no replanner: the vehicle keeps the old plan"
                       : "no attempt gave a detour the validator accepts; the vehicle keeps the old plan";
    }
    rec.late = rec.latency_s > rec.lead_distance_m / vehicle_.speed_mps;
    const bool accepted = rec.accepted;
    result.replans.push_back(std::move(rec));
    return accepted;
  }

  /// Empty when acceptable, else why not.
  std::string accept_detour(const std::vector<Vec3>& detour, const DetourStart& start,
                            std::size_t goal, const Vec3& depart, double max_length_m) const {
    if (detour.size() < 2) return "detour has fewer than two points";
    if ((detour.front() - start.point).norm() > 1.0 || (detour.back() - m_.plan[goal]).norm() > 1.0) {
      return "detour does not join the plan at the local start and goal";
    }
    std::vector<Vec3> joined;
    joined.reserve(detour.size() + 2);
    joined.push_back(start.approach_from);
    joined.insert(joined.end(), detour.begin(), detour.end());
    joined.push_back(depart);
    const ValidationReport verdict = m_.validator.validate(joined, std::nullopt, true);
    if (!verdict.feasible()) return "validator rejects the detour: " + describe(verdict.violations);
    const double len = polyline_length_m(detour);
    if (len > max_length_m + 1e-6) {
      return "detour of " + std::to_string(std::lround(len)) + " m exceeds the range left (" +
             std::to_string(std::lround(max_length_m)) + " m)";
    }
    const std::vector<Vec3> spliced = splice_detour(m_.plan, start, detour, goal);
    const PlanPosition from = guidance_.locate(start.point, spliced, start.segment_end);
    const RemainingCheck after = check_remaining(m_.validator, m_.cost, spliced, from);
    if (!after.safe()) return "the plan after the detour is still unsafe: " + describe(after.safety);
    return {};
  }

  CostBreakdown replaced_cost(const DetourStart& start, std::size_t goal) const {
    std::vector<Vec3> old{start.point};
    for (std::size_t i = start.segment_end + (start.at_waypoint ? 1 : 0); i <= goal; ++i) {
      old.push_back(m_.plan[i]);
    }
    return m_.cost.evaluate(old);
  }

  void splice(const DetourStart& start, const std::vector<Vec3>& detour, std::size_t goal,
              const VehicleState& state, ReplanRecord& rec, const ReplanAttempt& attempt) {
    m_.plan = splice_detour(m_.plan, start, detour, goal);
    // The vehicle is still before the start on the same segment: its target index is
    // unchanged unless it was flying to the start's segment end, which now is the start.
    m_.target = guidance_.advance_target(state.position, m_.plan, m_.target);
    rec.accepted = true;
    rec.reason = attempt.reason;
    rec.iterations = attempt.iterations;
    rec.detour_cost = attempt.detour_cost;
  }

  void try_global(const DetourStart& start, const VehicleState& state, ReplanRecord& rec) {
    ReplanAttempt attempt;
    attempt.planner = std::string(fallback_->name());
    attempt.global = true;
    attempt.goal_index = m_.plan.size() - 1;
    attempt.local_goal = m_.plan.back();
    attempt.max_length_m = m_.max_range_m - start.s_m;
    PlanningProblem problem{*m_.map, vehicle_, m_.validator, m_.cost, start.point, m_.plan.back(),
                            attempt.max_length_m, start.approach_from, std::nullopt};
    const auto t0 = Clock::now();
    PlanResult plan = fallback_->plan(problem, options_.global_fallback_options);
    attempt.latency_s = std::chrono::duration<double>(Clock::now() - t0).count();
    rec.latency_s += attempt.latency_s;
    attempt.status = std::string(to_string(plan.status));
    attempt.stop_reason = plan.reason;
    attempt.iterations = plan.stats.nodes_expanded;
    attempt.evaluations = plan.stats.nodes_generated;
    attempt.detour_cost = plan.cost;
    attempt.detour_points = plan.trajectory.size();
    if (!plan.found()) {
      attempt.reason = plan.reason.empty() ? attempt.status : plan.reason;
    } else {
      const Vec3 depart = depart_point(m_.plan, m_.plan.size() - 1, m_.validator);
      attempt.reason = accept_detour(plan.trajectory.points, start, m_.plan.size() - 1, depart,
                                     attempt.max_length_m);
      attempt.accepted = attempt.reason.empty();
      if (attempt.accepted) {
        attempt.reason = "global re-plan from the local start accepted by the validator";
        rec.replaced_cost = replaced_cost(start, m_.plan.size() - 1);
        splice(start, plan.trajectory.points, m_.plan.size() - 1, state, rec, attempt);
      }
    }
    rec.attempts.push_back(std::move(attempt));
  }

  Mission& m_;
  const VehicleLimits& vehicle_;
  const SimulationOptions& options_;
  const WaypointGuidance& guidance_;
  LocalReplanner* local_;
  GlobalPlanner* fallback_;
  std::uint64_t seed_;
};

bool physically_hit(const EquivalentDigitalMap& map, const Vec3& p) {
  if (!map.bounds().contains(p.x(), p.y())) return false;  // the verdict reports leaving the map
  if (p.z() <= map.ground_height_m(p.x(), p.y())) return true;
  const auto top = map.building_height_m(p.x(), p.y());
  return top && p.z() <= *top;
}

void record(Trajectory& flown, const VehicleState& s, const AppliedRates& rates, std::size_t target) {
  flown.points.push_back(s.position);
  flown.extra_values.insert(flown.extra_values.end(),
                            {s.time_s, s.yaw_rad, s.pitch_rad, rates.yaw_rate_radps,
                             rates.pitch_rate_radps, double(target)});
}

}  // namespace

FlightSimulator::FlightSimulator(const EquivalentDigitalMap& initial_map, VehicleLimits vehicle,
                                 CostWeights weights, SimulationOptions options)
    : initial_map_(initial_map), vehicle_(vehicle), weights_(weights), options_(options) {}

SimulationResult FlightSimulator::run(std::span<const Vec3> reference,
                                      std::span<const PopUpEvent> events, LocalReplanner* local,
                                      GlobalPlanner* fallback, std::uint64_t seed) const {
  SimulationResult result;
  result.reference.assign(reference.begin(), reference.end());
  result.flown.extra_columns = {"t", "yaw", "pitch", "yaw_rate", "pitch_rate", "target"};
  Mission mission(initial_map_, vehicle_, weights_);
  result.final_map = mission.map;
  if (reference.size() < 2 || !(options_.time_step_s > 0.0) || !(vehicle_.speed_mps > 0.0)) {
    result.status = MissionStatus::TimeLimit;
    result.reason = "nothing to fly: the reference needs two waypoints, a positive time step and speed";
    result.final_waypoints = result.reference;
    return result;
  }
  mission.plan = result.reference;
  mission.max_range_m = vehicle_.resolved_max_range_m(reference.front(), reference.back());
  result.max_range_m = mission.max_range_m;

  const PointMassKinematics kinematics(vehicle_);
  const double dt = options_.time_step_s;
  const double step_m = vehicle_.speed_mps * dt;
  GuidanceOptions gopt;
  gopt.lookahead_m = options_.lookahead_m > 0.0
                         ? options_.lookahead_m
                         : std::max(std::min(kinematics.turn_radius_m(), 5.0 * vehicle_.min_leg_length_m),
                                    4.0 * step_m);
  gopt.acceptance_radius_m = options_.acceptance_radius_m > 0.0 ? options_.acceptance_radius_m : 2.0 * step_m;
  gopt.yaw_gain_per_s = std::min(1.0, 0.5 / dt);
  gopt.pitch_gain_per_s = gopt.yaw_gain_per_s;
  const WaypointGuidance guidance(gopt);
  EventMonitor monitor(events, vehicle_.sensor_range_m);
  Replanning replanning(mission, vehicle_, options_, guidance, local, fallback, seed);

  VehicleState state;
  state.position = reference.front();
  const Vec3 first = reference[1] - reference[0];
  state.yaw_rad = std::atan2(first.y(), first.x());
  state.pitch_rad = std::clamp(std::atan2(first.z(), horizontal(first).norm()),
                               -vehicle_.max_climb_rad, vehicle_.max_climb_rad);
  const double time_limit =
      options_.time_limit_s > 0.0 ? options_.time_limit_s : 3.0 * mission.max_range_m / vehicle_.speed_mps;

  AppliedRates rates;
  record(result.flown, state, rates, mission.target);
  result.status = MissionStatus::TimeLimit;
  // A time step too small for the time limit would never finish (or never advance time at
  // all once t + dt == t): refuse it instead of hanging.
  if (!(time_limit / dt <= max_simulation_steps)) {
    result.reason = "the time step is too small: the time limit would need more than " +
                    std::to_string(static_cast<long long>(max_simulation_steps)) + " steps";
    result.final_waypoints = result.reference;
    return result;
  }
  result.reason = "simulated-time limit reached before the goal";
  while (state.time_s < time_limit) {
    const std::vector<std::size_t> found = monitor.poll(state.time_s, state.position);
    if (!found.empty()) replanning.handle(events, found, state, monitor, result);

    mission.target = guidance.advance_target(state.position, mission.plan, mission.target);
    const Vec3& goal = mission.plan.back();
    const double to_goal = (state.position - goal).norm();
    if (to_goal <= options_.goal_radius_m) {
      result.status = MissionStatus::GoalReached;
      result.reason = "within " + std::to_string(std::lround(to_goal)) + " m of the goal";
      break;
    }
    if (mission.target + 1 == mission.plan.size()) {
      const Vec3 last = goal - mission.plan[mission.plan.size() - 2];
      const Vec2 along = horizontal(last);
      if (along.norm() > 1e-9 && along.dot(horizontal(state.position) - horizontal(goal)) > 0.0) {
        result.status = MissionStatus::MissedGoal;
        result.reason = "passed the goal " + std::to_string(std::lround(to_goal)) +
                        " m away, outside the goal radius";
        break;
      }
    }

    const RateCommand command = guidance.command(state, mission.plan, mission.target);
    rates = kinematics.step(state, command, dt);
    record(result.flown, state, rates, mission.target);

    const PlanPosition where = guidance.locate(state.position, mission.plan, mission.target);
    result.max_cross_track_m =
        std::max(result.max_cross_track_m, (horizontal(state.position) - horizontal(where.point)).norm());
    result.max_above_plan_m = std::max(result.max_above_plan_m, state.position.z() - where.point.z());
    result.max_below_plan_m = std::max(result.max_below_plan_m, where.point.z() - state.position.z());

    if (physically_hit(*mission.map, state.position)) {
      result.status = MissionStatus::Crashed;
      result.reason = "hit the ground or a building at t = " + std::to_string(state.time_s) + " s";
      break;
    }
  }

  result.final_waypoints = mission.plan;
  result.flight_time_s = state.time_s;
  result.flown_length_m = polyline_length_m(result.flown.points);
  result.final_waypoints_verdict = mission.validator.validate(mission.plan, mission.max_range_m, true);
  result.final_waypoints_cost = mission.cost.evaluate(mission.plan);
  ValidationReport flown = mission.validator.validate(result.flown.points, mission.max_range_m, true);
  std::erase_if(flown.violations,
                [](const Violation& v) { return v.kind == ViolationKind::MinLegLength; });
  result.flown_verdict = std::move(flown);
  result.flown_cost = mission.cost.evaluate(result.flown.points);
  return result;
}

}  // namespace uavplan
