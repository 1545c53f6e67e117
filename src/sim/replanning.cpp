#include "replanning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "uavplan/core/deadline.hpp"
#include "uavplan/core/thread_cpu_time.hpp"

namespace uavplan::sim_detail {

namespace {
// How much further off a joined plan than off its route the vehicle may be where it is:
// the two paths coincide there up to the fillets' own rounding.
constexpr double late_join_slack_m = 1.0;
}  // namespace

std::string describe(const std::vector<Violation>& violations) {
  std::ostringstream out;
  std::size_t shown = 0;
  for (const Violation& v : violations) {
    if (shown++ == 3) {
      out << ", ...";
      break;
    }
    if (shown > 1) out << ", ";
    out << to_string(v.kind) << " at (" << std::lround(v.where.x()) << ", " << std::lround(v.where.y()) << ", "
        << std::lround(v.where.z()) << ") by " << v.amount;
  }
  return out.str();
}

MapBounds footprint_of(const PopUpEvent& event, double min_probability, double unit_m) {
  if (event.no_fly_zone) return event.no_fly_zone->footprint_bounds();
  const Threat& t = *event.threat;
  const Vec2 half = t.influence_half_axes_m(min_probability, unit_m);
  return {t.x_m - half.x(), t.x_m + half.x(), t.y_m - half.y(), t.y_m + half.y()};
}

void Replanning::handle(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found,
                        const VehicleState& state, const EventMonitor& monitor, SimulationResult& result) {
  // A batch found while a decision is being flown is folded into it: the exposure is
  // still the one before the first batch.
  const bool folded = asked_ && asked_->detection;
  const double exposure_before =
      folded ? asked_->exposure_before : check_remaining(m_.validator, m_.cost, m_.route, check_from_m()).exposure_m;
  std::vector<MapBounds> footprints;
  const std::size_t first_record = result.detections.size();
  double reach_m = std::numeric_limits<double>::infinity();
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
    // The vehicle must not come within the certified margin of the event's reach while the
    // decision is computed, so its contact is that much nearer than the bare reach.
    reach_m = std::min(reach_m, std::max(0.0, rec.distance_m - vehicle_.certified_lateral_margin_m()));
    result.detections.push_back(rec);
  }
  if (folded) {
    pending_.found.insert(pending_.found.end(), found.begin(), found.end());
    pending_.footprints.insert(pending_.footprints.end(), footprints.begin(), footprints.end());
  } else {
    pending_ = {found, footprints, 0};
  }
  ask(events, state, exposure_before, reach_m, first_record, result);
}

std::string Replanning::trigger_of(const RemainingCheck& check, double exposure_before) const {
  if (!check.safe()) return describe(check.safety);
  const double added = check.exposure_m - exposure_before;
  if (added > options_.exposure_threshold_fraction * std::max(m_.route.length_m() - m_.route_s(), 1.0)) {
    return "exposure +" + std::to_string(std::lround(added)) + " m over the threshold";
  }
  return {};
}

double Replanning::decision_budget(const RemainingCheck& check, const VehicleState& state, double reach_m,
                                   double& contact_s) const {
  contact_s = 0.0;
  const double cap = options_.decision_time_cap_s, fraction = options_.decision_time_fraction;
  if (!(cap > 0.0) || !(fraction > 0.0) || !std::isfinite(cap) || !std::isfinite(fraction)) return 0.0;
  // The plan's unsafe part is what the vehicle would fly into, and no flight reaches an
  // event sooner than the straight line to its reach: the lesser of the two. On a lead
  // (the rest of a hold's circle before the plan) the vehicle's place on the plan's legs
  // is not its distance along the route, so only the straight line counts there.
  double contact_m = reach_m;
  const bool on_lead = m_.lead_pieces > 0 && m_.progress.piece < m_.lead_pieces;
  if (check.first_bad_s_m && !on_lead) {
    contact_m = std::min(contact_m, *check.first_bad_s_m - where_on_plan(state).s_m);
  }
  if (!std::isfinite(contact_m)) return 0.0;
  contact_s = std::max(0.0, contact_m) / vehicle_.speed_mps;
  return std::min(cap, fraction * contact_s);
}

void Replanning::ask(std::span<const PopUpEvent> events, const VehicleState& state, double exposure_before,
                     double reach_m, std::optional<std::size_t> first_record, SimulationResult& result) {
  Asked a;
  a.asked_s = state.time_s;
  a.exposure_before = exposure_before;
  a.detection = first_record.has_value();
  a.first_record = first_record.value_or(result.detections.size());
  if (asked_) {
    a.asked_s = asked_->asked_s;
    a.first_record = std::min(a.first_record, asked_->first_record);
    a.detection = a.detection || asked_->detection;
  }
  // In a hold (or on the way into one) the vehicle decides at once, as before: the hold
  // is the safe answer it flies meanwhile, and its circle is not on the plan's legs that
  // a time to contact is measured along.
  if (!m_.hold) {
    const RemainingCheck check = check_remaining(m_.validator, m_.cost, m_.route, check_from_m());
    if (!trigger_of(check, exposure_before).empty()) {
      const double budget = decision_budget(check, state, reach_m, a.contact_s);
      a.due_s = state.time_s + budget;
    }
  }
  a.due_s = std::max(a.due_s, state.time_s);
  // A batch folded into a pending decision can only bring it forward: a nearer event
  // leaves less time, and deciding sooner is never less safe.
  if (asked_) a.due_s = std::max(std::min(a.due_s, asked_->due_s), state.time_s);
  a.budget_s = a.due_s - a.asked_s;
  asked_.reset();
  if (a.due_s <= state.time_s) {
    decide(events, state, a, result);
  } else {
    asked_ = a;
  }
}

void Replanning::decide(std::span<const PopUpEvent> events, const VehicleState& state, const Asked& asked,
                        SimulationResult& result) {
  deciding_ = asked;
  deciding_.due_s = state.time_s;
  const Response r = respond(events, state, asked.exposure_before, result);
  deciding_ = {};
  if (!asked.detection) return;
  const std::size_t first_record = asked.first_record;
  // A repair, hold or way back is itself an escape; only when none was found, and the
  // rest of the plan is unsafe, is the event judged by the escape set: the contingency
  // measured its least harm, or (without one) it is measured here.
  const bool answered = answers_the_event(r.action);
  bool around = false;
  if (!answered && r.violations > 0) {
    if (least_harm_m_) {
      around = *least_harm_m_ > 0.0;
    } else {
      const double full_rate =
          vehicle_.max_yaw_rate_radps > 0.0 ? vehicle_.speed_mps / vehicle_.max_yaw_rate_radps : 0.0;
      const double radii[] = {full_rate};
      around = !least_harmful_escape(*m_.map, vehicle_, escape_flight(), state, radii, 0).harm.clear();
    }
  }
  for (std::size_t k = first_record; k < result.detections.size(); ++k) {
    result.detections[k].action = r.action;
    result.detections[k].added_exposure_m = r.added_exposure_m;
    result.detections[k].violations = r.violations;
    result.detections[k].no_reaction_distance = around;
  }
}

void Replanning::tick(std::span<const PopUpEvent> events, const VehicleState& state, SimulationResult& result) {
  // The flight's step is cut to end at the due time (decision_due_s); the slack is its
  // rounding.
  if (asked_ && state.time_s >= asked_->due_s - 1e-9) {
    const Asked a = *asked_;
    asked_.reset();
    decide(events, state, a, result);
  }
  if (m_.in_hold_circle()) {
    if (state.time_s >= m_.next_retry_s) retry_from_hold(state, result, false);
    return;
  }
  if (asked_ || !pending_.unresolved || state.time_s < pending_.next_s) return;
  if (pending_.retries >= max_unresolved_retries) {
    pending_.unresolved = false;
    return;
  }
  ++pending_.retries;
  pending_.unresolved = false;
  ask(events, state, check_remaining(m_.validator, m_.cost, m_.route, check_from_m()).exposure_m,
      std::numeric_limits<double>::infinity(), std::nullopt, result);
}

Replanning::Response Replanning::respond(std::span<const PopUpEvent> events, const VehicleState& state,
                                         double exposure_before, SimulationResult& result) {
  Response r;
  RemainingCheck check = check_remaining(m_.validator, m_.cost, m_.route, check_from_m());
  // first_bad_s_m and last_bad_s_m are already the plan's polyline lengths (check_remaining
  // locates them on the plan's legs), not the route's: the lead needs no shift.
  r.added_exposure_m = check.exposure_m - exposure_before;
  r.violations = check.safety.size();
  const std::string trigger = trigger_of(check, exposure_before);
  pending_.unresolved = false;
  if (trigger.empty()) return r;
  const std::size_t event_index = result.replans.size();
  const auto t0 = Clock::now();
  const double cpu0 = thread_cpu_seconds();
  start_decision();
  bool ok = false;
  // On the way into a hold as in it: the plan is cut at the hold's entry, and what the
  // hold interrupted is what to resume.
  const bool in_hold = m_.hold.has_value();
  least_harm_m_.reset();
  if (in_hold) {
    // The hold itself is no longer acceptable (or too exposed): leave it if anything is,
    // at once and by the way back too when it became unsafe.
    ok = retry_from_hold(state, result, !check.safe());
  } else {
    ok = repair(events, pending_.found, state, check, trigger, pending_.footprints, result);
  }
  r.action = ok ? ReplanAction::Replanned : ReplanAction::ReplanFailed;
  // Without any replanner the vehicle flies its plan unchanged (a baseline, not a
  // mission): the contingency belongs to replanning.
  const bool replanners = local_ != nullptr || fallback_ != nullptr;
  if (!ok && options_.contingency && replanners) {
    if (!in_hold) {
      r.action = contingency(state, check, pending_.footprints, pending_.found, events, event_index, result);
    } else if (!check.safe()) {
      r.action = leave_unsafe_hold(state, result);
    }
  }
  if (event_index < result.replans.size()) {
    ReplanRecord& rec = result.replans[event_index];
    rec.decision_s = seconds_since(t0);
    rec.decision_cpu_s = thread_cpu_seconds() - cpu0;
    // A decision with a budget is late when it took longer; one made at once (no time to
    // contact, or no budget asked for) as before, when it took longer than the lead.
    rec.late = rec.decision_s > (rec.budget_s > 0.0 ? rec.budget_s : options_.replan_lead_time_s);
  }
  if (r.action == ReplanAction::ReplanFailed && replanners && options_.contingency && !check.safe()) {
    pending_.unresolved = true;
    pending_.next_s = state.time_s + options_.replan_lead_time_s;
  }
  return r;
}

PlanPosition Replanning::where_on_plan(const VehicleState& state) const {
  const std::size_t k = std::min(m_.progress.piece, m_.route.pieces.size() - 1);
  return locate_on_leg(m_.plan, state.position, m_.route.pieces.empty() ? 0 : m_.route.pieces[k].leg);
}

void Replanning::start_decision() {
  decision_deadline_.reset();
  // Zero, negative, NaN or infinite: no budget (deadline_after saturates a huge one).
  double budget = std::numeric_limits<double>::infinity();
  if (options_.decision_budget_s > 0.0 && std::isfinite(options_.decision_budget_s)) {
    budget = options_.decision_budget_s;
  }
  // On the measured clock the time the flight gave the decision is its deadline too.
  if (options_.decision_clock == DecisionClock::Measured && deciding_.budget_s > 0.0) {
    budget = std::min(budget, deciding_.budget_s);
  }
  if (std::isfinite(budget)) decision_deadline_ = deadline_after(Clock::now(), budget);
}

double Replanning::budget_for(double cap) const {
  if (!decision_deadline_) return cap;
  const double left = seconds_until(*decision_deadline_);
  return std::min(cap, std::max(0.0, left));
}

bool Replanning::decision_spent() const { return budget_for(1.0) <= 0.0; }

LocalResult Replanning::run_local(const Vec3& approach, const Vec3& start, const std::vector<Vec3>& plan,
                                  std::size_t goal, double max_length, std::uint64_t seed, double window, double budget,
                                  ReplanAttempt& attempt, double work) {
  attempt.planner = std::string(local_->name());
  attempt.goal_index = goal;
  attempt.local_goal = plan[goal];
  attempt.max_length_m = max_length;
  const Vec3 depart = depart_point(plan, goal, m_.validator);
  LocalProblem problem{*m_.map, vehicle_, m_.validator, m_.cost, approach, start, plan[goal], depart, max_length};
  problem.time_budget_s = budget;
  problem.stop = options_.stop;
  problem.seed = seed;
  problem.window_scale = window;
  problem.work_scale = work;
  const auto t0 = Clock::now();
  LocalResult local = local_->replan(problem);
  attempt.latency_s = seconds_since(t0);
  attempt.status = std::string(to_string(local.status));
  attempt.stop_reason = local.stop_reason;
  attempt.iterations = local.iterations;
  attempt.evaluations = local.evaluations;
  attempt.detour_cost = local.cost;
  attempt.detour_points = local.detour.size();
  if (local.status != LocalStatus::Success) attempt.reason = local.reason.empty() ? attempt.status : local.reason;
  return local;
}

bool Replanning::repair(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found,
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
  const std::vector<std::size_t> goals =
      local_goals(*start, check, footprints, found, events, options_.max_local_goal_tries);

  std::size_t attempt_no = 0;
  std::size_t evaluations = 0;  // of the decision's local calls so far
  if (local_ != nullptr) {
    for (std::size_t g : goals) {
      // A call with no time left would be refused as an invalid problem: none starts.
      const double budget = budget_for(options_.local_time_budget_s);
      if (!(budget > 0.0)) break;
      // A count, not the clock, decides whether a farther goal is worth a call.
      const std::size_t work_cap = options_.decision_local_evaluations;
      if (attempt_no > 0 && work_cap > 0 && evaluations >= work_cap) break;
      ReplanAttempt attempt;
      const double max_length = range_left_m(start->s_m, where) - (s.back() - s[g]);
      LocalResult local = run_local(start->approach_from, start->point, m_.plan, g, max_length,
                                    replan_seed(seed_, rec.index, attempt_no++), 1.0, budget, attempt);
      rec.latency_s += attempt.latency_s;
      evaluations += local.evaluations;
      if (local.status == LocalStatus::Success) {
        std::vector<Vec3> spliced = splice_detour(m_.plan, *start, local.detour, g);
        attempt.reason =
            accept(local.detour, start->approach_from, start->point, m_.plan[g], depart_point(m_.plan, g, m_.validator),
                   max_length, spliced, state.position, m_.current_leg());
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
  if (!rec.accepted && fallback_ != nullptr && options_.global_fallback && !decision_spent()) {
    try_global(*start, state, rec);
  }
  if (!rec.accepted) {
    rec.reason = local_ == nullptr && (fallback_ == nullptr || !options_.global_fallback) ? "no replanner"
                 : decision_spent()
                     ? "the decision's budget ran out before an attempt gave a detour the validator accepts"
                     : "no attempt gave a detour the validator accepts";
  }
  const bool accepted = rec.accepted;
  result.replans.push_back(std::move(rec));
  return accepted;
}

ReplanRecord Replanning::new_record(std::span<const PopUpEvent> events, const std::vector<std::size_t>& found,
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
  rec.asked_s = deciding_.asked_s;
  rec.contact_s = deciding_.contact_s;
  rec.budget_s = deciding_.budget_s;
  return rec;
}

std::optional<DetourStart> Replanning::detour_start(const PlanPosition& where, const RemainingCheck& check,
                                                    std::string& why) const {
  const double step_m = vehicle_.speed_mps * options_.time_step_s;
  // The decision's budget was flown on the old plan: the lead is counted from where the
  // vehicle was when it was asked for, so the detour starts where it would have.
  const double flown_s = std::max(0.0, deciding_.due_s - deciding_.asked_s);
  const double lead_m = std::max(2.0 * step_m, vehicle_.speed_mps * (options_.replan_lead_time_s - flown_s));
  return choose_detour_start(m_.plan, where, lead_m, 2.0 * step_m, vehicle_.min_leg_length_m, check.first_bad_s_m, why);
}

std::vector<std::size_t> Replanning::local_goals(const DetourStart& start, const RemainingCheck& check,
                                                 const std::vector<MapBounds>& footprints,
                                                 const std::vector<std::size_t>& found,
                                                 std::span<const PopUpEvent> events, std::size_t tries) const {
  const double margin = options_.influence_margin_m > 0.0 ? options_.influence_margin_m : vehicle_.min_leg_length_m;
  // Past the unsafe part by a margin, and outside every new no-fly zone; a threat's
  // footprint only counts when it made the plan too exposed rather than unsafe (its
  // reach in clearance is what the unsafe part already measures).
  std::vector<MapBounds> avoid;
  for (std::size_t k = 0; k < found.size() && k < footprints.size(); ++k) {
    if (events[found[k]].no_fly_zone || check.safe()) avoid.push_back(footprints[k]);
  }
  std::optional<double> past;
  if (check.last_bad_s_m) past = *check.last_bad_s_m + margin;
  return candidate_local_goals(m_.plan, start, past, avoid, margin, std::max<std::size_t>(tries, 1));
}

// The detour was judged with its own approach leg; the plan the vehicle will fly joins it
// to the leg the vehicle is on, which may be too short for both turns. A leg from the
// vehicle's on whose fillets or transitions had to be shrunk is a turn it cannot fly.
std::string unflyable_leg_from(const FlyablePath& path, std::size_t leg) {
  for (std::size_t i = leg; i < path.turn_shortfall_m.size(); ++i) {
    const double turn = path.turn_shortfall_m[i];
    const double pitch = i < path.pitch_shortfall_m.size() ? path.pitch_shortfall_m[i] : 0.0;
    if (turn > length_tolerance_m || pitch > length_tolerance_m) {
      return "the joined plan's leg " + std::to_string(i) + " is " +
             std::to_string(std::lround(std::max(turn, pitch))) +
             " m too short for its turns: the vehicle could not fly the join";
    }
  }
  return {};
}

TrackError track_on(const FlyablePath& path, const Vec3& position, std::size_t leg, double time_step_s) {
  if (path.pieces.empty()) return {};
  std::size_t k = 0;
  while (k + 1 < path.pieces.size() && path.pieces[k].leg < leg) ++k;
  const PathGuidance finder(PathGuidanceOptions{}, time_step_s);
  return finder.locate(path, position, {k, 0.0});
}

PathProgress progress_on(const FlyablePath& path, const Vec3& position, std::size_t leg, double time_step_s) {
  return track_on(path, position, leg, time_step_s).at;
}

std::string Replanning::accept(const std::vector<Vec3>& detour, const Vec3& approach, const Vec3& start,
                               const Vec3& goal, const Vec3& depart, double max_length_m,
                               const std::vector<Vec3>& new_plan, const Vec3& position, std::size_t vehicle_leg) const {
  if (detour.size() < 2) return "detour has fewer than two points";
  if ((detour.front() - start).norm() > 1.0 || (detour.back() - goal).norm() > 1.0) {
    return "detour does not join the plan at the local start and goal";
  }
  std::vector<Vec3> joined;
  joined.reserve(detour.size() + 2);
  joined.push_back(approach);
  joined.insert(joined.end(), detour.begin(), detour.end());
  joined.push_back(depart);
  const ValidationReport verdict = m_.validator.validate(joined, ValidationScope::detour());
  if (!verdict.feasible()) return "validator rejects the detour: " + describe(verdict.violations);
  const double len = polyline_length_m(detour);
  if (len > max_length_m + length_tolerance_m) {
    return "detour of " + std::to_string(std::lround(len)) + " m exceeds the range left (" +
           std::to_string(std::lround(max_length_m)) + " m)";
  }
  const FlyablePath path = m_.validator.path_of(new_plan);
  if (const std::string join = unflyable_leg_from(path, vehicle_leg); !join.empty()) return join;
  if (const std::string off = late_join(path, position, vehicle_leg); !off.empty()) return off;
  // The plan is flown after what is left of a hold's circle to its exit: that too.
  if (!m_.lead_clear()) return "the rest of the hold's circle to its exit is no longer safe";
  const double from = std::max(0.0, arc_on(path, position, vehicle_leg, options_.time_step_s) - 1.0);
  const RemainingCheck after = check_remaining(m_.validator, m_.cost, path, from);
  if (!after.safe()) return "the plan after the detour is still unsafe: " + describe(after.safety);
  return {};
}

std::string Replanning::late_join(const FlyablePath& path, const Vec3& position, std::size_t vehicle_leg) const {
  // The joined plan is certified along its own pieces; the vehicle must be on them where
  // it is, as it is on the plan it flies now (a first turn whose fillet began behind the
  // vehicle would leave it off the certified path by more than the tracking tolerance).
  // On a hold's lead the new plan is flown after the rest of the circle (keep_lead): the
  // join is where the lead ends, not here, and the lead's own pieces are kept as they are.
  if (m_.lead_pieces > 0 && m_.progress.piece < m_.lead_pieces) return {};
  const PathGuidance finder(PathGuidanceOptions{}, options_.time_step_s);
  const TrackError now = finder.locate(m_.route, position, m_.progress);
  const TrackError joined = track_on(path, position, vehicle_leg, options_.time_step_s);
  const double off = std::max(std::abs(joined.cross_track_m) - std::abs(now.cross_track_m),
                              std::abs(joined.above_m) - std::abs(now.above_m));
  if (off <= late_join_slack_m) return {};
  return "the vehicle is " + std::to_string(std::lround(off)) +
         " m off the joined plan where it is: its first turn begins behind the vehicle";
}

CostBreakdown Replanning::replaced_cost(const DetourStart& start, std::size_t goal) const {
  std::vector<Vec3> old{start.point};
  for (std::size_t i = start.segment_end + (start.at_waypoint ? 1 : 0); i <= goal; ++i) { old.push_back(m_.plan[i]); }
  return m_.cost.evaluate(m_.validator.path_of(old));
}

void Replanning::adopt(std::vector<Vec3> plan, const VehicleState& state, ReplanRecord& rec,
                       const ReplanAttempt& attempt) {
  const std::size_t leg = m_.current_leg();
  m_.set_plan(std::move(plan));
  relocate(state, leg);
  note_plan_budget(state);
  rec.accepted = true;
  rec.reason = attempt.reason;
  rec.iterations = attempt.iterations;
  rec.detour_cost = attempt.detour_cost;
}

double Replanning::range_left_m(double plan_s_m, const PlanPosition& where) const {
  return m_.max_range_m - m_.flown_m - m_.lead_left_m() - std::max(0.0, plan_s_m - where.s_m);
}

void Replanning::note_plan_budget(const VehicleState& state) {
  m_.plan_budget_m = m_.max_range_m - m_.flown_m - m_.lead_left_m() + where_on_plan(state).s_m;
}

double Replanning::check_from_m() const {
  // A hold is flown round and round: all of its circle is ahead, not only the rest of
  // this lap.
  return m_.in_hold_circle() ? m_.route.piece_start_m[m_.hold_first] : m_.route_s();
}

void Replanning::relocate(const VehicleState& state, std::size_t leg) {
  m_.progress = progress_on(m_.route, state.position, leg, options_.time_step_s);
}

void Replanning::try_global(const DetourStart& start, const VehicleState& state, ReplanRecord& rec) {
  ReplanAttempt attempt;
  attempt.planner = std::string(fallback_->name());
  attempt.global = true;
  attempt.goal_index = m_.plan.size() - 1;
  attempt.local_goal = m_.plan.back();
  attempt.max_length_m = range_left_m(start.s_m, where_on_plan(state));
  // Judged with the same depart point as the local attempts, so the planner knows the
  // turn it will be held to at the goal.
  const Vec3 depart = depart_point(m_.plan, m_.plan.size() - 1, m_.validator);
  PlanningProblem problem{*m_.map,     vehicle_,       m_.validator,         m_.cost,
                          start.point, m_.plan.back(), attempt.max_length_m, start.approach_from,
                          depart};
  PlannerOptions budget = options_.global_fallback_options;
  budget.time_budget_s = budget_for(budget.time_budget_s);
  budget.node_budget = std::min(budget.node_budget, options_.decision_fallback_expansions);
  const auto t0 = Clock::now();
  PlanResult plan = fallback_->plan(problem, budget);
  attempt.latency_s = seconds_since(t0);
  rec.latency_s += attempt.latency_s;
  fill_global_attempt(plan, attempt);
  if (plan.found()) {
    std::vector<Vec3> spliced = splice_detour(m_.plan, start, plan.trajectory.points, m_.plan.size() - 1);
    attempt.reason = accept(plan.trajectory.points, start.approach_from, start.point, m_.plan.back(), depart,
                            attempt.max_length_m, spliced, state.position, m_.current_leg());
    attempt.accepted = attempt.reason.empty();
    if (attempt.accepted) {
      attempt.reason = "global re-plan from the local start accepted by the validator";
      rec.replaced_cost = replaced_cost(start, m_.plan.size() - 1);
      adopt(std::move(spliced), state, rec, attempt);
    }
  }
  rec.attempts.push_back(std::move(attempt));
}

void Replanning::fill_global_attempt(const PlanResult& plan, ReplanAttempt& attempt) {
  attempt.status = std::string(to_string(plan.status));
  attempt.stop_reason = plan.reason;
  attempt.iterations = plan.stats.nodes_expanded;
  attempt.evaluations = plan.stats.nodes_generated;
  attempt.detour_cost = plan.cost;
  attempt.detour_points = plan.trajectory.size();
  if (!plan.found()) attempt.reason = plan.reason.empty() ? attempt.status : plan.reason;
}

}  // namespace uavplan::sim_detail
