// When nothing is certified (SPEC §8.1, docs/simulation.md "Contingency", item 4): the
// escape that leaves the least, flown as a hold, or flying on when that leaves less.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "replanning.hpp"

namespace uavplan::sim_detail {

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

ReplanAction Replanning::least_harm(const VehicleState& state, ContingencyRecord& rec,
                                    std::optional<double> unsafe_ahead_m) {
  const double certified = m_.validator.radii().horizontal_m;
  std::vector<double> radii;
  if (vehicle_.max_yaw_rate_radps > 0.0) radii.push_back(vehicle_.speed_mps / vehicle_.max_yaw_rate_radps);
  if (certified > 0.0) radii.push_back(certified);
  const std::size_t leg = m_.plan.size() >= 2 ? m_.plan.size() - 2 : 0;
  const EscapeChoice best = least_harmful_escape(*m_.map, vehicle_, escape_flight(), state, radii, leg);
  double horizon = 0.0;
  for (const PathPiece& p : pieces_to_judge(best.manoeuvre, leg)) horizon += p.horizontal_length_m;
  // Flying on is judged through the whole unsafe part of the plan and a lap past it, not
  // only as far as the escape flies: judged over the escape's length alone, a plan that
  // goes deeper further on looked shallower than turning away, and was flown (issue 31
  // item 7: mountain event 100 flew on for 16 s before it turned away).
  const double lap_m = radii.empty() ? 2.0 * std::numbers::pi * 500.0 : 2.0 * std::numbers::pi * radii.front();
  if (!best.found) horizon = lap_m;
  if (unsafe_ahead_m) horizon = std::max(horizon, *unsafe_ahead_m + lap_m);
  const Harm on = fly_on_harm(state, horizon);
  const auto amount = [](double e) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", std::max(0.0, e));
    return std::string(text);
  };
  if (!best.found || !(best.harm < on)) {
    least_harm_m_ = on.worst_m;
    rec.action = ReplanAction::None;
    rec.reason += std::string(rec.reason.empty() ? "" : "; ") + "nothing certified: flying on leaves the least (" +
                  amount(on.worst_m) + " m past a limit" +
                  (best.found ? "; the best escape " + amount(best.harm.worst_m) + " m)" : ")");
    return ReplanAction::ReplanFailed;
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
  rec.action = ReplanAction::LeastHarm;
  rec.centre = Vec3(best.manoeuvre.hold.centre.x(), best.manoeuvre.hold.centre.y(), best.manoeuvre.hold.altitude_m);
  rec.radius_m = best.manoeuvre.hold.radius_m;
  rec.reason =
      "nothing certified: " + best.manoeuvre.describe() +
      (!best.harm.clear() ? " leaves the least, " + amount(best.harm.worst_m) + " m past a limit for " +
                                std::to_string(std::lround(best.harm.past_m)) + " m (flying on: " + amount(on.worst_m) +
                                " m for " + std::to_string(std::lround(on.past_m)) + " m)"
                          : " keeps clear of the bare limits (flying on: " + amount(on.worst_m) + " m past one)");
  return ReplanAction::LeastHarm;
}

}  // namespace uavplan::sim_detail
