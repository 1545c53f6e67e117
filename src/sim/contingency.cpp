// The safe answers when no detour exists (SPEC §4.1, docs/simulation.md "Contingency"):
// the order they are tried in, holds (at the detour start, at once, emergency), the turn
// back. The ways out of a hold are in hold_exits.cpp, the least harm in least_harm.cpp.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "replanning.hpp"

namespace uavplan::sim_detail {

ReplanAction Replanning::contingency(const VehicleState& state, const RemainingCheck& check,
                                     const std::vector<MapBounds>& footprints, const std::vector<std::size_t>& found,
                                     std::span<const PopUpEvent> events, std::size_t event_index,
                                     SimulationResult& result) {
  ContingencyRecord rec;
  rec.time_s = state.time_s;
  rec.position = state.position;
  const auto taken = [&](ReplanAction action) {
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
    return taken(ReplanAction::Hold);
  }
  // The unsafe part is too close to reach a hold entry ahead: turn onto a loiter at once.
  if (enter_hold(now, HoldMode::Immediate, check, footprints, found, events, event_index, state, rec)) {
    return taken(ReplanAction::Hold);
  }
  if (entry && !m_.returning && turn_back(*entry, state, rec)) return taken(ReplanAction::Return);
  // The last resort before flying on: a loiter the guidance can still fly safely,
  // judged without most of the tracking tolerance.
  if (enter_hold(now, HoldMode::Emergency, check, footprints, found, events, event_index, state, rec)) {
    return taken(ReplanAction::EmergencyHold);
  }
  if (!entry && rec.reason.empty()) rec.reason = "no room to enter a hold or turn back: " + why;
  // A least-harm hold is retried from as any hold is: from where it interrupted the plan.
  remember_resume(entry ? *entry : now, check, footprints, found, events, event_index);
  std::optional<double> unsafe_ahead;
  if (check.last_bad_s_m) unsafe_ahead = std::max(0.0, *check.last_bad_s_m - where.s_m);
  return taken(least_harm(state, rec, unsafe_ahead));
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

ReplanAction Replanning::leave_unsafe_hold(const VehicleState& state, SimulationResult& result) {
  least_harm_m_.reset();
  ContingencyRecord rec;
  rec.time_s = state.time_s;
  rec.position = state.position;
  const auto taken = [&](ReplanAction action) {
    result.contingencies.push_back(rec);
    return action;
  };
  const DetourStart now = here(state);
  const RemainingCheck none;
  if (enter_hold(now, HoldMode::Immediate, none, {}, {}, {}, m_.resume_event, state, rec, true))
    return taken(ReplanAction::Hold);
  if (enter_hold(now, HoldMode::Emergency, none, {}, {}, {}, m_.resume_event, state, rec, true)) {
    return taken(ReplanAction::EmergencyHold);
  }
  return taken(least_harm(state, rec));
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
  // (approach runs from plan[0]; the route from the lead's start, if any, which must clear too)
  if (!here &&
      (!m_.lead_clear() ||
       !check_remaining(m_.validator, m_.cost, approach, std::max(0.0, m_.route_s() - m_.lead_m() - 1.0)).safe())) {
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
      if (std::abs(m.climb_m) >= 0.5 && !flown_harm(*m_.map, vehicle_, escape_flight(), state, pieces_to_judge(m, leg),
                                                    m.lead.size(), {0.0, 0.0, 0.0, true})
                                             .clear()) {
        continue;
      }
      if (!keep_resume) remember_resume(entry, check, footprints, found, events, event_index);
      double lead_m = 0.0;
      for (const PathPiece& p : m.lead) lead_m += p.horizontal_length_m;
      const double to_entry_s =
          here ? lead_m / vehicle_.speed_mps : (entry.s_m - where_on_plan(state).s_m) / vehicle_.speed_mps;
      adopt_hold(m.hold, truncated, approach, m.lead, circle, to_entry_s, state);
      rec.action = mode == HoldMode::Emergency ? ReplanAction::EmergencyHold : ReplanAction::Hold;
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
                            const std::vector<PathPiece>& lead, const std::array<PathPiece, 2>& circle,
                            double to_entry_s, const VehicleState& state) {
  const bool here = approach.pieces.empty();
  const std::size_t leg = m_.current_leg();
  const bool on_lead = m_.lead_pieces > 0 && m_.progress.piece < m_.lead_pieces;
  m_.plan = truncated;
  // From where the vehicle is, the hold is all of the route; else the way to it, after
  // the rest of a lead the vehicle may still be on.
  if (here) m_.lead_pieces = 0;
  m_.route = here ? approach : m_.keep_lead(approach);
  m_.route.waypoints = truncated;
  // A new hold needs proofs of its own that nothing is reachable from it.
  m_.goal_unreachable = m_.home_unreachable = false;
  if (m_.route.piece_start_m.empty()) m_.route.piece_start_m.push_back(0.0);
  for (const PathPiece& piece : lead) append_piece(piece);
  m_.hold_first = m_.route.pieces.size();
  for (int lap = 0; lap < 2; ++lap) {  // twice: see the lap wrap in FlightSimulator::run
    for (const PathPiece& piece : circle) append_piece(piece);
  }
  if (here) {
    m_.progress = {0, 0.0};
  } else if (!on_lead) {
    relocate(state, leg);  // the old route's indices counted a lead the approach has not
  }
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
  const std::string at =
      "(" + std::to_string(std::lround(entry.x())) + ", " + std::to_string(std::lround(entry.y())) + ")";
  std::string text =
      std::string("no feasible continuation; loiter ") + (left ? "left" : "right") + " on the turn radius entered ";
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

void Replanning::remember_resume(const DetourStart& entry, const RemainingCheck& check,
                                 const std::vector<MapBounds>& footprints, const std::vector<std::size_t>& found,
                                 std::span<const PopUpEvent> events, std::size_t event_index) {
  m_.resume_plan = splice_detour(m_.plan, entry, std::vector<Vec3>{entry.point, entry.point},
                                 entry.segment_end + (entry.at_waypoint ? 1 : 0));
  m_.resume_entry = entry.segment_end;
  // A retry is made while the vehicle loiters safely: it may try farther goals than the
  // decision in flight could afford.
  m_.resume_goals = local_goals(entry, check, footprints, found, events, options_.hold_local_goal_tries);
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
  PlanningProblem problem{*m_.map,
                          vehicle_,
                          m_.validator,
                          m_.cost,
                          entry.point,
                          m_.home,
                          std::max(1.0, range_left_m(entry.s_m, where_on_plan(state))),
                          entry.approach_from,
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
  const RemainingCheck after = check_remaining(
      m_.validator, m_.cost, path, std::max(0.0, arc_on(path, state.position, leg, options_.time_step_s) - 1.0));
  if (!after.safe() || !plan.verdict.feasible()) {
    rec.reason += "; the way back is not safe: " + describe(after.safe() ? plan.verdict.violations : after.safety);
    return false;
  }
  m_.set_plan(std::move(spliced));
  relocate(state, leg);
  note_plan_budget(state);
  m_.returning = true;
  rec.action = ReplanAction::Return;
  rec.reason = "no feasible continuation and no hold fits; turning back to the start (" +
               std::to_string(std::lround(plan.cost.length_m)) + " m)";
  return true;
}

}  // namespace uavplan::sim_detail
