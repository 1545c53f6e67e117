#include "uavplan/sim/plan_repair.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan {

namespace {

bool inside_grown(const MapBounds& box, double margin_m, const Vec3& p) noexcept {
  return p.x() >= box.x_min_m - margin_m && p.x() <= box.x_max_m + margin_m && p.y() >= box.y_min_m - margin_m &&
         p.y() <= box.y_max_m + margin_m;
}

Vec3 point_at_s(std::span<const Vec3> plan, std::span<const double> s, std::size_t segment_end, double at) noexcept {
  const Vec3& a = plan[segment_end - 1];
  const Vec3& b = plan[segment_end];
  const double len = s[segment_end] - s[segment_end - 1];
  const double t = len > 1e-12 ? std::clamp((at - s[segment_end - 1]) / len, 0.0, 1.0) : 1.0;
  return a + t * (b - a);
}

}  // namespace

std::vector<double> cumulative_length_m(std::span<const Vec3> plan) {
  std::vector<double> s(plan.size(), 0.0);
  for (std::size_t i = 1; i < plan.size(); ++i) s[i] = s[i - 1] + (plan[i] - plan[i - 1]).norm();
  return s;
}

PlanPosition locate_on_leg(std::span<const Vec3> plan, const Vec3& p, std::size_t leg) {
  PlanPosition where;
  if (plan.size() < 2) {
    where.target = 0;
    where.point = plan.empty() ? p : plan.front();
    return where;
  }
  where.target = std::clamp<std::size_t>(leg + 1, 1, plan.size() - 1);
  const Vec3& a = plan[where.target - 1];
  const Vec3& b = plan[where.target];
  const Vec2 ab = horizontal(b) - horizontal(a);
  const double len2 = ab.squaredNorm();
  where.t = len2 > 1e-12 ? std::clamp(ab.dot(horizontal(p) - horizontal(a)) / len2, 0.0, 1.0) : 1.0;
  where.point = a + where.t * (b - a);
  double s = 0.0;
  for (std::size_t i = 1; i < where.target; ++i) s += (plan[i] - plan[i - 1]).norm();
  where.s_m = s + where.t * (b - a).norm();
  return where;
}

Vec3 point_along_plan(std::span<const Vec3> plan, const PlanPosition& from, double distance_m) noexcept {
  if (plan.size() < 2) return from.point;
  std::size_t seg = std::max<std::size_t>(from.target, 1);
  Vec3 p = from.point;
  double left = distance_m;
  while (seg < plan.size()) {
    const double to_end = (plan[seg] - p).norm();
    if (left <= to_end) return to_end > 1e-12 ? Vec3(p + (left / to_end) * (plan[seg] - p)) : p;
    left -= to_end;
    p = plan[seg];
    ++seg;
  }
  return plan.back();
}

RemainingCheck check_remaining(const TrajectoryValidator& validator, const CostModel& cost, const FlyablePath& path,
                               double from_m) {
  RemainingCheck check;
  if (path.pieces.empty()) return check;
  check.safety = validator.check_safety(path, from_m).violations;
  for (std::size_t k = 0; k < path.pieces.size(); ++k) {
    const double s0 = path.piece_start_m[k];
    const double s1 = path.piece_start_m[k + 1];
    if (s1 <= from_m) continue;
    const double u_from = from_m > s0 && s1 > s0 ? (from_m - s0) / (s1 - s0) : 0.0;
    const PathPiece rest = path.pieces[k].sub_piece(u_from, 1.0);
    check.exposure_m += cost.piece_exposure_m(rest);
    if (validator.piece_ok(rest)) continue;
    // The unsafe stretch's ends, to a metre, by bisection on piece_ok of growing pieces:
    // the same rule as the check itself.
    const double metres = std::max(rest.length_m(), 1.0);
    auto bisect = [&](bool from_start) {
      double ok = 0.0, bad = 1.0;  // fraction of `rest` from the chosen end
      while ((bad - ok) * metres > 1.0) {
        const double mid = 0.5 * (ok + bad);
        const PathPiece part = from_start ? rest.sub_piece(0.0, mid) : rest.sub_piece(1.0 - mid, 1.0);
        (validator.piece_ok(part) ? ok : bad) = mid;
      }
      return from_start ? bad : 1.0 - bad;
    };
    const std::size_t leg = rest.leg;
    auto polyline_s = [&](double u) { return locate_on_leg(path.waypoints, rest.at(u), leg).s_m; };
    const double first = polyline_s(bisect(true));
    const double last = polyline_s(bisect(false));
    if (!check.first_bad_s_m) check.first_bad_s_m = first;
    check.last_bad_s_m = std::max(check.last_bad_s_m.value_or(last), last);
  }
  return check;
}

std::optional<DetourStart> choose_detour_start(std::span<const Vec3> plan, const PlanPosition& vehicle, double lead_m,
                                               double min_lead_m, double min_leg_m, std::optional<double> first_bad_s_m,
                                               std::string& reason) {
  if (plan.size() < 2) {
    reason = "the plan has fewer than two waypoints";
    return std::nullopt;
  }
  const std::vector<double> s = cumulative_length_m(plan);
  const double limit = first_bad_s_m.value_or(s.back());

  auto earliest_from = [&](double want) -> std::optional<DetourStart> {
    for (std::size_t k = std::max<std::size_t>(vehicle.target, 1); k + 1 < plan.size(); ++k) {
      if (s[k] < want) continue;
      DetourStart start;
      start.segment_end = k;
      const double lo = std::max(want, s[k - 1] + min_leg_m);
      if (lo < s[k] - 1e-6) {
        start.s_m = lo;
        start.point = point_at_s(plan, s, k, lo);
      } else {
        start.s_m = s[k];
        start.point = plan[k];
        start.at_waypoint = true;
      }
      start.approach_from = plan[k - 1];
      // On the leg the vehicle flies, the straight before the start begins at the vehicle,
      // not at the waypoint behind it: the detour's first fillet must fit in what is left
      // (a fillet that began behind the vehicle is an arc it can no longer fly). The join
      // is judged from twice that far back, so that the half-leg rule of the corner leaves
      // the fillet exactly the straight from the vehicle (none is flown at the vehicle).
      if (k == std::max<std::size_t>(vehicle.target, 1)) {
        const Vec3 along = plan[k] - plan[k - 1];
        const Vec3 dir = along.norm() > 1e-9 ? Vec3(along.normalized()) : Vec3::UnitX();
        const double back = std::min(2.0 * std::max(start.s_m - vehicle.s_m, 1.0), start.s_m - s[k - 1]);
        start.approach_from = start.point - back * dir;
      }
      if (start.s_m > limit) return std::nullopt;
      return start;
    }
    return std::nullopt;
  };

  if (auto start = earliest_from(vehicle.s_m + lead_m)) return start;
  if (auto start = earliest_from(vehicle.s_m + min_lead_m)) return start;

  const double room = limit - vehicle.s_m;
  if (room < min_lead_m) {
    reason = "the unsafe part of the plan begins " + std::to_string(std::lround(room)) +
             " m ahead, closer than the minimum lead of " + std::to_string(std::lround(min_lead_m)) +
             " m: no room to turn away";
    return std::nullopt;
  }
  // No start keeps l_min before it: start between the vehicle and the unsafe part anyway,
  // on the current line, and judge the join turn against the straight that is really left
  // before it (from the vehicle), so that the detour's first turn fits there.
  const double at = vehicle.s_m + std::max(min_lead_m, std::min(lead_m, 0.5 * room));
  std::size_t k = std::max<std::size_t>(vehicle.target, 1);
  while (k + 1 < plan.size() && s[k] < at) ++k;
  DetourStart start;
  start.segment_end = k;
  start.s_m = std::min(at, s[k]);
  start.point = point_at_s(plan, s, k, start.s_m);
  start.at_waypoint = start.s_m >= s[k] - 1e-6;
  if (start.at_waypoint) start.point = plan[k];
  Vec3 dir = plan[k] - plan[k - 1];
  dir = dir.norm() > 1e-9 ? Vec3(dir.normalized()) : Vec3::UnitX();
  // The straight left starts at the vehicle, or at the waypoint the start lies past.
  start.approach_from = start.point - std::max(start.s_m - std::max(vehicle.s_m, s[k - 1]), 1.0) * dir;
  start.short_leg = true;
  return start;
}

std::vector<std::size_t> candidate_local_goals(std::span<const Vec3> plan, const DetourStart& start,
                                               std::optional<double> last_bad_s_m,
                                               std::span<const MapBounds> footprints, double margin_m,
                                               std::size_t max_count) {
  std::vector<std::size_t> goals;
  if (plan.size() < 2 || max_count == 0) return goals;
  const std::vector<double> s = cumulative_length_m(plan);
  const std::size_t last = plan.size() - 1;
  const std::size_t first_index = start.segment_end + (start.at_waypoint ? 1 : 0);

  double required = std::max(start.s_m, last_bad_s_m.value_or(start.s_m));
  const double step = std::max(10.0, margin_m / 10.0);
  for (std::size_t k = start.segment_end; k < plan.size(); ++k) {
    const double len = s[k] - s[k - 1];
    const auto n = static_cast<std::size_t>(std::ceil(len / step)) + 1;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = n == 1 ? 0.0 : double(i) / double(n - 1);
      const double at = s[k - 1] + t * len;
      if (at < start.s_m) continue;
      const Vec3 p = plan[k - 1] + t * (plan[k] - plan[k - 1]);
      for (const MapBounds& box : footprints) {
        if (inside_grown(box, margin_m, p)) required = std::max(required, at);
      }
    }
  }
  std::size_t g = first_index;
  while (g < last) {
    bool outside = true;
    for (const MapBounds& box : footprints) outside = outside && !inside_grown(box, margin_m, plan[g]);
    if (s[g] > required && outside) break;
    ++g;
  }
  for (; g < last && goals.size() + 1 < max_count; ++g) goals.push_back(g);
  goals.push_back(last);
  return goals;
}

std::vector<Vec3> splice_detour(std::span<const Vec3> plan, const DetourStart& start, std::span<const Vec3> detour,
                                std::size_t goal_index) {
  std::vector<Vec3> out(plan.begin(), plan.begin() + static_cast<std::ptrdiff_t>(start.segment_end));
  out.push_back(start.at_waypoint ? plan[start.segment_end] : start.point);
  for (std::size_t i = 1; i + 1 < detour.size(); ++i) out.push_back(detour[i]);
  out.insert(out.end(), plan.begin() + static_cast<std::ptrdiff_t>(goal_index), plan.end());
  return out;
}

Vec3 depart_point(std::span<const Vec3> plan, std::size_t goal_index, const TrajectoryValidator& validator) {
  if (goal_index + 1 < plan.size()) return plan[goal_index + 1];
  const Vec3& g = plan[goal_index];
  Vec2 dir = goal_index > 0 ? Vec2(horizontal(g) - horizontal(plan[goal_index - 1])) : Vec2::UnitX();
  dir = dir.norm() > 1e-9 ? Vec2(dir.normalized()) : Vec2::UnitX();
  double len = validator.limits().min_leg_length_m;
  Vec3 p = g;
  for (int i = 0; i < 12; ++i, len *= 0.5) {
    p = Vec3(g.x() + len * dir.x(), g.y() + len * dir.y(), g.z());
    if (validator.point_ok(p)) break;
  }
  return p;
}

}  // namespace uavplan
