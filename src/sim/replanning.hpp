#pragma once
// The replanning state machine of the flight simulation (docs/simulation.md): what one run
// mutates (Mission) and the repair, hold and retry logic (Replanning). Private to src/sim;
// replanning.cpp holds the repair, contingency.cpp the safe answers when no detour exists.
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/core/deadline.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/sim/event_monitor.hpp"
#include "uavplan/sim/flight_simulator.hpp"
#include "uavplan/sim/path_guidance.hpp"
#include "uavplan/sim/point_mass.hpp"
#include "uavplan/sim/plan_repair.hpp"
#include "escape_manoeuvre.hpp"
#include "hold_pattern.hpp"

namespace uavplan::sim_detail {

using Clock = std::chrono::steady_clock;

/// The first few violations in words, for reasons and triggers.
std::string describe(const std::vector<Violation>& violations);
/// Where a new event reaches: a zone's footprint, or where a threat's probability is at
/// least min_probability.
MapBounds footprint_of(const PopUpEvent& event, double min_probability, double unit_m);

/// Arc length of a place on the path (0 on an empty path).
inline double arc_length_at(const FlyablePath& path, const PathProgress& at) {
  if (path.pieces.empty()) return 0.0;
  const std::size_t k = std::min(at.piece, path.pieces.size() - 1);
  return path.piece_start_m[k] + at.u * (path.piece_start_m[k + 1] - path.piece_start_m[k]);
}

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
  /// The range the waypoints of `plan` may use from plan[0] on: max_range_m less what was
  /// flown before the vehicle was on them where it is (the final waypoints' verdict).
  double plan_budget_m = 0.0;
  Vec3 home = Vec3::Zero();
  bool returning = false;
  double flown_m = 0.0;  ///< 3D length flown so far

  // A validated hold: the route ends in its circle (from piece hold_first on, two laps of
  // two half arcs each, the second where the guidance looks ahead past the first), flown round
  // until a continuation is accepted.
  std::optional<HoldPattern> hold;
  std::size_t hold_first = 0;
  double next_retry_s = 0.0;
  std::size_t retries = 0;
  /// What the hold interrupted: the old plan (with the entry as a waypoint), the entry on
  /// it, and the local goals to try.
  std::vector<Vec3> resume_plan;
  std::vector<std::size_t> resume_goals;
  /// The hold's entry: its index in resume_plan.
  std::size_t resume_entry = 0;
  /// The complete grid search found no route from the hold to the goal, or the start,
  /// within the range left.
  bool goal_unreachable = false;
  bool home_unreachable = false;
  std::size_t resume_event = 0;

  Mission(const EquivalentDigitalMap& initial, const VehicleLimits& vehicle, CostWeights weights)
      : map(std::make_shared<EquivalentDigitalMap>(initial)), validator(*map, vehicle), cost(*map, weights) {}

  /// The route begins with this many pieces flown before plan[0]: the rest of a hold's
  /// circle to the exit the plan leaves from.
  std::size_t lead_pieces = 0;

  void set_plan(std::vector<Vec3> waypoints) {
    plan = std::move(waypoints);
    route = keep_lead(validator.path_of(plan));
  }
  /// `path` with what is left of the lead in front of it, while the vehicle is still on
  /// the lead (a plan changed then would otherwise lose the piece the vehicle is on, and
  /// the guidance would cut across to the plan); the vehicle is then at its start.
  FlyablePath keep_lead(FlyablePath path) {
    if (lead_pieces == 0 || progress.piece >= lead_pieces || progress.piece >= route.pieces.size()) {
      lead_pieces = 0;
      return path;
    }
    std::vector<PathPiece> lead;
    if (progress.u < 1.0) lead.push_back(route.pieces[progress.piece].sub_piece(progress.u, 1.0));
    for (std::size_t k = progress.piece + 1; k < lead_pieces; ++k) lead.push_back(route.pieces[k]);
    path.pieces.insert(path.pieces.begin(), lead.begin(), lead.end());
    path.piece_start_m.assign(path.pieces.size() + 1, 0.0);
    for (std::size_t k = 0; k < path.pieces.size(); ++k) {
      path.piece_start_m[k + 1] = path.piece_start_m[k] + path.pieces[k].length_m();
    }
    lead_pieces = lead.size();
    progress = {0, 0.0};
    return path;
  }
  double route_s() const { return arc_length_at(route, progress); }
  /// The route's length before plan[0] (the lead), and what of it is still to fly: the
  /// route's arc lengths less the first are the plan's.
  double lead_m() const {
    return lead_pieces > 0 && lead_pieces < route.piece_start_m.size() ? route.piece_start_m[lead_pieces] : 0.0;
  }
  double lead_left_m() const { return std::max(0.0, lead_m() - route_s()); }
  /// Whether what is left of the lead is certified on the map as it is now (an event may
  /// have made it unsafe: a plan adopted then keeps it in front).
  bool lead_clear() const {
    if (lead_pieces == 0 || progress.piece >= lead_pieces) return true;
    if (!validator.piece_ok(route.pieces[progress.piece].sub_piece(progress.u, 1.0))) return false;
    for (std::size_t k = progress.piece + 1; k < lead_pieces; ++k) {
      if (!validator.piece_ok(route.pieces[k])) return false;
    }
    return true;
  }
  bool in_hold_circle() const { return hold && progress.piece >= hold_first; }
  /// The leg of `plan` the vehicle is flying (a splice keeps the legs up to it).
  std::size_t current_leg() const {
    return route.pieces.empty() ? 0 : route.pieces[std::min(progress.piece, route.pieces.size() - 1)].leg;
  }
};

/// The vehicle's place on a plan's flyable path, found from the first piece of the leg it
/// is flying, as the guidance finds it.
/// The vehicle's place and error on `path`, found from the first piece of leg `leg`.
TrackError track_on(const FlyablePath& path, const Vec3& position, std::size_t leg, double time_step_s);
PathProgress progress_on(const FlyablePath& path, const Vec3& position, std::size_t leg, double time_step_s);
/// Its arc length.
inline double arc_on(const FlyablePath& path, const Vec3& position, std::size_t leg, double time_step_s) {
  return arc_length_at(path, progress_on(path, position, leg, time_step_s));
}
/// Empty when every turn of the path from `leg` on fits its legs; else which leg does not.
std::string unflyable_leg_from(const FlyablePath& path, std::size_t leg);

/// The guidance the flight is flown with (and its escapes judged with).
inline PathGuidanceOptions flight_guidance_options(const SimulationOptions& options, const VehicleLimits& vehicle) {
  PathGuidanceOptions g;
  const double step_m = vehicle.speed_mps * options.time_step_s;
  g.cross_track_length_m = options.cross_track_length_m > 0.0 ? options.cross_track_length_m : 4.0 * step_m;
  g.altitude_length_m = g.cross_track_length_m;
  return g;
}

class Replanning {
 public:
  Replanning(Mission& mission, const VehicleLimits& vehicle, const SimulationOptions& options, LocalReplanner* local,
             GlobalPlanner* fallback, std::uint64_t seed)
      : m_(mission),
        vehicle_(vehicle),
        options_(options),
        local_(local),
        fallback_(fallback),
        seed_(seed),
        guidance_(flight_guidance_options(options, vehicle), options.time_step_s),
        kinematics_(vehicle) {}
  /// Fuses the newly known events and repairs the plan if it has become unacceptable.
  void handle(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found, const VehicleState& state,
              const EventMonitor& monitor, SimulationResult& result);
  /// Called every step: a decision asked for is made once its budget has been flown, a
  /// hold retries on its schedule, and a plan left unsafe after a failed repair (nothing
  /// could be validated) is looked at again every lead time: the vehicle keeps trying to
  /// get out rather than flying on into it.
  void tick(std::span<const PopUpEvent> events, const VehicleState& state, SimulationResult& result);
  /// The simulated time a decision asked for is due (the flight's step is cut to reach
  /// it exactly), or nothing.
  std::optional<double> decision_due_s() const { return asked_ ? std::optional<double>(asked_->due_s) : std::nullopt; }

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
    ReplanAction action = ReplanAction::None;
    double added_exposure_m = 0.0;
    std::size_t violations = 0;
  };
  /// A decision asked for and not yet made: the vehicle flies its budget on its plan
  /// first (SimulationOptions::decision_time_cap_s).
  struct Asked {
    double asked_s = 0.0;
    double due_s = 0.0;
    double contact_s = 0.0;
    double budget_s = 0.0;
    double exposure_before = 0.0;
    /// The detection records it answers, from this one on (none for a retry).
    std::size_t first_record = 0;
    bool detection = false;
  };
  /// Why the rest of the plan (its check) is unacceptable, or empty.
  std::string trigger_of(const RemainingCheck& check, double exposure_before) const;
  /// The decision's budget for a plan check made where the vehicle is: B of
  /// SimulationOptions::decision_time_cap_s, from its time to contact (set).
  double decision_budget(const RemainingCheck& check, const VehicleState& state, double reach_m,
                         double& contact_s) const;
  /// Asks for a decision: made at once when its budget is zero, else when the budget has
  /// been flown (tick).
  void ask(std::span<const PopUpEvent> events, const VehicleState& state, double exposure_before, double reach_m,
           std::optional<std::size_t> first_record, SimulationResult& result);
  /// Makes the decision asked for, and notes its answer on the detections it answers.
  void decide(std::span<const PopUpEvent> events, const VehicleState& state, const Asked& asked,
              SimulationResult& result);
  /// Checks the rest of the plan on the current map and, when it is unacceptable,
  /// repairs it, or takes a contingency.
  Response respond(std::span<const PopUpEvent> events, const VehicleState& state, double exposure_before,
                   SimulationResult& result);

  /// Starts the clock of a decision (SimulationOptions::decision_budget_s, and its own
  /// budget on the measured clock).
  void start_decision();
  /// `cap`, or what is left of the decision's budget when that is less (0 when spent).
  double budget_for(double cap) const;
  bool decision_spent() const;

  PlanPosition where_on_plan(const VehicleState& state) const;
  LocalResult run_local(const Vec3& approach, const Vec3& start, const std::vector<Vec3>& plan, std::size_t goal,
                        double max_length, std::uint64_t seed, double window, double budget, ReplanAttempt& attempt,
                        double work = 1.0);
  bool repair(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found, const VehicleState& state,
              const RemainingCheck& check, const std::string& trigger, const std::vector<MapBounds>& footprints,
              SimulationResult& result);
  ReplanRecord new_record(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found,
                          const VehicleState& state, const std::string& trigger, const SimulationResult& result) const;
  std::optional<DetourStart> detour_start(const PlanPosition& where, const RemainingCheck& check,
                                          std::string& why) const;
  std::vector<std::size_t> local_goals(const DetourStart& start, const RemainingCheck& check,
                                       const std::vector<MapBounds>& footprints, const std::vector<std::size_t>& found,
                                       std::span<const PopUpEvent> events, std::size_t tries) const;
  /// Empty when acceptable, else why not. The detour is judged joined to the plan at both
  /// ends, and the whole new plan from the vehicle (at `position` on leg `vehicle_leg` of
  /// it) on must be flyable and safe as flown.
  std::string accept(const std::vector<Vec3>& detour, const Vec3& approach, const Vec3& start, const Vec3& goal,
                     const Vec3& depart, double max_length_m, const std::vector<Vec3>& new_plan, const Vec3& position,
                     std::size_t vehicle_leg) const;
  CostBreakdown replaced_cost(const DetourStart& start, std::size_t goal) const;
  /// The new plan replaces the old one; the vehicle's leg is unchanged (the detour starts
  /// ahead of it), so its progress is found again from the first piece of that leg.
  void adopt(std::vector<Vec3> plan, const VehicleState& state, ReplanRecord& rec, const ReplanAttempt& attempt);
  void relocate(const VehicleState& state, std::size_t leg);
  /// The flight's range left for a plan from the vehicle to the point plan_s_m along the
  /// plan (SPEC §4 eq. 4 counts the whole flight: what was flown, holds included, and
  /// what is left to fly). One number that every repair, hold exit and way back draws on.
  double range_left_m(double plan_s_m, const PlanPosition& where) const;
  /// Non-empty when the vehicle, where it is, would be further off `path` (a joined plan)
  /// than it is off the route it flies: the join is behind it.
  std::string late_join(const FlyablePath& path, const Vec3& position, std::size_t vehicle_leg) const;
  /// Where the check of the rest of the route starts: the vehicle, or a hold's whole circle.
  double check_from_m() const;
  /// Mission::plan_budget_m for a plan just adopted, the vehicle on it.
  void note_plan_budget(const VehicleState& state);
  void try_global(const DetourStart& start, const VehicleState& state, ReplanRecord& rec);
  static void fill_global_attempt(const PlanResult& plan, ReplanAttempt& attempt);
  // ---- contingency (SPEC §4.1: a safe answer when no detour exists) ----
  ReplanAction contingency(const VehicleState& state, const RemainingCheck& check,
                           const std::vector<MapBounds>& footprints, const std::vector<std::size_t>& found,
                           std::span<const PopUpEvent> events, std::size_t event_index, SimulationResult& result);
  /// Where a hold starts: tangentially at the detour start on the plan; at once where the
  /// vehicle is, on its heading (the unsafe part is too close for anything else); or, when
  /// no certified hold fits at all, an emergency loiter after up to two laps of straight
  /// flight, validated with a reduced tracking allowance (emergency_tolerance_m).
  enum class HoldMode { AtDetourStart, Immediate, Emergency };
  /// The guidance stays well within this of its path (docs/simulation.md: 0.4 m measured).
  static constexpr double emergency_tolerance_m = 1.0;
  /// The map and validator an emergency hold is judged with: the bare limits plus
  /// emergency_tolerance_m, on the map as known now.
  const TrajectoryValidator& emergency_validator();
  /// keep_resume: a hold entered from a hold (or its way out) keeps what the first hold
  /// interrupted, to resume from.
  bool enter_hold(const DetourStart& entry, HoldMode mode, const RemainingCheck& check,
                  const std::vector<MapBounds>& footprints, const std::vector<std::size_t>& found,
                  std::span<const PopUpEvent> events, std::size_t event_index, const VehicleState& state,
                  ContingencyRecord& rec, bool keep_resume = false);
  /// Where the vehicle is, as a detour start on its plan (a hold entered at once).
  DetourStart here(const VehicleState& state) const;
  /// The hold became unsafe and no way out of it was found: a new hold from where the
  /// vehicle is (certified, then emergency), else the least harm.
  ReplanAction leave_unsafe_hold(const VehicleState& state, SimulationResult& result);
  /// When nothing is certified (SPEC §8.1): the escape manoeuvre that leaves the least
  /// violation, flown as a hold, or flying on when that leaves less. Returns the action
  /// ("least-harm" or "replan-failed") and sets least_harm_m_.
  /// unsafe_ahead_m: how far along the plan from the vehicle its unsafe part ends, when
  /// known: flying on is judged that far (and a lap on) at least.
  ReplanAction least_harm(const VehicleState& state, ContingencyRecord& rec,
                          std::optional<double> unsafe_ahead_m = std::nullopt);
  /// The harm of flying on along the route from the vehicle for horizon_m.
  Harm fly_on_harm(const VehicleState& state, double horizon_m) const;
  /// The route becomes the way to the hold (if any), the straight lead-in and the circle.
  void adopt_hold(const HoldPattern& hold, const std::vector<Vec3>& truncated, const FlyablePath& approach,
                  const std::vector<PathPiece>& lead, const std::array<PathPiece, 2>& circle, double to_entry_s,
                  const VehicleState& state);
  static std::string hold_reason(HoldMode mode, const EscapeManoeuvre& m, const Vec3& start, double allowance_m);
  void append_piece(const PathPiece& piece);
  /// What a hold interrupts (the old plan with the entry made a waypoint) and the local
  /// goals to try on it, to resume from the hold.
  void remember_resume(const DetourStart& entry, const RemainingCheck& check, const std::vector<MapBounds>& footprints,
                       const std::vector<std::size_t>& found, std::span<const PopUpEvent> events,
                       std::size_t event_index);
  bool turn_back(const DetourStart& entry, const VehicleState& state, ContingencyRecord& rec);
  /// From the hold: leave at the circle point one lead ahead, on its tangent, towards a
  /// goal past the unsafe part (local replanner with a widened window, then the global
  /// planner). `now`: the hold itself became unacceptable.
  bool retry_from_hold(const VehicleState& state, SimulationResult& result, bool now);
  /// A point round the hold where the vehicle may leave it: on the tangent at x, straight
  /// to l; flown_m is the flight's length when it gets there.
  struct HoldExit {
    PathProgress at;
    Vec3 x, l;
    double flown_m;
  };
  /// The way the vehicle came, flown backwards from one of the exits (the first whose
  /// join the validator accepts, in `used`), or empty (with why).
  std::vector<Vec3> way_back_along_reference(const std::vector<HoldExit>& exits, std::size_t& used,
                                             std::string& why) const;
  /// A global plan from one of the exits (in `used`) to `target` (the goal, departing
  /// towards `depart`, or the start), by the fallback and then a finer planner, from each
  /// exit in turn; or empty, with why and the last planner's status, when none is safe
  /// within the range left. `budgeted`: within the decision's budget (a continuation);
  /// else not cut (the way back, a contingency).
  std::vector<Vec3> global_from_hold(const std::vector<HoldExit>& exits, const Vec3& target,
                                     const std::optional<Vec3>& depart, bool budgeted, std::size_t& used,
                                     std::string& why, PlanStatus& status);
  PathProgress advance_on_circle(double distance_m) const;
  /// Whether the route from the vehicle round the hold to exit_at is certified.
  bool circle_safe_to(const PathProgress& exit_at) const;
  /// The route becomes: the rest of the circle to the exit point, then the new plan.
  void leave_hold(PathProgress exit_at, std::vector<Vec3> plan, double flown_at_exit_m);
  Mission& m_;
  const VehicleLimits& vehicle_;
  const SimulationOptions& options_;
  LocalReplanner* local_;
  GlobalPlanner* fallback_;
  std::uint64_t seed_;
  std::unique_ptr<GlobalPlanner> finer_planner_;     ///< the hold's second planner, made when first needed
  std::unique_ptr<GlobalPlanner> complete_planner_;  ///< and its last, grid A*
  PathGuidance guidance_;
  PointMassKinematics kinematics_;
  EscapeFlight escape_flight() const { return {guidance_, kinematics_, options_.time_step_s}; }
  Pending pending_;
  /// The excess the last contingency's least-harm answer was expected to leave (nullopt:
  /// a certified answer was taken, or none was looked for).
  std::optional<double> least_harm_m_;
  std::optional<Clock::time_point> decision_deadline_;
  std::optional<Asked> asked_;
  /// The decision being made: when asked for, its time to contact and budget (zeros
  /// outside one, and for a decision made at once).
  Asked deciding_{};
  VehicleLimits emergency_limits_;
  std::unique_ptr<EquivalentDigitalMap> emergency_map_;
  std::unique_ptr<TrajectoryValidator> emergency_validator_;
  std::uint64_t emergency_revision_ = ~std::uint64_t{0};
};

}  // namespace uavplan::sim_detail
