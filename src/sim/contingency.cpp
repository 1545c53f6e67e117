// The safe answers when no detour exists (SPEC §4.1, docs/simulation.md "Contingency"):
// holds, retries from them, the way back to the start.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "replanning.hpp"
#include "uavplan/core/deadline.hpp"
#include "uavplan/planners/planner_factory.hpp"

namespace uavplan::sim_detail {

std::string Replanning::contingency(const VehicleState& state, const RemainingCheck& check,
                        const std::vector<MapBounds>& footprints, const std::vector<std::size_t>& found,
                        std::span<const PopUpEvent> events, std::size_t event_index,
                        SimulationResult& result) {
  ContingencyRecord rec;
  rec.time_s = state.time_s;
  rec.position = state.position;
  const auto taken = [&](std::string action) {
    result.contingencies.push_back(rec);
    return action;
  };
  least_harm_m_.reset();
  const PlanPosition where = where_on_plan(state);
  std::string why;
  const std::optional<DetourStart> entry = detour_start(where, check, why);
  // Where the vehicle is, for a hold entered at once.
  const DetourStart now = here(state);
  // On the way back a hold resumes the way back; a new event there gets every answer a
  // plan gets, but turning back again.
  if (entry && enter_hold(*entry, HoldMode::AtDetourStart, check, footprints, found, events, event_index, state, rec)) {
    return taken("hold");
  }
  // The unsafe part is too close to reach a hold entry ahead: turn onto a loiter at once.
  if (enter_hold(now, HoldMode::Immediate, check, footprints, found, events, event_index, state, rec)) {
    return taken("hold");
  }
  if (entry && !m_.returning && turn_back(*entry, state, rec)) return taken("return");
  // The last resort before flying on: a loiter the guidance can still fly safely,
  // judged without most of the tracking tolerance.
  if (enter_hold(now, HoldMode::Emergency, check, footprints, found, events, event_index, state, rec)) {
    return taken("emergency-hold");
  }
  if (!entry && rec.reason.empty()) rec.reason = "no room to enter a hold or turn back: " + why;
  // A least-harm hold is retried from as any hold is: from where it interrupted the plan.
  remember_resume(entry ? *entry : now, check, footprints, found, events, event_index);
  return taken(least_harm(state, rec));
}

DetourStart Replanning::here(const VehicleState& state) const {
  const PlanPosition where = where_on_plan(state);
  DetourStart h;
  h.segment_end = where.target;
  h.point = where.point;
  h.s_m = where.s_m;
  h.approach_from = m_.plan[where.target - 1];
  return h;
}

std::string Replanning::leave_unsafe_hold(const VehicleState& state, SimulationResult& result) {
  least_harm_m_.reset();
  ContingencyRecord rec;
  rec.time_s = state.time_s;
  rec.position = state.position;
  const auto taken = [&](std::string action) {
    result.contingencies.push_back(rec);
    return action;
  };
  const DetourStart now = here(state);
  const RemainingCheck none;
  if (enter_hold(now, HoldMode::Immediate, none, {}, {}, {}, m_.resume_event, state, rec, true)) return taken("hold");
  if (enter_hold(now, HoldMode::Emergency, none, {}, {}, {}, m_.resume_event, state, rec, true)) {
    return taken("emergency-hold");
  }
  return taken(least_harm(state, rec));
}

Harm Replanning::fly_on_harm(const VehicleState& state, double horizon_m) const {
  std::vector<PathPiece> ahead;
  PathProgress at = m_.progress;
  double left = horizon_m;
  for (std::size_t guard = 0; left > 0.0 && !m_.route.pieces.empty() && guard < 4 * m_.route.pieces.size() + 8;
       ++guard) {
    const PathPiece& p = m_.route.pieces[at.piece];
    const double rest = (1.0 - at.u) * p.horizontal_length_m;
    const double take = std::min(rest, left);
    if (take > 0.0) ahead.push_back(p.sub_piece(at.u, at.u + take / std::max(p.horizontal_length_m, 1e-9)));
    left -= take;
    if (at.piece + 1 < m_.route.pieces.size()) {
      at = {at.piece + 1, 0.0};
    } else if (m_.hold) {
      at = {m_.hold_first, 0.0};  // round the hold again
    } else {
      break;  // the plan ends: the rest is not flown along it
    }
  }
  // Its settled part: the last of what is flown on (the plan goes on; a hold circles).
  return flown_harm(*m_.map, vehicle_, escape_flight(), state, ahead, ahead.empty() ? 0 : ahead.size() - 1);
}

std::string Replanning::least_harm(const VehicleState& state, ContingencyRecord& rec) {
  const double certified = m_.validator.radii().horizontal_m;
  std::vector<double> radii;
  if (vehicle_.max_yaw_rate_radps > 0.0) radii.push_back(vehicle_.speed_mps / vehicle_.max_yaw_rate_radps);
  if (certified > 0.0) radii.push_back(certified);
  const std::size_t leg = m_.plan.size() >= 2 ? m_.plan.size() - 2 : 0;
  const EscapeChoice best = least_harmful_escape(*m_.map, vehicle_, escape_flight(), state, radii, leg);
  double horizon = 0.0;
  for (const PathPiece& p : pieces_to_judge(best.manoeuvre, leg)) horizon += p.horizontal_length_m;
  const Harm on = fly_on_harm(state, best.found ? horizon : 2.0 * std::numbers::pi * 500.0);
  const auto amount = [](double e) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", std::max(0.0, e));
    return std::string(text);
  };
  if (!best.found || !(best.harm < on)) {
    least_harm_m_ = on.worst_m;
    rec.action = "none";
    rec.reason += std::string(rec.reason.empty() ? "" : "; ") + "nothing certified: flying on leaves the least (" +
                  amount(on.worst_m) + " m past a limit" +
                  (best.found ? "; the best escape " + amount(best.harm.worst_m) + " m)" : ")");
    return "replan-failed";
  }
  least_harm_m_ = best.harm.worst_m;
  std::vector<Vec3> truncated(m_.plan.begin(), m_.plan.begin() + std::ptrdiff_t(here(state).segment_end));
  truncated.push_back(state.position);
  const auto circle = best.manoeuvre.hold.pieces(truncated.size() - 2);
  std::vector<PathPiece> lead = best.manoeuvre.lead;
  for (PathPiece& p : lead) p.leg = truncated.size() - 2;
  double lead_m = 0.0;
  for (const PathPiece& p : lead) lead_m += p.horizontal_length_m;
  adopt_hold(best.manoeuvre.hold, truncated, FlyablePath{}, lead, circle, lead_m / vehicle_.speed_mps, state);
  rec.action = "least-harm";
  rec.centre = Vec3(best.manoeuvre.hold.centre.x(), best.manoeuvre.hold.centre.y(), best.manoeuvre.hold.altitude_m);
  rec.radius_m = best.manoeuvre.hold.radius_m;
  rec.reason = "nothing certified: " + best.manoeuvre.describe() +
               (!best.harm.clear() ? " leaves the least, " + amount(best.harm.worst_m) + " m past a limit for " +
                                         std::to_string(std::lround(best.harm.past_m)) + " m (flying on: " +
                                         amount(on.worst_m) + " m for " + std::to_string(std::lround(on.past_m)) + " m)"
                                   : " keeps clear of the bare limits (flying on: " + amount(on.worst_m) + " m past one)");
  return "least-harm";
}

const TrajectoryValidator& Replanning::emergency_validator() {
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

bool Replanning::enter_hold(const DetourStart& entry, HoldMode mode, const RemainingCheck& check,
                const std::vector<MapBounds>& footprints, const std::vector<std::size_t>& found,
                std::span<const PopUpEvent> events, std::size_t event_index, const VehicleState& state,
                ContingencyRecord& rec, bool keep_resume) {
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
  // An emergency loiter may use the full yaw rate: entered from the vehicle's own state
  // (its position and heading, or straight on from them) a constant full-rate turn is
  // flown exactly, so it needs no room for corrections.
  std::vector<double> radii{radius};
  if (mode == HoldMode::Emergency && vehicle_.max_yaw_rate_radps > 0.0) {
    radii.push_back(vehicle_.speed_mps / vehicle_.max_yaw_rate_radps);
  }
  // From where the vehicle is, the hold may climb or descend on its turn (a hold above
  // the blocks); level ones are tried first.
  const std::vector<double> altitudes =
      here ? escape_altitudes(*m_.map, vehicle_, truncated.back()) : std::vector<double>{truncated.back().z()};
  const std::size_t leg = truncated.size() - 2;
  for (const double r : radii) {
    int first_bad_straight = 1 << 30;  // a longer straight only goes further in
    const int quarters = mode == HoldMode::AtDetourStart ? 0 : 8;
    for (const EscapeManoeuvre& m : escape_set(truncated.back(), heading, vehicle_, r, altitudes, leg, quarters)) {
      const int q = int(std::lround(m.straight_m / (0.25 * std::numbers::pi * r)));  // eighths of a lap
      if (q >= first_bad_straight) continue;
      if (q > 0 && !judge.piece_ok(m.lead.front())) {
        first_bad_straight = q;
        continue;
      }
      const bool lead_ok = std::all_of(m.lead.begin() + (q > 0 ? 1 : 0), m.lead.end(),
                                       [&](const PathPiece& p) { return judge.piece_ok(p); });
      const auto circle = m.hold.pieces(leg);
      if (!lead_ok || !judge.piece_ok(circle[0]) || !judge.piece_ok(circle[1])) continue;
      // A climb or descent from level flight begins and ends with pitch transients the
      // path does not hold: it is taken only if it keeps clear as flown.
      if (std::abs(m.climb_m) >= 0.5 &&
          !flown_harm(*m_.map, vehicle_, escape_flight(), state, pieces_to_judge(m, leg), m.lead.size(),
                      {0.0, 0.0, 0.0, true})
               .clear()) {
        continue;
      }
      if (!keep_resume) remember_resume(entry, check, footprints, found, events, event_index);
      double lead_m = 0.0;
      for (const PathPiece& p : m.lead) lead_m += p.horizontal_length_m;
      const double to_entry_s = here ? lead_m / vehicle_.speed_mps
                                     : (entry.s_m - where_on_plan(state).s_m) / vehicle_.speed_mps;
      adopt_hold(m.hold, truncated, approach, m.lead, circle, to_entry_s, state);
      rec.action = mode == HoldMode::Emergency ? "emergency-hold" : "hold";
      rec.centre = Vec3(m.hold.centre.x(), m.hold.centre.y(), m.hold.altitude_m);
      rec.radius_m = r;
      rec.reason = hold_reason(mode, m, truncated.back(), judge.band_allowance_m());
      return true;
    }
  }
  rec.reason = "no loiter circle at the hold entry clears the map";
  return false;
}

void Replanning::adopt_hold(const HoldPattern& hold, const std::vector<Vec3>& truncated, const FlyablePath& approach,
                const std::vector<PathPiece>& lead, const std::array<PathPiece, 2>& circle, double to_entry_s,
                const VehicleState& state) {
  const bool here = approach.pieces.empty();
  m_.plan = truncated;
  // From where the vehicle is, the hold is all of the route; else the way to it, after
  // the rest of a lead the vehicle may still be on.
  if (here) m_.lead_pieces = 0;
  m_.route = here ? approach : m_.keep_lead(approach);
  m_.route.waypoints = truncated;
  if (m_.route.piece_start_m.empty()) m_.route.piece_start_m.push_back(0.0);
  for (const PathPiece& piece : lead) append_piece(piece);
  m_.hold_first = m_.route.pieces.size();
  for (int lap = 0; lap < 2; ++lap) {  // twice: see the lap wrap in FlightSimulator::run
    for (const PathPiece& piece : circle) append_piece(piece);
  }
  if (here) m_.progress = {0, 0.0};
  m_.hold = hold;
  m_.retries = 0;
  const double lap_s = 2.0 * std::numbers::pi * hold.radius_m / vehicle_.speed_mps;
  const double interval = options_.hold_retry_interval_s > 0.0 ? options_.hold_retry_interval_s : lap_s;
  m_.next_retry_s = state.time_s + to_entry_s + interval;
}

std::string Replanning::hold_reason(HoldMode mode, const EscapeManoeuvre& m, const Vec3& start, double allowance_m) {
  const bool left = m.hold.left;
  const double straight_m = m.straight_m;
  const Vec3 entry = straight_m > 0.0 ? m.lead.front().at(1.0) : start;
  const std::string at = "(" + std::to_string(std::lround(entry.x())) + ", " + std::to_string(std::lround(entry.y())) + ")";
  std::string text = std::string("no feasible continuation; loiter ") + (left ? "left" : "right") +
                     " on the turn radius entered ";
  if (mode == HoldMode::AtDetourStart) {
    text += "at " + at;
  } else if (straight_m > 0.0) {
    text += "after " + std::to_string(std::lround(straight_m)) + " m straight on, at " + at;
  } else {
    text += "at once where the vehicle is " + at;
  }
  if (std::abs(m.climb_m) >= 0.5) {
    text += std::string(m.climb_m > 0.0 ? ", climbing " : ", descending ") +
            std::to_string(std::lround(std::abs(m.climb_m))) + " m on the turn to " +
            std::to_string(std::lround(m.hold.altitude_m)) + " m";
  }
  return text + (mode == HoldMode::Emergency
                     ? ": no certified hold fits, so it is validated with the bare limits plus a " +
                           std::to_string(std::lround(allowance_m)) + " m tracking allowance"
                     : ", validated against the map");
}

void Replanning::append_piece(const PathPiece& piece) {
  m_.route.pieces.push_back(piece);
  m_.route.piece_start_m.push_back(m_.route.piece_start_m.back() + piece.length_m());
}

void Replanning::remember_resume(const DetourStart& entry, const RemainingCheck& check, const std::vector<MapBounds>& footprints,
                     const std::vector<std::size_t>& found, std::span<const PopUpEvent> events,
                     std::size_t event_index) {
  m_.resume_plan = splice_detour(m_.plan, entry, std::vector<Vec3>{entry.point, entry.point},
                                 entry.segment_end + (entry.at_waypoint ? 1 : 0));
  m_.resume_entry = entry.segment_end;
  m_.resume_goals = local_goals(entry, check, footprints, found, events);
  for (std::size_t& g : m_.resume_goals) g += entry.at_waypoint ? 0 : 1;
  std::erase_if(m_.resume_goals, [&](std::size_t g) { return g >= m_.resume_plan.size(); });
  if (m_.resume_goals.empty() || m_.resume_goals.back() != m_.resume_plan.size() - 1) {
    m_.resume_goals.push_back(m_.resume_plan.size() - 1);
  }
  m_.resume_event = event_index;
}

bool Replanning::turn_back(const DetourStart& entry, const VehicleState& state, ContingencyRecord& rec) {
  if (fallback_ == nullptr) {
    rec.reason += "; no global planner to turn back with";
    return false;
  }
  PlanningProblem problem{*m_.map, vehicle_, m_.validator, m_.cost, entry.point, m_.home,
                          std::max(1.0, range_left_m(entry.s_m, where_on_plan(state))), entry.approach_from,
                          std::nullopt};
  PlanResult plan = fallback_->plan(problem, options_.global_fallback_options);
  if (!plan.found()) {
    rec.reason += "; no way back to the start: " + plan.reason;
    return false;
  }
  std::vector<Vec3> spliced(m_.plan.begin(), m_.plan.begin() + std::ptrdiff_t(entry.segment_end));
  spliced.insert(spliced.end(), plan.trajectory.points.begin(), plan.trajectory.points.end());
  const FlyablePath path = m_.validator.path_of(spliced);
  const std::size_t leg = m_.current_leg();
  if (const std::string join = unflyable_leg_from(path, leg); !join.empty()) {
    rec.reason += "; the way back: " + join;
    return false;
  }
  const RemainingCheck after =
      check_remaining(m_.validator, m_.cost, path, std::max(0.0, arc_on(path, state.position, leg, options_.time_step_s) - 1.0));
  if (!after.safe() || !plan.verdict.feasible()) {
    rec.reason += "; the way back is not safe: " + describe(after.safe() ? plan.verdict.violations : after.safety);
    return false;
  }
  m_.set_plan(std::move(spliced));
  relocate(state, leg);
  note_plan_budget(state);
  m_.returning = true;
  rec.action = "return";
  rec.reason = "no feasible continuation and no hold fits; turning back to the start (" +
               std::to_string(std::lround(plan.cost.length_m)) + " m)";
  return true;
}

bool Replanning::retry_from_hold(const VehicleState& state, SimulationResult& result, bool now) {
  const auto t0 = Clock::now();
  start_decision();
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
  std::vector<HoldExit> exits;
  const double lead = vehicle_.speed_mps * options_.replan_lead_time_s;
  const double lap_m = 2.0 * std::numbers::pi * hold.radius_m;
  constexpr int exit_points = 8;
  for (int k = 0; k < exit_points; ++k) {
    const double ahead = lead + lap_m * k / exit_points;
    const PathProgress at = advance_on_circle(ahead);
    // When the hold itself became unsafe, only exits reached before its unsafe part count
    // (farther ones are passed in order round the circle: none after the first that is not).
    if (now && !circle_safe_to(at)) break;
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
  for (std::size_t e = 0; e < exits.size() && accepted.empty() && local_ != nullptr && !decision_spent(); ++e) {
    const Vec3& x = exits[e].x;
    const Vec3& l = exits[e].l;
    for (std::size_t g : m_.resume_goals) {
      const double budget = budget_for(options_.local_time_budget_s);
      if (!(budget > 0.0)) break;
      ReplanAttempt attempt;
      const double max_length = m_.max_range_m - exits[e].flown_m - (l - x).norm() - (s.back() - s[g]);
      if (!(max_length > 0.0)) continue;
      LocalResult local = run_local(x, l, old, g, max_length,
                                    replan_seed(seed_, 1000 + m_.resume_event, m_.retries * 256 + attempt_no++),
                                    options_.hold_window_scale, budget, attempt);
      if (local.status != LocalStatus::Success) {
        why = attempt.reason;
        continue;
      }
      std::vector<Vec3> plan{x};
      plan.insert(plan.end(), local.detour.begin(), local.detour.end());
      plan.insert(plan.end(), old.begin() + std::ptrdiff_t(g) + 1, old.end());
      const std::string reason = accept(local.detour, x, l, old[g], depart_point(old, g, m_.validator),
                                        max_length, plan, x, 0);
      if (reason.empty()) {
        accepted = std::move(plan);
        used = e;
        rec.reason = "local " + attempt.planner + " from the hold to waypoint " + std::to_string(g);
        break;
      }
      why = reason;
    }
  }
  if (accepted.empty() && decision_spent()) why = "the decision's budget ran out";
  bool no_route = false;  // the global planners proved there is none within the range
  if (accepted.empty() && !exits.empty() && fallback_ != nullptr && options_.global_fallback &&
      (!decision_spent() || m_.returning)) {
    // To the goal, or home when the plan the hold interrupted was the way back.
    std::string global_why;
    PlanStatus status = PlanStatus::NoPath;
    // On the way back this is the way back: a contingency, not cut by the decision budget.
    accepted = global_from_hold(exits, old.back(), depart_point(old, old.size() - 1, m_.validator), !m_.returning,
                                used, global_why, status);
    if (!accepted.empty()) {
      rec.reason = "global plan from the hold to the " + std::string(m_.returning ? "start" : "goal");
    } else {
      why = "global re-plan from the hold: " + global_why;
      // No route, or a goal the new event made infeasible: events do not go away, so
      // holding longer changes nothing.
      no_route = status == PlanStatus::NoPath || status == PlanStatus::GoalInfeasible;
    }
  }
  // Where the vehicle leaves: the exit of what was accepted, else the first that clears.
  const PathProgress exit_at = !exits.empty() ? exits[used].at : m_.progress;
  const double flown_m = !exits.empty() ? exits[used].flown_m : m_.flown_m;
  if (accepted.empty() && !exits.empty() && !m_.returning &&
      (now || no_route || m_.retries >= std::max<std::size_t>(options_.max_hold_retries, 1))) {
    // Holding longer only burns the range a way back needs: turn back to the start now,
    // along the reference flown backwards if it is still safe (it was flown), else by a
    // global plan.
    std::size_t back_exit = 0;
    accepted = way_back_along_reference(exits, back_exit, why);
    PathProgress back_at = exits[back_exit].at;
    double back_flown = exits[back_exit].flown_m;
    const char* how = "along the way it came";
    if (accepted.empty()) {
      PlanStatus status = PlanStatus::NoPath;
      std::string back_why;
      accepted = global_from_hold(exits, m_.home, std::nullopt, false, back_exit, back_why, status);
      if (accepted.empty()) why += "; no way back to the start: " + back_why;
      back_at = exits[back_exit].at;
      back_flown = exits[back_exit].flown_m;
      how = "by a global plan";
    }
    if (!accepted.empty()) {
      rec.action = "return";
      rec.reason = "no continuation from the hold (" + why + "); turning back to the start from it, " + how;
      leave_hold(back_at, std::move(accepted), back_flown);
      m_.returning = true;
      rec.decision_s = seconds_since(t0);
      result.contingencies.push_back(rec);
      return true;
    }
  }
  if (accepted.empty()) {
    rec.reason = (now ? "the hold became unsafe and " : "") + std::string("no continuation from the hold yet (") +
                 why + ")";
    rec.decision_s = seconds_since(t0);
    result.contingencies.push_back(rec);
    if (no_route) m_.retries = std::max<std::size_t>(options_.max_hold_retries, 1);  // nothing will change
    return false;
  }
  leave_hold(exit_at, std::move(accepted), flown_m);
  rec.action = "hold-exit";
  rec.decision_s = seconds_since(t0);
  result.contingencies.push_back(rec);
  return true;
}

std::vector<Vec3> Replanning::way_back_along_reference(const std::vector<HoldExit>& exits, std::size_t& used,
                                                       std::string& why) const {
  // The plan the hold interrupted, up to its entry, is the way the vehicle came: from the
  // start, unless an earlier hold began it elsewhere.
  const std::vector<Vec3>& old = m_.resume_plan;
  if (old.empty() || (old.front() - m_.home).norm() > 1.0 || m_.resume_entry == 0) return {};
  const std::size_t entry = std::min(m_.resume_entry, old.size() - 1);
  for (std::size_t e = 0; e < exits.size(); ++e) {
    const HoldExit& ex = exits[e];
    // Join the reference at the first waypoint behind the entry far enough from l.
    for (std::size_t j = entry; j-- > 0;) {
      if ((old[j] - ex.l).norm() < vehicle_.min_leg_length_m && j > 0) continue;
      std::vector<Vec3> back{ex.x, ex.l};
      for (std::size_t i = j + 1; i-- > 0;) back.push_back(old[i]);
      const double range = m_.max_range_m - ex.flown_m;
      if (!m_.validator.validate(back, range, true).feasible()) break;  // farther joins turn more
      if (!unflyable_leg_from(m_.validator.path_of(back), 0).empty()) break;
      used = e;
      return back;
    }
  }
  why += "; the reference flown backwards is not certified from any exit";
  return {};
}

std::vector<Vec3> Replanning::global_from_hold(const std::vector<HoldExit>& exits, const Vec3& target,
                                               const std::optional<Vec3>& depart, bool budgeted, std::size_t& used,
                                               std::string& why, PlanStatus& status) {
  if (fallback_ == nullptr) return {};
  // A lattice that finds no way from one exit may from another heading, and a finer one
  // where the fallback's does not: a way back that exists must be found before the
  // vehicle is left to hold until its range is spent.
  if (!finer_planner_ && std::string_view(fallback_->name()) != "refined-sparse-astar") {
    finer_planner_ = make_global_planner("refined-sparse-astar");
  }
  // Last, the complete search of the grid (grid A*, 26-connected): when it too finds no
  // route, there is none on the grid within the range left, and holding is all that is
  // left (Mission::goal_unreachable, home_unreachable). Its paths turn at 45 degrees and
  // are often refused as flown; only its "no path" is used as a proof.
  if (!complete_planner_) complete_planner_ = make_global_planner("grid-astar");
  // The lattice planners share one fallback budget over all the exits (each call used to
  // have it whole: 8 exits x 2 planners x 10 s); grid A* has one of its own, for its proof.
  const Clock::time_point lattice_deadline =
      deadline_after(Clock::now(), options_.global_fallback_options.time_budget_s);
  for (GlobalPlanner* planner : {fallback_, finer_planner_.get(), complete_planner_.get()}) {
    if (planner == nullptr) continue;
    const bool lattice = planner != complete_planner_.get();
    for (std::size_t e = 0; e < exits.size() && !(budgeted && decision_spent()); ++e) {
      if (!lattice && e > 0) break;  // the grid ignores the exit's heading
      const HoldExit& ex = exits[e];
      PlanningProblem problem{*m_.map, vehicle_, m_.validator, m_.cost, ex.l, target,
                              std::max(1.0, m_.max_range_m - ex.flown_m - (ex.l - ex.x).norm()), ex.x, depart};
      PlannerOptions budget = options_.global_fallback_options;
      if (lattice) {
        budget.time_budget_s = std::min(budget.time_budget_s, seconds_until(lattice_deadline));
        if (!(budget.time_budget_s > 0.0)) break;
      }
      if (budgeted) budget.time_budget_s = budget_for(budget.time_budget_s);
      PlanResult plan = planner->plan(problem, budget);
      status = plan.status;
      if (planner == complete_planner_.get() && plan.status == PlanStatus::NoPath) {
        ((target - m_.home).norm() < 1.0 ? m_.home_unreachable : m_.goal_unreachable) = true;
      }
      if (!plan.found()) {
        why = plan.reason;
        // The target itself is closed: no exit or planner changes that.
        if (plan.status == PlanStatus::GoalInfeasible) return {};
        continue;
      }
      std::vector<Vec3> route{ex.x};
      route.insert(route.end(), plan.trajectory.points.begin(), plan.trajectory.points.end());
      if (!plan.verdict.feasible() || !check_remaining(m_.validator, m_.cost, m_.validator.path_of(route), 0.0).safe()) {
        why = "the validator rejects " + std::string(planner->name()) + "'s plan from the hold";
        continue;
      }
      used = e;
      return route;
    }
  }
  return {};
}

bool Replanning::circle_safe_to(const PathProgress& exit_at) const {
  PathProgress at = m_.progress;
  for (int guard = 0; guard < 8; ++guard) {
    const PathPiece& arc = m_.route.pieces[at.piece];
    const bool last = at.piece == exit_at.piece && exit_at.u >= at.u;
    const double to = last ? exit_at.u : 1.0;
    if (to > at.u && !m_.validator.piece_ok(arc.sub_piece(at.u, to))) return false;
    if (last) return true;
    at = {at.piece + 1 < m_.route.pieces.size() ? at.piece + 1 : m_.hold_first, 0.0};
  }
  return false;
}

PathProgress Replanning::advance_on_circle(double distance_m) const {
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

void Replanning::leave_hold(PathProgress exit_at, std::vector<Vec3> plan, double flown_at_exit_m) {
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
  m_.lead_pieces = lead.size();
  m_.hold.reset();
  m_.plan_budget_m = m_.max_range_m - flown_at_exit_m;
}

}  // namespace uavplan::sim_detail
