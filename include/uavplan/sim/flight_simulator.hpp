#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/sim/replan_action.hpp"
#include "uavplan/core/trajectory.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/local/local_replanner.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/planners/global_planner.hpp"
#include "uavplan/scenario/pop_up_event.hpp"
#include "uavplan/sim/path_guidance.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan {

/// Options of the flight simulation (docs/simulation.md). Zero means "derive from the
/// vehicle" where stated.
/// Most integration steps one flight may take (time limit / time step).
inline constexpr double max_simulation_steps = 1.0e7;
/// The longest step the flight is integrated with, seconds: the guidance tracks the paper
/// scenes within 0.4 m at 0.5 s, 1.6 m at 1 s, 6 m at 2 s (docs/simulation.md).
inline constexpr double max_integration_step_s = 0.5;

/// What clock a decision's time is on (docs/simulation.md, "Decisions in time").
/// Simulated: the flight waits the decision's budget in simulated time whatever the
/// computer took (the same seed gives the same flight on every machine); the wall time is
/// only measured, and a decision that took longer than its budget is flagged late.
/// Measured: the budget is also the decision's wall-clock deadline: a slower computer
/// gets a decision cut short (the contingency answers, SPEC §4.1) instead of a late one;
/// the flight then depends on the machine and its load.
enum class DecisionClock { Simulated, Measured };
std::string_view to_string(DecisionClock clock) noexcept;
/// By the names to_string gives ("simulated", "measured"); nullopt otherwise.
std::optional<DecisionClock> decision_clock_named(std::string_view name) noexcept;

struct SimulationOptions {
  /// Integration, event-polling and recording step of simulated time, seconds. A step
  /// over max_integration_step_s is split into equal sub-steps no longer than that, each
  /// flown, polled and recorded as a step.
  double time_step_s = 0.5;
  /// Simulated-time limit; zero: 3 x l_max / V.
  double time_limit_s = 0.0;
  /// Guidance convergence length (PathGuidanceOptions); zero: 4 steps of flight.
  double cross_track_length_m = 0.0;
  /// The mission ends when the vehicle comes this close (3D) to the goal, metres.
  double goal_radius_m = 100.0;
  /// The detour starts this much flight time ahead of where the vehicle was when the
  /// decision was asked for (covers the decision's time and the turn onto the detour),
  /// seconds: the decision's budget is flown first, then the detour starts the rest of
  /// this lead (at least two steps) ahead of where the vehicle is.
  double replan_lead_time_s = 4.0;
  /// The time budget B of a decision (docs/simulation.md, "Decisions in time"): the
  /// lesser of decision_time_cap_s and decision_time_fraction of the time to contact
  /// (the flight time along the plan to its first unsafe point, or the straight line to
  /// the nearest new event's reach when that is shorter or the plan is only too exposed). The vehicle flies on along
  /// its plan for B (rounded to the integration step's end that reaches it, never less), then the decision is made from
  /// where it is. Either zero: decide at once (B = 0).
  double decision_time_cap_s = 1.0;
  double decision_time_fraction = 0.1;
  DecisionClock decision_clock = DecisionClock::Simulated;
  /// Replan also when a new threat adds more exposure (integral of p, metres) to the
  /// remaining plan than this fraction of the remaining plan's length, although the plan
  /// stays feasible.
  double exposure_threshold_fraction = 0.05;
  /// Wall-clock budget handed to the local replanner per attempt, seconds. A safety cap,
  /// not a target: DE's counts end every stage first (tens of milliseconds on the paper
  /// scenes), and the cap sits far above them (it was 1 s, which a machine loaded ten
  /// times over its cores met), so the same seed gives the same detour whatever the
  /// machine's load. A tighter budget trades that reproducibility for a hard latency bound.
  double local_time_budget_s = 10.0;
  /// Wall-clock budget of one whole decision (a replan: every local call and the global
  /// fallback; a retry from a hold likewise), seconds; zero (or not finite): none, each
  /// call has its own budget only. No replanner call starts once it is spent, and a call
  /// gets at most what is left: the decision then fails as when every call fails, and the
  /// contingency answers (SPEC §4.1). The contingency itself (the hold, the turn back, the
  /// way back's global plan) is the safe answer and is not cut, so a decision can end
  /// after its budget; and a retry from a hold cut short counts towards max_hold_retries,
  /// so a tight budget turns holds into returns sooner. Like local_time_budget_s it trades
  /// reproducibility for a latency bound.
  double decision_budget_s = 0.0;
  /// Local goals tried (one local replanner call each), each one waypoint farther than the
  /// last, before giving up locally and asking the global fallback (the mission goal is
  /// always the last of them). A count, so that a decision's work is bounded on any
  /// machine (docs/local-replanning.md, "Decisions in time"). At least 1.
  std::size_t max_local_goal_tries = 2;
  /// Local goals a retry from a hold tries from each exit (the mission goal the last of
  /// them): the retry is made while the vehicle loiters in a validated circle, so it may
  /// afford the farther goals that a decision in flight leaves out (4, as every decision
  /// had before the counts; docs/local-replanning.md, "A decision's work bounded by
  /// counts"). At least 1.
  std::size_t hold_local_goal_tries = 4;
  /// 0 = off. Otherwise a farther local goal is tried only while the decision's local
  /// calls so far have used fewer objective evaluations than this (LocalResult::evaluations:
  /// DE's, or the nodes the local sparse A* generated): a call that failed after its whole
  /// evolution leaves the rest to the fallback and the contingency, one that failed at once
  /// (an endpoint no detour can pass) does not. A failed DE call in the city is the dearest
  /// part of a decision (its candidates cross buildings: about 15 us an evaluation against
  /// 4 us), and two of them make the p99; at 6,000 the city's p99 fell from about 190 to
  /// 143 ms of CPU, but 3 of its 166 flights that reached the goal turned back instead
  /// (campaign seed 1), so it is not the default (docs/local-replanning.md, "Decisions in
  /// time").
  std::size_t decision_local_evaluations = 0;
  /// A local goal must lie this far (horizontally) outside the new obstacle's footprint;
  /// zero: l_min.
  double influence_margin_m = 0.0;
  /// A threat's footprint is where its probability is at least this (eq. 10 tails are
  /// long: a height cutoff would reach across the map).
  double threat_influence_probability = 0.1;
  /// When every local attempt fails, re-plan from the local start to the goal with the
  /// global planner (if one is given).
  bool global_fallback = true;
  /// The last resorts off: a decision in flight (PlannerOptions::last_resorts).
  /// Its clock (60 s; it was 10 s) is a safety cap: the counts (the node budget here,
  /// decision_fallback_expansions, hold_search_expansions) are what end its searches.
  PlannerOptions global_fallback_options{60.0, 2'000'000, {}, false};
  /// Expansions of the global fallback's search within a replan decision (its node budget
  /// there, over its retries; the way back keeps global_fallback_options'). What bounds it:
  /// the 60 s clock stays a safety cap far above. Measured on campaign seed 1, the
  /// fallbacks that found a way needed 7,000-18,500 expansions on the mountain (50-380 ms),
  /// beyond a decision's means; what a decision can afford finds the short ones, and the
  /// hold answers the rest, its retries searching with hold_search_expansions (1,000 and
  /// 500 ended every flight of campaign seed 1 the same; 500 takes 6 ms off a failed
  /// decision). At least 1 (turn the fallback off with global_fallback).
  std::size_t decision_fallback_expansions = 500;
  /// Expansions the lattice planners share over every exit of one retry from a hold
  /// (global_fallback_options' clock shares its 60 s the same way, and stays a safety cap:
  /// with the clock alone a loaded machine's retries ended otherwise). The searches of
  /// the paper scenes' holds that found a way used at most 50,000 (campaign seed 1).
  /// At least 1.
  std::size_t hold_search_expansions = 200'000;
  /// SPEC §4.1: when no feasible continuation is found, hold in a validated loiter (or,
  /// where no hold fits, turn back to the start), and keep retrying from the hold.
  bool contingency = true;
  /// Seconds between retries while holding; zero: one lap of the hold.
  double hold_retry_interval_s = 0.0;
  /// Retries from a hold (one a lap) before turning back to the start; the vehicle also
  /// turns back at once when the global planner finds no route from the hold within the
  /// range left (holding longer only burns the range a way back needs). Where no way back
  /// is safe either, it keeps holding.
  std::size_t max_hold_retries = 3;
  /// Retries from a hold ask the local replanner for a window this many times wider.
  double hold_window_scale = 2.0;
  /// And for this many times its counts of work (LocalProblem::work_scale): a retry is made
  /// while the vehicle loiters safely and is reported apart (hold_retry_decision_max_s), so
  /// it may search as a decision in flight cannot afford to. At least 1.
  double hold_work_scale = 10.0;
  /// Polled every step and handed to every replanning call (local and fallback): a
  /// request ends the flight early, as the simulated-time limit would (MissionStatus
  /// TimeLimit, a reason that says it was stopped).
  StopToken stop{};
};

/// GoalReached: at the goal. Holding: ended in a validated hold because neither a
/// continuation nor a way back was found: it can hold only until its range is spent, so
/// not a safe end. ReturnedToStart: turned back to the start (a safe answer).
enum class MissionStatus { GoalReached, MissedGoal, TimeLimit, Crashed, Holding, ReturnedToStart };
std::string_view to_string(MissionStatus status) noexcept;

/// A pop-up event as the vehicle learnt of it.
struct DetectionRecord {
  std::string name;
  std::string kind;       ///< "threat" or "no-fly zone"
  std::string detection;  ///< "sensor" or "broadcast"
  double time_s = 0.0;
  Vec3 position = Vec3::Zero();
  double distance_m = 0.0;  ///< horizontal distance to the nearest part of the event's reach
  /// What the check of the remaining plan decided: none (unaffected), replanned,
  /// replan-failed, or the contingency taken (hold, return, least-harm, ...).
  ReplanAction action = ReplanAction::None;
  /// Added exposure of the remaining plan caused by this detection batch, metres.
  double added_exposure_m = 0.0;
  std::size_t violations = 0;  ///< safety violations found on the remaining plan
  /// The event left no reaction distance: the rest of the plan became unsafe, no repair,
  /// hold or way back was found, and no escape manoeuvre (straight on for 0 to 2 laps'
  /// time, then a full-rate level turn either way for a lap) kept the vehicle clear of
  /// the bare limits: it appeared around the vehicle, too close ahead to turn away, or
  /// where the airspace left no room to turn (a street narrower than the turn circle
  /// plus twice the lateral margin).
  bool no_reaction_distance = false;
};

/// A safe answer taken when no feasible continuation was found (SPEC §4.1), or a retry
/// from it.
struct ContingencyRecord {
  double time_s = 0.0;
  Vec3 position = Vec3::Zero();
  /// hold (entered a validated loiter), emergency-hold, hold-retry (looked for a
  /// continuation from it), hold-exit (left it on an accepted continuation), return
  /// (turned back to the start), least-harm, none (no hold or return could be validated).
  ReplanAction action = ReplanAction::None;
  std::string reason;
  /// The loiter: centre, radius and altitude (for "hold").
  Vec3 centre = Vec3::Zero();
  double radius_m = 0.0;
  /// Wall time of the retry from a hold ("hold-retry", "hold-exit", "return" after a
  /// retry), seconds; 0 for the others, which are part of a replan's decision_s.
  double decision_s = 0.0;
};

/// One call of a replanner (local, or the global fallback) for one replanning event.
struct ReplanAttempt {
  std::string planner;  ///< the replanner's name
  bool global = false;
  std::size_t goal_index = 0;  ///< index of the local goal in the plan of that moment
  Vec3 local_goal = Vec3::Zero();
  double max_length_m = 0.0;
  std::string status;
  std::string stop_reason;
  double latency_s = 0.0;  ///< wall time of the call
  std::size_t iterations = 0;
  std::size_t evaluations = 0;
  CostBreakdown detour_cost;
  std::size_t detour_points = 0;
  bool accepted = false;
  std::string reason;  ///< why accepted or rejected
};

/// One replanning event (SPEC §8): what caused it, where, and each attempt.
struct ReplanRecord {
  std::size_t index = 0;
  double time_s = 0.0;
  Vec3 position = Vec3::Zero();
  std::vector<std::string> causes;  ///< names of the events detected in this batch
  std::vector<std::string> cause_kinds;
  std::string trigger;  ///< the violations or the exposure that made the plan unacceptable
  Vec3 local_start = Vec3::Zero();
  Vec3 approach_from = Vec3::Zero();
  double lead_distance_m = 0.0;  ///< plan length from the vehicle to the local start
  std::vector<ReplanAttempt> attempts;
  bool accepted = false;
  std::string reason;
  /// The accepted attempt's figures (zeros when none was accepted).
  double latency_s = 0.0;  ///< sum over the attempts: time to the decision
  /// Wall time of the whole decision: choosing the detour start, every attempt, the
  /// checks of the spliced plan, and the contingency taken when every attempt failed.
  double decision_s = 0.0;
  /// The same decision's CPU time on the thread that made it (0 where the system keeps
  /// none): on a loaded machine the wall time also counts the waits for a core.
  double decision_cpu_s = 0.0;
  std::size_t iterations = 0;
  CostBreakdown detour_cost;
  CostBreakdown replaced_cost;  ///< the part of the old plan it replaced, on the new map
  /// The decision took longer than its budget (decision_s > budget_s): on the measured
  /// clock only by the contingency's own time, on the simulated one the flight waited
  /// budget_s only.
  bool late = false;
  /// When the decision was asked for (the detection, or the retry of a plan left unsafe);
  /// time_s is when it was made, after the vehicle flew its budget on its plan.
  double asked_s = 0.0;
  /// The time to contact it was given (SimulationOptions::decision_time_fraction), and
  /// its budget B, seconds.
  double contact_s = 0.0;
  double budget_s = 0.0;
};

struct SimulationResult {
  MissionStatus status = MissionStatus::TimeLimit;
  std::string reason;
  /// Flown states in time: x, y, z and the columns t, yaw, pitch, yaw_rate, pitch_rate
  /// (radians, radians per second) and target (the waypoint index being flown to).
  Trajectory flown;
  std::vector<Vec3> reference;
  /// The reference with every accepted detour spliced in.
  std::vector<Vec3> final_waypoints;
  std::vector<DetectionRecord> detections;
  std::vector<ReplanRecord> replans;
  std::vector<ContingencyRecord> contingencies;
  /// The final waypoints' verdict: their flyable path certified against the final map
  /// (everything known at the end), l_max of the mission.
  ValidationReport final_waypoints_verdict;
  /// The flown track judged with the bare limits (no tracking allowance) against the map
  /// as it was at each moment: every pop-up event counts from its appearance time,
  /// whether the vehicle had detected it or not. Eq. 3 is left out: samples are not
  /// waypoints.
  ValidationReport flown_verdict;
  CostBreakdown final_waypoints_cost;
  CostBreakdown flown_cost;
  double flight_time_s = 0.0;
  double flown_length_m = 0.0;
  /// Largest horizontal distance between the vehicle and the certified path it was
  /// following (SPEC §4.1: stays within VehicleLimits::tracking_tolerance_m).
  double max_cross_track_m = 0.0;
  /// Largest altitude difference (vehicle minus path at the projection), both signs.
  double max_above_plan_m = 0.0;
  double max_below_plan_m = 0.0;
  double max_range_m = 0.0;
  /// Ended holding with no destination left: the goal and the start are each closed by the
  /// events (the validator refuses the point on the final map) or out of reach (the
  /// complete grid search, grid A*, finds no route to it within the range left).
  bool destinations_closed = false;
  std::shared_ptr<const EquivalentDigitalMap> final_map;

  /// The goal was reached and the flown track passes the validator.
  bool success() const noexcept { return status == MissionStatus::GoalReached && flown_verdict.feasible(); }
  /// A safe outcome (SPEC §4.1): the flown track passes the validator and the vehicle
  /// reached the goal or came back to the start. A flight that ends holding with no way
  /// out is not safe: a hold lasts only as long as the range left (issue 28).
  bool safe() const noexcept {
    return flown_verdict.feasible() &&
           (status == MissionStatus::GoalReached || status == MissionStatus::ReturnedToStart);
  }
  /// The longest whole decision: a replan's decision_s, or a retry from a hold's.
  double slowest_decision_s() const noexcept { return std::max(slowest_replan_decision_s(), slowest_hold_retry_s()); }
  /// The longest replan decision (ReplanRecord::decision_s): made while the vehicle flies
  /// on towards the event.
  double slowest_replan_decision_s() const noexcept {
    double s = 0.0;
    for (const ReplanRecord& r : replans) s = std::max(s, r.decision_s);
    return s;
  }
  /// The most CPU time of a replan decision (ReplanRecord::decision_cpu_s).
  double slowest_replan_decision_cpu_s() const noexcept {
    double s = 0.0;
    for (const ReplanRecord& r : replans) s = std::max(s, r.decision_cpu_s);
    return s;
  }
  /// The longest retry from a hold (ContingencyRecord::decision_s): made while the
  /// vehicle loiters in a validated circle.
  double slowest_hold_retry_s() const noexcept {
    double s = 0.0;
    for (const ContingencyRecord& c : contingencies) s = std::max(s, c.decision_s);
    return s;
  }
  /// Some event appeared around the vehicle (DetectionRecord::no_reaction_distance), or
  /// the events closed both the goal and the start (destinations_closed).
  bool had_unavoidable_event() const noexcept {
    if (destinations_closed) return true;
    for (const DetectionRecord& d : detections) {
      if (d.no_reaction_distance) return true;
    }
    return false;
  }
};

/// Flies a reference trajectory in simulated time (SPEC §8): point-mass kinematics of
/// eq. 2 under PathGuidance along the flyable path, pop-up events through an
/// EventMonitor, and the replanning state machine (detect -> fuse into the map -> check
/// the rest of the plan -> local replan -> validate -> splice; when nothing is accepted,
/// hold or turn back and retry). The initial map must be inflated for plans
/// (VehicleLimits::certified_lateral_margin_m); it is copied, and the result holds the
/// final one.
class FlightSimulator {
 public:
  FlightSimulator(const EquivalentDigitalMap& initial_map, VehicleLimits vehicle, CostWeights weights,
                  SimulationOptions options = {});

  /// reference: the global plan (start .. goal). local: the replanner (nullptr: never
  /// replan, fly through). fallback: the global planner used when every local attempt
  /// fails (nullptr: none). seed: every random choice of the replanners derives from it.
  SimulationResult run(std::span<const Vec3> reference, std::span<const PopUpEvent> events, LocalReplanner* local,
                       GlobalPlanner* fallback, std::uint64_t seed) const;

  const SimulationOptions& options() const noexcept { return options_; }

 private:
  const EquivalentDigitalMap& initial_map_;
  VehicleLimits vehicle_;
  CostWeights weights_;
  SimulationOptions options_;
};

/// Seed of the replanner for replanning event `event_index`, attempt `attempt`.
std::uint64_t replan_seed(std::uint64_t mission_seed, std::size_t event_index, std::size_t attempt) noexcept;

}  // namespace uavplan
