#include "uavplan/sim/flight_simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "uavplan/map/no_fly_zone.hpp"
#include "uavplan/map/shape_intervals.hpp"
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
    case MissionStatus::Holding: return "holding";
    case MissionStatus::ReturnedToStart: return "returned-to-start";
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

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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

/// Does p break a bare safety limit (h_min, the lateral margin, a no-fly zone) on this
/// map? Measured on the physical surfaces, so it needs no second inflated map.
bool breaks_bare_limits(const EquivalentDigitalMap& map, const VehicleLimits& v, const Vec3& p) {
  if (!map.bounds().contains(p.x(), p.y())) return false;
  if (p.z() - map.obstacle_height_m(p.x(), p.y()) < v.min_clearance_m) return true;
  const double r = v.min_lateral_clearance_m;
  if (r > 0.0 && map.obstacle_distance_m(p, p.z() - v.min_clearance_m, r) < r) return true;
  for (const NoFlyZone& z : map.no_fly_zones()) {
    if (p.z() < z.floor_m || p.z() > z.ceiling_m) continue;
    const double d = z.shape == NoFlyZone::Shape::Circle
                         ? (horizontal(p) - z.centre).norm() - z.radius_m
                         : distance_to_polygon(horizontal(p), z.polygon);
    if (d <= r) return true;
  }
  return false;
}

/// Could the vehicle reach a sustainable safe state from this one: fly level straight on
/// for a while (none, a quarter of a lap, ..., two laps), then circle at the full rate
/// either way for a whole lap, all the while clear of the bare limits? When no such escape
/// exists, the event that just appeared left it no reaction distance (SPEC §4.1:
/// reported as such). A straight flight alone is no escape: it only postpones.
bool escape_exists(const EquivalentDigitalMap& map, const VehicleLimits& v, const VehicleState& state, double dt) {
  if (breaks_bare_limits(map, v, state.position)) return false;
  if (!(v.max_yaw_rate_radps > 0.0) || !(dt > 0.0)) return true;
  const PointMassKinematics kinematics(v);
  const double lap_s = 2.0 * std::numbers::pi / v.max_yaw_rate_radps;
  constexpr int straight_quarters = 8;
  for (int q = 0; q <= straight_quarters; ++q) {
    const double straight_s = q * lap_s / 4.0;
    for (const double rate : {v.max_yaw_rate_radps, -v.max_yaw_rate_radps}) {
      VehicleState s = state;
      bool clear = true;
      for (double t = 0.0; t < straight_s + lap_s && clear; t += dt) {
        kinematics.step(s, {t < straight_s ? 0.0 : rate, -s.pitch_rad / dt}, dt);
        clear = !breaks_bare_limits(map, v, s.position);
      }
      if (clear) return true;
    }
  }
  return false;
}

/// A level loiter circle entered tangentially at `entry` with heading `heading`.
struct HoldPattern {
  Vec2 centre = Vec2::Zero();
  double radius_m = 0.0;
  double altitude_m = 0.0;
  bool left = true;
  double entry_angle_rad = 0.0;

  /// The circle as two half arcs, starting at the entry point.
  std::array<PathPiece, 2> pieces(std::size_t leg) const {
    std::array<PathPiece, 2> out;
    for (int k = 0; k < 2; ++k) {
      PathPiece& p = out[k];
      p.shape = PathPiece::Shape::Arc;
      p.centre = centre;
      p.radius_m = radius_m;
      p.sweep_rad = (left ? 1.0 : -1.0) * std::numbers::pi;
      p.start_angle_rad = entry_angle_rad + k * p.sweep_rad;
      p.z = {altitude_m, 0.0, 0.0};
      p.horizontal_length_m = radius_m * std::numbers::pi;
      p.leg = leg;
    }
    return out;
  }
  static HoldPattern at(const Vec3& entry, double heading, double radius, bool left) {
    HoldPattern h;
    h.radius_m = radius;
    h.altitude_m = entry.z();
    h.left = left;
    const Vec2 normal(-std::sin(heading), std::cos(heading));
    h.centre = horizontal(entry) + (left ? 1.0 : -1.0) * radius * normal;
    const Vec2 r = horizontal(entry) - h.centre;
    h.entry_angle_rad = std::atan2(r.y(), r.x());
    return h;
  }
};

/// Everything one run mutates, so run() itself stays const and re-entrant.
struct Mission {
  std::shared_ptr<EquivalentDigitalMap> map;
  TrajectoryValidator validator;
  CostModel cost;
  /// The waypoints being flown; `route` is what the guidance follows: their flyable path,
  /// possibly after the rest of a hold circle, or ending in one.
  std::vector<Vec3> plan;
  FlyablePath route;
  PathProgress progress;
  double max_range_m = 0.0;
  Vec3 home = Vec3::Zero();
  bool returning = false;
  double flown_m = 0.0;  ///< 3D length flown so far

  // A validated hold: the route ends in its circle (from piece hold_first on), flown round
  // until a continuation is accepted.
  std::optional<HoldPattern> hold;
  std::size_t hold_first = 0;
  double next_retry_s = 0.0;
  std::size_t retries = 0;
  /// What the hold interrupted: the old plan (with the entry as a waypoint), the entry on
  /// it, and the local goals to try.
  std::vector<Vec3> resume_plan;
  std::vector<std::size_t> resume_goals;
  std::size_t resume_event = 0;

  Mission(const EquivalentDigitalMap& initial, const VehicleLimits& vehicle, CostWeights weights)
      : map(std::make_shared<EquivalentDigitalMap>(initial)),
        validator(*map, vehicle),
        cost(*map, weights) {}

  void set_plan(std::vector<Vec3> waypoints) {
    plan = std::move(waypoints);
    route = validator.path_of(plan);
  }
  double route_s() const {
    if (route.pieces.empty()) return 0.0;
    const std::size_t k = std::min(progress.piece, route.pieces.size() - 1);
    return route.piece_start_m[k] + progress.u * (route.piece_start_m[k + 1] - route.piece_start_m[k]);
  }
  bool in_hold_circle() const { return hold && progress.piece >= hold_first; }
};

class Replanning {
 public:
  Replanning(Mission& mission, const VehicleLimits& vehicle, const SimulationOptions& options,
             LocalReplanner* local, GlobalPlanner* fallback, std::uint64_t seed)
      : m_(mission), vehicle_(vehicle), options_(options), local_(local), fallback_(fallback), seed_(seed) {}

  /// Fuses the newly known events and repairs the plan if it has become unacceptable.
  void handle(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found,
              const VehicleState& state, const EventMonitor& monitor, SimulationResult& result) {
    const double s_now = m_.route_s();
    const double exposure_before = check_remaining(m_.validator, m_.cost, m_.route, s_now).exposure_m;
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
    const bool around = !escape_exists(*m_.map, vehicle_, state, options_.time_step_s);
    pending_ = {found, footprints, 0};
    const Response r = respond(events, state, exposure_before, result);
    for (std::size_t k = first_record; k < result.detections.size(); ++k) {
      result.detections[k].action = r.action;
      result.detections[k].added_exposure_m = r.added_exposure_m;
      result.detections[k].violations = r.violations;
      result.detections[k].no_reaction_distance = around;
    }
  }

  /// Called every step: a hold retries on its schedule, and a plan left unsafe after a
  /// failed repair (nothing could be validated) is looked at again every lead time: the
  /// vehicle keeps trying to get out rather than flying on into it.
  void tick(std::span<const PopUpEvent> events, const VehicleState& state, SimulationResult& result) {
    if (m_.in_hold_circle()) {
      if (state.time_s >= m_.next_retry_s) retry_from_hold(state, result, false);
      return;
    }
    if (!pending_.unresolved || state.time_s < pending_.next_s) return;
    if (pending_.retries >= max_unresolved_retries) {
      pending_.unresolved = false;
      return;
    }
    ++pending_.retries;
    respond(events, state, check_remaining(m_.validator, m_.cost, m_.route, m_.route_s()).exposure_m, result);
  }

 private:
  static constexpr std::size_t max_unresolved_retries = 4;

  /// The events of the last detection batch, and whether the plan was left unsafe.
  struct Pending {
    std::vector<std::size_t> found;
    std::vector<MapBounds> footprints;
    std::size_t retries = 0;
    bool unresolved = false;
    double next_s = 0.0;
  };
  struct Response {
    std::string action = "none";
    double added_exposure_m = 0.0;
    std::size_t violations = 0;
  };

  /// Checks the rest of the plan on the current map and, when it is unacceptable,
  /// repairs it, or takes a contingency.
  Response respond(std::span<const PopUpEvent> events, const VehicleState& state, double exposure_before,
                   SimulationResult& result) {
    Response r;
    const double s_now = m_.route_s();
    RemainingCheck check = check_remaining(m_.validator, m_.cost, m_.route, s_now);
    r.added_exposure_m = check.exposure_m - exposure_before;
    r.violations = check.safety.size();
    std::string trigger;
    if (!check.safe()) {
      trigger = describe(check.safety);
    } else if (r.added_exposure_m >
               options_.exposure_threshold_fraction * std::max(m_.route.length_m() - s_now, 1.0)) {
      trigger = "exposure +" + std::to_string(std::lround(r.added_exposure_m)) + " m over the threshold";
    }
    pending_.unresolved = false;
    if (trigger.empty()) return r;
    const std::size_t event_index = result.replans.size();
    bool ok = false;
    if (m_.in_hold_circle()) {
      // The hold itself is no longer acceptable: leave it at once if anything is.
      ok = retry_from_hold(state, result, true);
    } else {
      ok = repair(events, pending_.found, state, check, trigger, pending_.footprints, result);
    }
    r.action = ok ? "replanned" : "replan-failed";
    // Without any replanner the vehicle flies its plan unchanged (a baseline, not a
    // mission): the contingency belongs to replanning.
    const bool replanners = local_ != nullptr || fallback_ != nullptr;
    if (!ok && options_.contingency && !m_.in_hold_circle() && replanners) {
      r.action = contingency(state, check, pending_.footprints, pending_.found, events, event_index, result);
    }
    if (r.action == "replan-failed" && replanners && options_.contingency && !check.safe()) {
      pending_.unresolved = true;
      pending_.next_s = state.time_s + options_.replan_lead_time_s;
    }
    return r;
  }

 public:

 private:
  PlanPosition where_on_plan(const VehicleState& state) const {
    const std::size_t k = std::min(m_.progress.piece, m_.route.pieces.size() - 1);
    return locate_on_leg(m_.plan, state.position, m_.route.pieces.empty() ? 0 : m_.route.pieces[k].leg);
  }

  LocalResult run_local(const Vec3& approach, const Vec3& start, const std::vector<Vec3>& plan,
                        std::size_t goal, double max_length, std::uint64_t seed, double window,
                        ReplanAttempt& attempt) {
    attempt.planner = std::string(local_->name());
    attempt.goal_index = goal;
    attempt.local_goal = plan[goal];
    attempt.max_length_m = max_length;
    const Vec3 depart = depart_point(plan, goal, m_.validator);
    LocalProblem problem{*m_.map, vehicle_, m_.validator, m_.cost, approach, start, plan[goal], depart, max_length};
    problem.time_budget_s = options_.local_time_budget_s;
    problem.seed = seed;
    problem.window_scale = window;
    const auto t0 = Clock::now();
    LocalResult local = local_->replan(problem);
    attempt.latency_s = seconds_since(t0);
    attempt.status = std::string(local_status_name(local.status));
    attempt.stop_reason = local.stop_reason;
    attempt.iterations = local.iterations;
    attempt.evaluations = local.evaluations;
    attempt.detour_cost = local.cost;
    attempt.detour_points = local.detour.size();
    if (local.status != LocalStatus::Success) attempt.reason = local.reason.empty() ? attempt.status : local.reason;
    return local;
  }

  bool repair(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found,
              const VehicleState& state, const RemainingCheck& check, const std::string& trigger,
              const std::vector<MapBounds>& footprints, SimulationResult& result) {
    ReplanRecord rec = new_record(events, found, state, trigger, result);
    const PlanPosition where = where_on_plan(state);
    std::string why;
    const auto start = detour_start(where, check, why);
    if (!start) {
      rec.reason = why;
      result.replans.push_back(std::move(rec));
      return false;
    }
    rec.local_start = start->point;
    rec.approach_from = start->approach_from;
    rec.lead_distance_m = start->s_m - where.s_m;
    const std::vector<double> s = cumulative_length_m(m_.plan);
    const std::vector<std::size_t> goals = local_goals(*start, check, footprints, found, events);

    std::size_t attempt_no = 0;
    if (local_ != nullptr) {
      for (std::size_t g : goals) {
        ReplanAttempt attempt;
        const double max_length = m_.max_range_m - start->s_m - (s.back() - s[g]);
        LocalResult local = run_local(start->approach_from, start->point, m_.plan, g, max_length,
                                      replan_seed(seed_, rec.index, attempt_no++), 1.0, attempt);
        rec.latency_s += attempt.latency_s;
        if (local.status == LocalStatus::Success) {
          std::vector<Vec3> spliced = splice_detour(m_.plan, *start, local.detour, g);
          attempt.reason = accept(local.detour, start->approach_from, start->point, m_.plan[g],
                                  depart_point(m_.plan, g, m_.validator), max_length, spliced, where.s_m);
          attempt.accepted = attempt.reason.empty();
          if (attempt.accepted) {
            attempt.reason = "validator accepts the detour and the rest of the plan";
            rec.replaced_cost = replaced_cost(*start, g);
            adopt(std::move(spliced), state, rec, attempt);
          }
        }
        const bool ok = attempt.accepted;
        rec.attempts.push_back(std::move(attempt));
        if (ok) break;
      }
    }
    if (!rec.accepted && fallback_ != nullptr && options_.global_fallback) {
      try_global(*start, state, where.s_m, rec);
    }
    if (!rec.accepted) {
      rec.reason = local_ == nullptr && (fallback_ == nullptr || !options_.global_fallback)
                       ? "no replanner"
                       : "no attempt gave a detour the validator accepts";
    }
    rec.late = rec.latency_s > rec.lead_distance_m / vehicle_.speed_mps;
    const bool accepted = rec.accepted;
    result.replans.push_back(std::move(rec));
    return accepted;
  }

  ReplanRecord new_record(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found,
                          const VehicleState& state, const std::string& trigger,
                          const SimulationResult& result) const {
    ReplanRecord rec;
    rec.index = result.replans.size();
    rec.time_s = state.time_s;
    rec.position = state.position;
    for (std::size_t i : found) {
      rec.causes.push_back(events[i].name);
      rec.cause_kinds.push_back(events[i].threat ? "threat" : "no-fly zone");
    }
    rec.trigger = trigger;
    return rec;
  }

  std::optional<DetourStart> detour_start(const PlanPosition& where, const RemainingCheck& check,
                                          std::string& why) const {
    const double step_m = vehicle_.speed_mps * options_.time_step_s;
    const double lead_m = vehicle_.speed_mps * options_.replan_lead_time_s;
    return choose_detour_start(m_.plan, where, lead_m, 2.0 * step_m, vehicle_.min_leg_length_m,
                               check.first_bad_s_m, why);
  }

  std::vector<std::size_t> local_goals(const DetourStart& start, const RemainingCheck& check,
                                       const std::vector<MapBounds>& footprints,
                                       const std::vector<std::size_t>& found,
                                       std::span<const PopUpEvent> events) const {
    const double margin = options_.influence_margin_m > 0.0 ? options_.influence_margin_m
                                                            : vehicle_.min_leg_length_m;
    // Past the unsafe part by a margin, and outside every new no-fly zone; a threat's
    // footprint only counts when it made the plan too exposed rather than unsafe (its
    // reach in clearance is what the unsafe part already measures).
    std::vector<MapBounds> avoid;
    for (std::size_t k = 0; k < found.size() && k < footprints.size(); ++k) {
      if (events[found[k]].no_fly_zone || check.safe()) avoid.push_back(footprints[k]);
    }
    std::optional<double> past;
    if (check.last_bad_s_m) past = *check.last_bad_s_m + margin;
    return candidate_local_goals(m_.plan, start, past, avoid, margin,
                                 std::max<std::size_t>(options_.max_local_goal_tries, 1));
  }

  /// Empty when acceptable, else why not. The detour is judged joined to the plan at both
  /// ends, and the whole new plan from the vehicle on must be safe as flown.
  std::string accept(const std::vector<Vec3>& detour, const Vec3& approach, const Vec3& start,
                     const Vec3& goal, const Vec3& depart, double max_length_m,
                     const std::vector<Vec3>& new_plan, double vehicle_s) const {
    if (detour.size() < 2) return "detour has fewer than two points";
    if ((detour.front() - start).norm() > 1.0 || (detour.back() - goal).norm() > 1.0) {
      return "detour does not join the plan at the local start and goal";
    }
    std::vector<Vec3> joined;
    joined.reserve(detour.size() + 2);
    joined.push_back(approach);
    joined.insert(joined.end(), detour.begin(), detour.end());
    joined.push_back(depart);
    const ValidationReport verdict = m_.validator.validate(joined, std::nullopt, true);
    if (!verdict.feasible()) return "validator rejects the detour: " + describe(verdict.violations);
    const double len = polyline_length_m(detour);
    if (len > max_length_m + length_tolerance_m) {
      return "detour of " + std::to_string(std::lround(len)) + " m exceeds the range left (" +
             std::to_string(std::lround(max_length_m)) + " m)";
    }
    const FlyablePath path = m_.validator.path_of(new_plan);
    const double from = std::clamp(vehicle_s - 1.0, 0.0, path.length_m());
    const RemainingCheck after = check_remaining(m_.validator, m_.cost, path, from);
    if (!after.safe()) return "the plan after the detour is still unsafe: " + describe(after.safety);
    return {};
  }

  CostBreakdown replaced_cost(const DetourStart& start, std::size_t goal) const {
    std::vector<Vec3> old{start.point};
    for (std::size_t i = start.segment_end + (start.at_waypoint ? 1 : 0); i <= goal; ++i) {
      old.push_back(m_.plan[i]);
    }
    return m_.cost.evaluate(m_.validator.path_of(old));
  }

  /// The new plan replaces the old one; the vehicle's leg is unchanged (the detour starts
  /// ahead of it), so its progress is found again from the first piece of that leg.
  void adopt(std::vector<Vec3> plan, const VehicleState& state, ReplanRecord& rec,
             const ReplanAttempt& attempt) {
    const std::size_t leg = m_.route.pieces.empty() ? 0 : m_.route.pieces[std::min(m_.progress.piece, m_.route.pieces.size() - 1)].leg;
    m_.set_plan(std::move(plan));
    relocate(state, leg);
    rec.accepted = true;
    rec.reason = attempt.reason;
    rec.iterations = attempt.iterations;
    rec.detour_cost = attempt.detour_cost;
  }

  void relocate(const VehicleState& state, std::size_t leg) {
    std::size_t k = 0;
    while (k + 1 < m_.route.pieces.size() && m_.route.pieces[k].leg < leg) ++k;
    m_.progress = {k, 0.0};
    const PathGuidance finder(PathGuidanceOptions{}, options_.time_step_s);
    m_.progress = finder.locate(m_.route, state.position, m_.progress).at;
  }

  void try_global(const DetourStart& start, const VehicleState& state, double vehicle_s, ReplanRecord& rec) {
    ReplanAttempt attempt;
    attempt.planner = std::string(fallback_->name());
    attempt.global = true;
    attempt.goal_index = m_.plan.size() - 1;
    attempt.local_goal = m_.plan.back();
    attempt.max_length_m = m_.max_range_m - start.s_m;
    // Judged with the same depart point as the local attempts, so the planner knows the
    // turn it will be held to at the goal.
    const Vec3 depart = depart_point(m_.plan, m_.plan.size() - 1, m_.validator);
    PlanningProblem problem{*m_.map, vehicle_, m_.validator, m_.cost, start.point, m_.plan.back(),
                            attempt.max_length_m, start.approach_from, depart};
    const auto t0 = Clock::now();
    PlanResult plan = fallback_->plan(problem, options_.global_fallback_options);
    attempt.latency_s = seconds_since(t0);
    rec.latency_s += attempt.latency_s;
    fill_global_attempt(plan, attempt);
    if (plan.found()) {
      std::vector<Vec3> spliced = splice_detour(m_.plan, start, plan.trajectory.points, m_.plan.size() - 1);
      attempt.reason = accept(plan.trajectory.points, start.approach_from, start.point, m_.plan.back(),
                              depart, attempt.max_length_m, spliced, vehicle_s);
      attempt.accepted = attempt.reason.empty();
      if (attempt.accepted) {
        attempt.reason = "global re-plan from the local start accepted by the validator";
        rec.replaced_cost = replaced_cost(start, m_.plan.size() - 1);
        adopt(std::move(spliced), state, rec, attempt);
      }
    }
    rec.attempts.push_back(std::move(attempt));
  }

  static void fill_global_attempt(const PlanResult& plan, ReplanAttempt& attempt) {
    attempt.status = std::string(to_string(plan.status));
    attempt.stop_reason = plan.reason;
    attempt.iterations = plan.stats.nodes_expanded;
    attempt.evaluations = plan.stats.nodes_generated;
    attempt.detour_cost = plan.cost;
    attempt.detour_points = plan.trajectory.size();
    if (!plan.found()) attempt.reason = plan.reason.empty() ? attempt.status : plan.reason;
  }

  // ---- contingency (SPEC §4.1: a safe answer when no detour exists) ----

  std::string contingency(const VehicleState& state, const RemainingCheck& check,
                          const std::vector<MapBounds>& footprints, const std::vector<std::size_t>& found,
                          std::span<const PopUpEvent> events, std::size_t event_index,
                          SimulationResult& result) {
    ContingencyRecord rec;
    rec.time_s = state.time_s;
    rec.position = state.position;
    if (m_.returning) {
      rec.action = "none";
      rec.reason = "already returning to the start; no hold fits";
    }
    const PlanPosition where = where_on_plan(state);
    std::string why;
    std::optional<DetourStart> entry = detour_start(where, check, why);
    if (!m_.returning && entry &&
        enter_hold(*entry, HoldMode::AtDetourStart, check, footprints, found, events, event_index, state, rec)) {
      result.contingencies.push_back(rec);
      return "hold";
    }
    // The unsafe part is too close to reach a hold entry ahead: turn onto a loiter at once.
    if (!m_.returning) {
      DetourStart here;
      here.segment_end = where.target;
      here.point = where.point;
      here.s_m = where.s_m;
      here.approach_from = m_.plan[where.target - 1];
      if (enter_hold(here, HoldMode::Immediate, check, footprints, found, events, event_index, state, rec)) {
        result.contingencies.push_back(rec);
        return "hold";
      }
    }
    if (!m_.returning && entry && turn_back(*entry, state, where.s_m, rec)) {
      result.contingencies.push_back(rec);
      return "return";
    }
    // The last resort before flying on: a loiter the guidance can still fly safely,
    // judged without most of the tracking tolerance.
    if (!m_.returning) {
      DetourStart here;
      here.segment_end = where.target;
      here.point = where.point;
      here.s_m = where.s_m;
      here.approach_from = m_.plan[where.target - 1];
      if (enter_hold(here, HoldMode::Emergency, check, footprints, found, events, event_index, state, rec)) {
        result.contingencies.push_back(rec);
        return "emergency-hold";
      }
    }
    rec.action = "none";
    if (rec.reason.empty()) {
      rec.reason = entry ? "no loiter circle and no way back to the start could be validated"
                         : "no room to enter a hold or turn back: " + why;
    }
    result.contingencies.push_back(rec);
    return "replan-failed";
  }

  /// Where a hold starts: tangentially at the detour start on the plan; at once where the
  /// vehicle is, on its heading (the unsafe part is too close for anything else); or, when
  /// no certified hold fits at all, an emergency loiter after up to two laps of straight
  /// flight, validated with a reduced tracking allowance (emergency_tolerance_m).
  enum class HoldMode { AtDetourStart, Immediate, Emergency };
  /// The guidance stays well within this of its path (docs/simulation.md: 0.4 m measured).
  static constexpr double emergency_tolerance_m = 1.0;

  /// The map and validator an emergency hold is judged with: the bare limits plus
  /// emergency_tolerance_m, on the map as known now.
  const TrajectoryValidator& emergency_validator() {
    if (!emergency_map_ || emergency_revision_ != m_.map->revision()) {
      emergency_limits_ = vehicle_;
      emergency_limits_.tracking_tolerance_m = std::min(emergency_tolerance_m, vehicle_.tracking_tolerance_m);
      emergency_map_ = std::make_unique<EquivalentDigitalMap>(
          m_.map->with_lateral_margin(emergency_limits_.certified_lateral_margin_m()));
      emergency_validator_ = std::make_unique<TrajectoryValidator>(*emergency_map_, emergency_limits_);
      emergency_revision_ = m_.map->revision();
    }
    return *emergency_validator_;
  }

  bool enter_hold(const DetourStart& entry, HoldMode mode, const RemainingCheck& check,
                  const std::vector<MapBounds>& footprints, const std::vector<std::size_t>& found,
                  std::span<const PopUpEvent> events, std::size_t event_index, const VehicleState& state,
                  ContingencyRecord& rec) {
    const bool here = mode != HoldMode::AtDetourStart;
    const double radius = m_.validator.radii().horizontal_m;
    const Vec3& a = m_.plan[entry.segment_end - 1];
    const Vec3& b = m_.plan[entry.segment_end];
    const Vec2 d = horizontal(b) - horizontal(a);
    if (!(radius > 0.0) || (!here && d.norm() < 1e-9)) {
      rec.reason = "no turn radius or no direction to hold on";
      return false;
    }
    const double heading = here ? state.yaw_rad : std::atan2(d.y(), d.x());
    std::vector<Vec3> truncated(m_.plan.begin(), m_.plan.begin() + std::ptrdiff_t(entry.segment_end));
    truncated.push_back(here ? state.position : entry.at_waypoint ? m_.plan[entry.segment_end] : entry.point);
    // A hold from where the vehicle is has no way to it to fly (or judge) first.
    const FlyablePath approach = here ? FlyablePath{} : m_.validator.path_of(truncated);
    if (!here && !check_remaining(m_.validator, m_.cost, approach, std::max(0.0, m_.route_s() - 1.0)).safe()) {
      rec.reason = "the way to the hold entry is not safe";
      return false;
    }
    const TrajectoryValidator& judge = mode == HoldMode::Emergency ? emergency_validator() : m_.validator;
    const Vec3 dir(std::cos(heading), std::sin(heading), 0.0);
    // An emergency loiter may use the full yaw rate: entered from the vehicle's own state
    // (its position and heading, or straight on from them) a constant full-rate turn is
    // flown exactly, so it needs no room for corrections.
    std::vector<double> radii{radius};
    if (mode == HoldMode::Emergency && vehicle_.max_yaw_rate_radps > 0.0) {
      radii.push_back(vehicle_.speed_mps / vehicle_.max_yaw_rate_radps);
    }
    for (const double r : radii) {
    const double lap_m = 2.0 * std::numbers::pi * r;
    const int straight_quarters = mode == HoldMode::AtDetourStart ? 0 : 8;
    for (int q = 0; q <= straight_quarters; ++q) {
      const Vec3 entry_point = truncated.back() + (q * lap_m / 4.0) * dir;
      std::vector<PathPiece> lead;
      if (q > 0) {
        lead.push_back(PathPiece::line(truncated.back(), entry_point, truncated.size() - 2));
        if (!judge.piece_ok(lead.back())) break;  // a longer straight only goes further in
      }
      for (const bool left : {true, false}) {
        const HoldPattern hold = HoldPattern::at(entry_point, heading, r, left);
        const auto circle = hold.pieces(truncated.size() - 2);
        if (!judge.piece_ok(circle[0]) || !judge.piece_ok(circle[1])) continue;
        remember_resume(entry, check, footprints, found, events, event_index);
        m_.plan = truncated;
        m_.route = approach;
        m_.route.waypoints = truncated;
        if (m_.route.piece_start_m.empty()) m_.route.piece_start_m.push_back(0.0);
        for (const PathPiece& piece : lead) append_piece(piece);
        m_.hold_first = m_.route.pieces.size();
        for (const PathPiece& piece : circle) append_piece(piece);
        if (here) m_.progress = {0, 0.0};
        m_.hold = hold;
        m_.retries = 0;
        const double lap_s = lap_m / vehicle_.speed_mps;
        const double interval = options_.hold_retry_interval_s > 0.0 ? options_.hold_retry_interval_s : lap_s;
        const double to_entry_s = here ? q * lap_s / 4.0 : (entry.s_m - where_on_plan(state).s_m) / vehicle_.speed_mps;
        m_.next_retry_s = state.time_s + to_entry_s + interval;
        rec.action = mode == HoldMode::Emergency ? "emergency-hold" : "hold";
        rec.centre = Vec3(hold.centre.x(), hold.centre.y(), hold.altitude_m);
        rec.radius_m = r;
        const std::string where_text = "(" + std::to_string(std::lround(entry_point.x())) + ", " +
                                       std::to_string(std::lround(entry_point.y())) + ")";
        rec.reason = std::string("no feasible continuation; loiter ") + (left ? "left" : "right") +
                     " on the turn radius entered " +
                     (mode == HoldMode::AtDetourStart ? "at " + where_text
                      : mode == HoldMode::Immediate   ? "at once where the vehicle is " + where_text
                                                      : "after " + std::to_string(std::lround(q * lap_m / 4.0)) +
                                                            " m straight on at " + where_text) +
                     (mode == HoldMode::Emergency
                          ? ": no certified hold fits, so it is validated with the bare limits plus a " +
                                std::to_string(std::lround(judge.band_allowance_m())) + " m tracking allowance"
                          : ", validated against the map");
        return true;
      }
    }
    }
    rec.reason = "no loiter circle at the hold entry clears the map";
    return false;
  }

  void append_piece(const PathPiece& piece) {
    m_.route.pieces.push_back(piece);
    m_.route.piece_start_m.push_back(m_.route.piece_start_m.back() + piece.length_m());
  }

  /// What a hold interrupts (the old plan with the entry made a waypoint) and the local
  /// goals to try on it, to resume from the hold.
  void remember_resume(const DetourStart& entry, const RemainingCheck& check, const std::vector<MapBounds>& footprints,
                       const std::vector<std::size_t>& found, std::span<const PopUpEvent> events,
                       std::size_t event_index) {
    m_.resume_plan = splice_detour(m_.plan, entry, std::vector<Vec3>{entry.point, entry.point},
                                   entry.segment_end + (entry.at_waypoint ? 1 : 0));
    m_.resume_goals = local_goals(entry, check, footprints, found, events);
    for (std::size_t& g : m_.resume_goals) g += entry.at_waypoint ? 0 : 1;
    std::erase_if(m_.resume_goals, [&](std::size_t g) { return g >= m_.resume_plan.size(); });
    if (m_.resume_goals.empty() || m_.resume_goals.back() != m_.resume_plan.size() - 1) {
      m_.resume_goals.push_back(m_.resume_plan.size() - 1);
    }
    m_.resume_event = event_index;
  }

  bool turn_back(const DetourStart& entry, const VehicleState& state, double vehicle_s, ContingencyRecord& rec) {
    if (fallback_ == nullptr) {
      rec.reason += "; no global planner to turn back with";
      return false;
    }
    const double flown = entry.s_m;
    PlanningProblem problem{*m_.map, vehicle_, m_.validator, m_.cost, entry.point, m_.home,
                            std::max(1.0, m_.max_range_m - flown), entry.approach_from, std::nullopt};
    PlanResult plan = fallback_->plan(problem, options_.global_fallback_options);
    if (!plan.found()) {
      rec.reason += "; no way back to the start: " + plan.reason;
      return false;
    }
    std::vector<Vec3> spliced(m_.plan.begin(), m_.plan.begin() + std::ptrdiff_t(entry.segment_end));
    spliced.insert(spliced.end(), plan.trajectory.points.begin(), plan.trajectory.points.end());
    const FlyablePath path = m_.validator.path_of(spliced);
    const RemainingCheck after = check_remaining(m_.validator, m_.cost, path, std::max(0.0, vehicle_s - 1.0));
    if (!after.safe() || !plan.verdict.feasible()) {
      rec.reason += "; the way back is not safe: " + describe(after.safe() ? plan.verdict.violations : after.safety);
      return false;
    }
    const std::size_t leg = m_.route.pieces.empty() ? 0 : m_.route.pieces[std::min(m_.progress.piece, m_.route.pieces.size() - 1)].leg;
    m_.set_plan(std::move(spliced));
    relocate(state, leg);
    m_.returning = true;
    rec.action = "return";
    rec.reason = "no feasible continuation and no hold fits; turning back to the start (" +
                 std::to_string(std::lround(plan.cost.length_m)) + " m)";
    return true;
  }

  /// From the hold: leave at the circle point one lead ahead, on its tangent, towards a
  /// goal past the unsafe part (local replanner with a widened window, then the global
  /// planner). `now`: the hold itself became unacceptable.
  bool retry_from_hold(const VehicleState& state, SimulationResult& result, bool now) {
    const HoldPattern& hold = *m_.hold;
    const double lap_s = 2.0 * std::numbers::pi * hold.radius_m / vehicle_.speed_mps;
    m_.next_retry_s = state.time_s + (options_.hold_retry_interval_s > 0.0 ? options_.hold_retry_interval_s : lap_s);
    ++m_.retries;
    ContingencyRecord rec;
    rec.time_s = state.time_s;
    rec.position = state.position;
    rec.action = "hold-retry";
    rec.centre = Vec3(hold.centre.x(), hold.centre.y(), hold.altitude_m);
    rec.radius_m = hold.radius_m;

    // Exit points round the circle, from one lead ahead on: the vehicle leaves on the
    // tangent at x, straight to l, where the continuation starts.
    struct Exit {
      PathProgress at;
      Vec3 x, l;
      double flown_m;
    };
    std::vector<Exit> exits;
    const double lead = vehicle_.speed_mps * options_.replan_lead_time_s;
    const double lap_m = 2.0 * std::numbers::pi * hold.radius_m;
    constexpr int exit_points = 8;
    for (int k = 0; k < exit_points; ++k) {
      const double ahead = lead + lap_m * k / exit_points;
      const PathProgress at = advance_on_circle(ahead);
      const PathPiece& arc = m_.route.pieces[at.piece];
      const Vec3 x = arc.at(at.u);
      const double heading = arc.heading_at(at.u);
      const Vec3 l = x + vehicle_.min_leg_length_m * Vec3(std::cos(heading), std::sin(heading), 0.0);
      if (m_.validator.point_ok(l) && m_.validator.segment_ok(x, l)) exits.push_back({at, x, l, m_.flown_m + ahead});
    }
    std::vector<Vec3>& old = m_.resume_plan;
    const std::vector<double> s = cumulative_length_m(old);

    std::vector<Vec3> accepted;
    std::size_t used = 0;
    std::string why = exits.empty() ? "no exit from the hold clears the map" : "every attempt failed";
    std::size_t attempt_no = 0;
    for (std::size_t e = 0; e < exits.size() && accepted.empty() && local_ != nullptr; ++e) {
      const Vec3& x = exits[e].x;
      const Vec3& l = exits[e].l;
      for (std::size_t g : m_.resume_goals) {
        ReplanAttempt attempt;
        const double max_length = m_.max_range_m - exits[e].flown_m - (l - x).norm() - (s.back() - s[g]);
        if (!(max_length > 0.0)) continue;
        LocalResult local = run_local(x, l, old, g, max_length,
                                      replan_seed(seed_, 1000 + m_.resume_event, m_.retries * 256 + attempt_no++),
                                      options_.hold_window_scale, attempt);
        if (local.status != LocalStatus::Success) {
          why = attempt.reason;
          continue;
        }
        std::vector<Vec3> plan{x};
        plan.insert(plan.end(), local.detour.begin(), local.detour.end());
        plan.insert(plan.end(), old.begin() + std::ptrdiff_t(g) + 1, old.end());
        const std::string reason = accept(local.detour, x, l, old[g], depart_point(old, g, m_.validator),
                                          max_length, plan, 0.0);
        if (reason.empty()) {
          accepted = std::move(plan);
          used = e;
          rec.reason = "local " + attempt.planner + " from the hold to waypoint " + std::to_string(g);
          break;
        }
        why = reason;
      }
    }
    // The global planner and the way back start from the first exit that clears.
    const PathProgress exit_at = !accepted.empty() ? exits[used].at : !exits.empty() ? exits.front().at : m_.progress;
    const Vec3 x = !exits.empty() ? exits[used].x : state.position;
    const Vec3 l = !exits.empty() ? exits[used].l : state.position;
    const double flown_m = !exits.empty() ? exits[used].flown_m : m_.flown_m;
    bool no_route = false;  // the global planner proved there is none within the range
    if (accepted.empty() && !exits.empty() && fallback_ != nullptr && options_.global_fallback) {
      PlanningProblem problem{*m_.map, vehicle_, m_.validator, m_.cost, l, old.back(),
                              std::max(1.0, m_.max_range_m - flown_m - (l - x).norm()), x,
                              depart_point(old, old.size() - 1, m_.validator)};
      PlanResult plan = fallback_->plan(problem, options_.global_fallback_options);
      if (plan.found()) {
        std::vector<Vec3> candidate{x};
        candidate.insert(candidate.end(), plan.trajectory.points.begin(), plan.trajectory.points.end());
        const FlyablePath path = m_.validator.path_of(candidate);
        if (plan.verdict.feasible() && check_remaining(m_.validator, m_.cost, path, 0.0).safe()) {
          accepted = std::move(candidate);
          rec.reason = "global " + std::string(fallback_->name()) + " from the hold to the goal";
        } else {
          why = "global re-plan from the hold rejected by the validator";
        }
      } else {
        why = "global re-plan from the hold: " + plan.reason;
        no_route = plan.status == PlanStatus::NoPath;
      }
    }
    if (accepted.empty() && !exits.empty() && !m_.returning &&
        (no_route || m_.retries >= std::max<std::size_t>(options_.max_hold_retries, 1))) {
      // Holding longer only burns the range a way back needs: turn back to the start now.
      accepted = way_back(x, l, flown_m, why);
      if (!accepted.empty()) {
        rec.action = "return";
        rec.reason = "no continuation from the hold (" + why + "); turning back to the start from it";
        leave_hold(exit_at, std::move(accepted));
        m_.returning = true;
        result.contingencies.push_back(rec);
        return true;
      }
    }
    if (accepted.empty()) {
      rec.reason = (now ? "the hold became unsafe and " : "") + std::string("no continuation from the hold yet (") +
                   why + ")";
      result.contingencies.push_back(rec);
      if (no_route) m_.retries = std::max<std::size_t>(options_.max_hold_retries, 1);  // nothing will change
      return false;
    }
    leave_hold(exit_at, std::move(accepted));
    rec.action = "hold-exit";
    result.contingencies.push_back(rec);
    return true;
  }

  /// A plan from the hold's exit x (leaving on its tangent to l) back to the start, or
  /// empty (with why) when none is safe within the range left.
  std::vector<Vec3> way_back(const Vec3& x, const Vec3& l, double flown_m, std::string& why) const {
    if (fallback_ == nullptr) return {};
    PlanningProblem problem{*m_.map, vehicle_, m_.validator, m_.cost, l, m_.home,
                            std::max(1.0, m_.max_range_m - flown_m - (l - x).norm()), x, std::nullopt};
    PlanResult plan = fallback_->plan(problem, options_.global_fallback_options);
    if (!plan.found()) {
      why += "; no way back to the start: " + plan.reason;
      return {};
    }
    std::vector<Vec3> back{x};
    back.insert(back.end(), plan.trajectory.points.begin(), plan.trajectory.points.end());
    if (!plan.verdict.feasible() || !check_remaining(m_.validator, m_.cost, m_.validator.path_of(back), 0.0).safe()) {
      why += "; the way back is not safe";
      return {};
    }
    return back;
  }

  PathProgress advance_on_circle(double distance_m) const {
    PathProgress at = m_.progress;
    double left = distance_m;
    while (true) {
      const double len = m_.route.pieces[at.piece].horizontal_length_m;
      const double rest = (1.0 - at.u) * len;
      if (left <= rest) {
        at.u += left / len;
        return at;
      }
      left -= rest;
      at.piece = at.piece + 1 < m_.route.pieces.size() ? at.piece + 1 : m_.hold_first;
      at.u = 0.0;
    }
  }

  /// The route becomes: the rest of the circle to the exit point, then the new plan.
  void leave_hold(PathProgress exit_at, std::vector<Vec3> plan) {
    FlyablePath route = m_.validator.path_of(plan);
    std::vector<PathPiece> lead;
    PathProgress at = m_.progress;
    while (true) {
      const PathPiece& arc = m_.route.pieces[at.piece];
      if (at.piece == exit_at.piece && exit_at.u >= at.u) {
        if (exit_at.u > at.u) lead.push_back(arc.sub_piece(at.u, exit_at.u));
        break;
      }
      if (at.u < 1.0) lead.push_back(arc.sub_piece(at.u, 1.0));
      at = {at.piece + 1 < m_.route.pieces.size() ? at.piece + 1 : m_.hold_first, 0.0};
    }
    for (PathPiece& p : lead) p.leg = 0;
    route.pieces.insert(route.pieces.begin(), lead.begin(), lead.end());
    route.piece_start_m.assign(route.pieces.size() + 1, 0.0);
    for (std::size_t k = 0; k < route.pieces.size(); ++k) {
      route.piece_start_m[k + 1] = route.piece_start_m[k] + route.pieces[k].length_m();
    }
    m_.plan = std::move(plan);
    m_.route = std::move(route);
    m_.progress = {0, 0.0};
    m_.hold.reset();
  }

  Mission& m_;
  const VehicleLimits& vehicle_;
  const SimulationOptions& options_;
  LocalReplanner* local_;
  GlobalPlanner* fallback_;
  std::uint64_t seed_;
  Pending pending_;
  VehicleLimits emergency_limits_;
  std::unique_ptr<EquivalentDigitalMap> emergency_map_;
  std::unique_ptr<TrajectoryValidator> emergency_validator_;
  std::uint64_t emergency_revision_ = ~std::uint64_t{0};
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

/// The flown track judged with the bare limits against the map as it was at each moment:
/// the track is cut at each event's appearance time and each part judged on the map
/// holding the events that had appeared by then.
ValidationReport judge_flown(const EquivalentDigitalMap& initial, const VehicleLimits& vehicle,
                             std::span<const PopUpEvent> events, const Trajectory& flown,
                             double max_range_m) {
  EquivalentDigitalMap map = initial.with_lateral_margin(
      TrajectoryValidator::required_lateral_margin_m(vehicle, PathModel::Polyline));
  const ValidatorOptions polyline{PathModel::Polyline};
  std::vector<const PopUpEvent*> order;
  for (const PopUpEvent& e : events) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(),
                   [](const PopUpEvent* a, const PopUpEvent* b) { return a->appear_time_s < b->appear_time_s; });
  ValidationReport total;
  total.validated = true;
  total.min_clearance_m = std::numeric_limits<double>::infinity();
  total.max_range_m = max_range_m;
  const std::size_t n = flown.points.size();
  auto judge_part = [&](std::size_t begin, std::size_t end) {
    if (end <= begin) return;
    const TrajectoryValidator judge(map, vehicle, polyline);
    const std::span<const Vec3> part(flown.points.data() + begin, end - begin + 1);
    const ValidationReport r = judge.check_safety(make_polyline_path(part), 0.0);
    for (Violation v : r.violations) {
      v.segment += begin;
      total.violations.push_back(v);
    }
    total.min_clearance_m = std::min(total.min_clearance_m, r.min_clearance_m);
  };
  std::size_t begin = 0;
  for (const PopUpEvent* e : order) {
    // The first sample at or after the appearance is judged with the event.
    std::size_t c = begin;
    while (c < n && flown.extra(c, 0) < e->appear_time_s) ++c;
    if (c >= n) break;
    judge_part(begin, c);
    if (e->threat) map.add_threat(*e->threat);
    if (e->no_fly_zone) map.add_no_fly_zone(*e->no_fly_zone);
    begin = c;
  }
  judge_part(begin, n == 0 ? 0 : n - 1);
  // The constraints that are not about the map: the samples' turns and climbs, the range.
  const TrajectoryValidator judge(map, vehicle, polyline);
  const ValidationReport whole = judge.validate(flown.points, max_range_m, true);
  for (const Violation& v : whole.violations) {
    switch (v.kind) {
      case ViolationKind::Turn:
      case ViolationKind::Climb:
      case ViolationKind::MaxRange:
      case ViolationKind::TooFewPoints:
      case ViolationKind::NonFinite: total.violations.push_back(v); break;
      default: break;
    }
  }
  total.length_m = whole.length_m;
  return total;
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
  mission.set_plan(result.reference);
  mission.home = reference.front();
  mission.max_range_m = vehicle_.resolved_max_range_m(reference.front(), reference.back());
  result.max_range_m = mission.max_range_m;

  const PointMassKinematics kinematics(vehicle_);
  const double dt = options_.time_step_s;
  const double step_m = vehicle_.speed_mps * dt;
  PathGuidanceOptions gopt;
  gopt.cross_track_length_m = options_.cross_track_length_m > 0.0 ? options_.cross_track_length_m : 4.0 * step_m;
  gopt.altitude_length_m = gopt.cross_track_length_m;
  const PathGuidance guidance(gopt, dt);
  EventMonitor monitor(events, vehicle_.sensor_range_m);
  Replanning replanning(mission, vehicle_, options_, local, fallback, seed);

  VehicleState state;
  state.position = reference.front();
  const PathPiece& first = mission.route.pieces.front();
  state.yaw_rad = first.heading_at(0.0);
  state.pitch_rad = std::clamp(flight_path_angle_rad(first, 0.0), -vehicle_.max_climb_rad, vehicle_.max_climb_rad);
  const double time_limit =
      options_.time_limit_s > 0.0 ? options_.time_limit_s : 3.0 * mission.max_range_m / vehicle_.speed_mps;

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
    const std::vector<std::size_t> found = monitor.poll(state.time_s, state.position);
    if (!found.empty()) replanning.handle(events, found, state, monitor, result);
    replanning.tick(events, state, result);
    if (mission.hold && mission.retries >= std::max<std::size_t>(options_.max_hold_retries, 1) &&
        mission.in_hold_circle()) {
      result.status = MissionStatus::Holding;
      result.reason = "holding in a validated loiter: no continuation found after " +
                      std::to_string(mission.retries) + " retries";
      break;
    }

    TrackError where = guidance.locate(mission.route, state.position, mission.progress);
    if (mission.in_hold_circle() && where.at.piece + 1 == mission.route.pieces.size() && where.at.u >= 1.0) {
      where = guidance.locate(mission.route, state.position, {mission.hold_first, 0.0});  // next lap
    }
    mission.progress = where.at;
    const Vec3& goal = mission.plan.back();
    const double to_goal = (state.position - goal).norm();
    if (!mission.hold && to_goal <= options_.goal_radius_m) {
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
    rates = kinematics.step(state, command, dt);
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
  result.final_waypoints_verdict = mission.validator.validate(mission.plan, mission.max_range_m, true);
  result.final_waypoints_cost = mission.cost.evaluate(mission.validator.path_of(mission.plan));
  result.flown_verdict = judge_flown(initial_map_, vehicle_, events, result.flown, mission.max_range_m);
  result.flown_cost = mission.cost.evaluate(result.flown.points);
  return result;
}

}  // namespace uavplan
