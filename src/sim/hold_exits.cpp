// The ways out of a hold (docs/simulation.md "Contingency", items 2-3): retries from its
// exits, the way back along the way the vehicle came, global plans from every exit.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "replanning.hpp"
#include "uavplan/core/deadline.hpp"
#include "uavplan/planners/planner_factory.hpp"

namespace uavplan::sim_detail {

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
  rec.action = ReplanAction::HoldRetry;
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
                                    options_.hold_window_scale, budget, attempt, options_.hold_work_scale);
      if (local.status != LocalStatus::Success) {
        why = attempt.reason;
        continue;
      }
      std::vector<Vec3> plan{x};
      plan.insert(plan.end(), local.detour.begin(), local.detour.end());
      plan.insert(plan.end(), old.begin() + std::ptrdiff_t(g) + 1, old.end());
      const std::string reason =
          accept(local.detour, x, l, old[g], depart_point(old, g, m_.validator), max_length, plan, x, 0);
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
    accepted = global_from_hold(exits, old.back(), depart_point(old, old.size() - 1, m_.validator), !m_.returning, used,
                                global_why, status);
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
      rec.action = ReplanAction::Return;
      rec.reason = "no continuation from the hold (" + why + "); turning back to the start from it, " + how;
      leave_hold(back_at, std::move(accepted), back_flown);
      m_.returning = true;
      rec.decision_s = seconds_since(t0);
      result.contingencies.push_back(rec);
      return true;
    }
  }
  if (accepted.empty()) {
    rec.reason =
        (now ? "the hold became unsafe and " : "") + std::string("no continuation from the hold yet (") + why + ")";
    rec.decision_s = seconds_since(t0);
    result.contingencies.push_back(rec);
    if (no_route) m_.retries = std::max<std::size_t>(options_.max_hold_retries, 1);  // nothing will change
    return false;
  }
  leave_hold(exit_at, std::move(accepted), flown_m);
  rec.action = ReplanAction::HoldExit;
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
      if (!m_.validator.validate(back, range).feasible()) break;  // farther joins turn more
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
  // have it whole: 8 exits x 2 planners x 60 s); grid A* has one of its own, for its proof.
  const Clock::time_point lattice_deadline =
      deadline_after(Clock::now(), options_.global_fallback_options.time_budget_s);
  // What bounds them is this count of expansions, shared the same way; the deadline is a
  // safety cap (with the clock alone, a loaded machine's retries found other ways out).
  std::size_t lattice_expansions_left = options_.hold_search_expansions;
  for (GlobalPlanner* planner : {fallback_, finer_planner_.get(), complete_planner_.get()}) {
    if (planner == nullptr) continue;
    const bool lattice = planner != complete_planner_.get();
    for (std::size_t e = 0; e < exits.size() && !(budgeted && decision_spent()); ++e) {
      if (!lattice && e > 0) break;  // the grid ignores the exit's heading
      const HoldExit& ex = exits[e];
      PlanningProblem problem{*m_.map,
                              vehicle_,
                              m_.validator,
                              m_.cost,
                              ex.l,
                              target,
                              std::max(1.0, m_.max_range_m - ex.flown_m - (ex.l - ex.x).norm()),
                              ex.x,
                              depart};
      PlannerOptions budget = options_.global_fallback_options;
      if (lattice) {
        budget.time_budget_s = std::min(budget.time_budget_s, seconds_until(lattice_deadline));
        if (!(budget.time_budget_s > 0.0) || lattice_expansions_left == 0) break;
        budget.node_budget = std::min(budget.node_budget, lattice_expansions_left);
      }
      if (budgeted) budget.time_budget_s = budget_for(budget.time_budget_s);
      PlanResult plan = planner->plan(problem, budget);
      if (lattice) lattice_expansions_left -= std::min(lattice_expansions_left, plan.stats.nodes_expanded);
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
      if (!plan.verdict.feasible() ||
          !check_remaining(m_.validator, m_.cost, m_.validator.path_of(route), 0.0).safe()) {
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
  for (std::size_t guard = 0; guard < m_.route.pieces.size() + 4; ++guard) {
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
