#include "uavplan/sim/flight_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "replanning.hpp"
#include "uavplan/core/test_hooks.hpp"
#include "uavplan/sim/event_monitor.hpp"
#include "flown_track_judge.hpp"
#include "uavplan/sim/point_mass.hpp"

namespace uavplan {

std::string_view to_string(MissionStatus status) noexcept {
  switch (status) {
    case MissionStatus::GoalReached: return "goal-reached";
    case MissionStatus::MissedGoal: return "missed-goal";
    case MissionStatus::TimeLimit: return "time-limit";
    case MissionStatus::Crashed: return "crashed";
    case MissionStatus::Holding: return "holding";
    case MissionStatus::ReturnedToStart: return "returned-to-start";
  }
  return "unknown";
}

std::string_view to_string(DecisionClock clock) noexcept {
  return clock == DecisionClock::Measured ? "measured" : "simulated";
}

std::optional<DecisionClock> decision_clock_named(std::string_view name) noexcept {
  if (name == "simulated") return DecisionClock::Simulated;
  if (name == "measured") return DecisionClock::Measured;
  return std::nullopt;
}

std::uint64_t replan_seed(std::uint64_t mission_seed, std::size_t event_index, std::size_t attempt) noexcept {
  // splitmix64 finaliser over the three inputs: distinct, well-mixed seeds per call.
  std::uint64_t z = mission_seed + 0x9E3779B97F4A7C15ULL * (event_index + 1) + 0xBF58476D1CE4E5B9ULL * (attempt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

using sim_detail::Mission;
using sim_detail::Replanning;

bool physically_hit(const EquivalentDigitalMap& map, const Vec3& p) {
  if (!map.bounds().contains(p.x(), p.y())) return false;  // the verdict reports leaving the map
  if (p.z() <= map.ground_height_m(p.x(), p.y())) return true;
  const auto top = map.building_height_m(p.x(), p.y());
  return top && p.z() <= *top;
}

void record(Trajectory& flown, const VehicleState& s, const AppliedRates& rates, std::size_t target) {
  flown.points.push_back(s.position);
  flown.extra_values.insert(flown.extra_values.end(), {s.time_s, s.yaw_rad, s.pitch_rad, rates.yaw_rate_radps,
                                                       rates.pitch_rate_radps, double(target)});
}

/// The counts that bound a decision's work: zero would end every call at once, so it is
/// a setting's mistake, not a way to turn a stage off (local = none, global_fallback).
void validate_counts(const SimulationOptions& o) {
  if (o.max_local_goal_tries == 0) {
    throw std::invalid_argument("simulation: max_local_goal_tries must be at least 1");
  }
  if (!(o.hold_work_scale >= 1.0 && std::isfinite(o.hold_work_scale))) {
    throw std::invalid_argument("simulation: hold_work_scale must be finite and at least 1");
  }
  if (o.hold_local_goal_tries == 0) {
    throw std::invalid_argument("simulation: hold_local_goal_tries must be at least 1");
  }
  if (o.hold_search_expansions == 0) {
    throw std::invalid_argument("simulation: hold_search_expansions must be at least 1");
  }
  if (o.decision_fallback_expansions == 0) {
    throw std::invalid_argument(
        "simulation: decision_fallback_expansions must be at least 1 (turn the fallback off with global_fallback)");
  }
}

}  // namespace

FlightSimulator::FlightSimulator(const EquivalentDigitalMap& initial_map, VehicleLimits vehicle, CostWeights weights,
                                 SimulationOptions options)
    : initial_map_(initial_map), vehicle_(vehicle), weights_(weights), options_(options) {
  validate_counts(options_);
  options_.global_fallback_options.stop = options_.stop;
}

SimulationResult FlightSimulator::run(std::span<const Vec3> reference, std::span<const PopUpEvent> events,
                                      LocalReplanner* local, GlobalPlanner* fallback, std::uint64_t seed) const {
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
  mission.set_plan(result.reference);
  mission.home = reference.front();
  mission.max_range_m = vehicle_.resolved_max_range_m(reference.front(), reference.back());
  result.max_range_m = mission.max_range_m;
  mission.plan_budget_m = mission.max_range_m;

  // A step longer than max_integration_step_s is flown in equal sub-steps no longer than
  // that (each recorded): the guidance was measured to stray 6 m at 2 s and to hit a wall
  // at 8-10 s (docs/simulation.md, "The time step").
  SimulationOptions step_options = options_;
  const double substeps = std::ceil(options_.time_step_s / max_integration_step_s - 1e-9);
  if (substeps > 1.0) step_options.time_step_s = options_.time_step_s / substeps;
  const PointMassKinematics kinematics(vehicle_);
  const double dt = step_options.time_step_s;
  const PathGuidance guidance(sim_detail::flight_guidance_options(step_options, vehicle_), dt);
  // A threat is sensed by where it matters: where it is probable enough to count as
  // exposure, and where its field reaches within h_min (and the tracking tolerance) of the
  // lowest the vehicle flies from here on (where it is, the rest of its plan): it could
  // break a clearance there.
  const auto threat_height = [&](const VehicleState& s) {
    double lowest = s.position.z();
    for (std::size_t i = std::min(mission.current_leg() + 1, mission.plan.size()); i < mission.plan.size(); ++i) {
      lowest = std::min(lowest, mission.plan[i].z());
    }
    return std::max(0.5, lowest - vehicle_.min_clearance_m - vehicle_.tracking_tolerance_m);
  };
  const PopUpEvent::ThreatReach reach{step_options.threat_influence_probability, 0.5};
  EventMonitor monitor(events, vehicle_.sensor_range_m, reach, mission.map->spec().horizontal_unit_m);
  Replanning replanning(mission, vehicle_, step_options, local, fallback, seed);

  VehicleState state;
  state.position = reference.front();
  const PathPiece& first = mission.route.pieces.front();
  state.yaw_rad = first.heading_at(0.0);
  state.pitch_rad = std::clamp(flight_path_angle_rad(first, 0.0), -vehicle_.max_climb_rad, vehicle_.max_climb_rad);
  const double time_limit =
      step_options.time_limit_s > 0.0 ? step_options.time_limit_s : 3.0 * mission.max_range_m / vehicle_.speed_mps;

  AppliedRates rates;
  record(result.flown, state, rates, 0);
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
  Vec3 last_position = state.position;
  while (state.time_s < time_limit) {
    if (state.time_s > 0.0) test_hooks::under_way(test_hooks::Phase::Flight, step_options.stop);
    if (step_options.stop.stop_requested()) {
      result.reason = "stopped on request before the goal";
      break;
    }
    const std::vector<std::size_t> found = monitor.poll(state.time_s, state.position, threat_height(state));
    if (!found.empty()) replanning.handle(events, found, state, monitor, result);
    replanning.tick(events, state, result);
    if (mission.hold && mission.retries >= std::max<std::size_t>(step_options.max_hold_retries, 1) &&
        mission.in_hold_circle()) {
      // It can hold only until its range is spent: with no way out found, that is not a
      // safe end (SimulationResult::safe).
      result.status = MissionStatus::Holding;
      result.destinations_closed = (mission.home_unreachable || !mission.validator.point_ok(mission.home)) &&
                                   (mission.goal_unreachable || !mission.validator.point_ok(reference.back()));
      const double left_m = std::max(0.0, mission.max_range_m - mission.flown_m);
      result.reason = "holding in a validated loiter: no continuation and no way back found after " +
                      std::to_string(mission.retries) + " retries, with " + std::to_string(std::lround(left_m)) +
                      " m of range (" + std::to_string(std::lround(left_m / vehicle_.speed_mps)) +
                      " s of endurance) left";
      break;
    }

    TrackError where = guidance.locate(mission.route, state.position, mission.progress);
    // The hold's circle is in the route twice, so that the guidance's look-ahead always
    // sees the circle go on (at the end of a single lap it saw the path end and flew
    // straight for a step, which a full-rate circle never makes good); entering the
    // second lap is entering the first again.
    if (mission.in_hold_circle() && where.at.piece >= mission.hold_first + 2) where.at.piece -= 2;
    mission.progress = where.at;
    // The mission's own goal (or the start on the way back), never the plan's last point:
    // a plan cut short by a hold ends elsewhere.
    const Vec3& goal = mission.returning ? mission.home : reference.back();
    const double to_goal = (state.position - goal).norm();
    if (!mission.hold && to_goal <= step_options.goal_radius_m) {
      result.status = mission.returning ? MissionStatus::ReturnedToStart : MissionStatus::GoalReached;
      result.reason = "within " + std::to_string(std::lround(to_goal)) + " m of the " +
                      (mission.returning ? "start (turned back)" : "goal");
      break;
    }
    if (!mission.hold && where.past_end) {
      result.status = MissionStatus::MissedGoal;
      result.reason = "passed the goal " + std::to_string(std::lround(to_goal)) + " m away, outside the goal radius";
      break;
    }
    result.max_cross_track_m = std::max(result.max_cross_track_m, std::abs(where.cross_track_m));
    result.max_above_plan_m = std::max(result.max_above_plan_m, where.above_m);
    result.max_below_plan_m = std::max(result.max_below_plan_m, -where.above_m);

    const RateCommand command = guidance.command(state, vehicle_.speed_mps, mission.route, where);
    // A decision asked for is made when its budget has been flown: the step ends then.
    double step = dt;
    if (const auto due = replanning.decision_due_s(); due && *due > state.time_s && *due < state.time_s + dt) {
      step = *due - state.time_s;
    }
    rates = kinematics.step(state, command, step);
    record(result.flown, state, rates, mission.route.pieces.empty() ? 0 : mission.route.pieces[where.at.piece].leg + 1);
    mission.flown_m += (state.position - last_position).norm();
    last_position = state.position;

    if (physically_hit(*mission.map, state.position)) {
      result.status = MissionStatus::Crashed;
      result.reason = "hit the ground or a building at t = " + std::to_string(state.time_s) + " s";
      break;
    }
  }

  result.final_waypoints = mission.plan;
  result.flight_time_s = state.time_s;
  result.flown_length_m = polyline_length_m(result.flown.points);
  result.final_waypoints_verdict = mission.validator.validate(mission.plan, mission.plan_budget_m);
  result.final_waypoints_cost = mission.cost.evaluate(mission.validator.path_of(mission.plan));
  result.flown_verdict = judge_flown_track(initial_map_, vehicle_, events, result.flown, mission.max_range_m);
  result.flown_cost = mission.cost.evaluate(result.flown.points);
  return result;
}

}  // namespace uavplan
