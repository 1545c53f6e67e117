#include "local_replan_support.hpp"

#include <cmath>
#include <cstdio>
#include <map>

namespace uavplan::local_detail {

std::optional<std::string> invalid_problem_reason(const LocalProblem& p) {
  if (!p.approach_from.allFinite() || !p.local_start.allFinite() || !p.local_goal.allFinite() ||
      !p.depart_to.allFinite()) {
    return "a point of the problem is not finite";
  }
  if ((horizontal(p.local_goal) - horizontal(p.local_start)).norm() < 1.0) {
    return "local_start and local_goal are less than 1 m apart horizontally";
  }
  if (!(p.max_length_m > 0.0)) return "max_length_m must be > 0";
  if (!(p.time_budget_s > 0.0)) return "time_budget_s must be > 0";
  return std::nullopt;
}

std::vector<Vec3> joined_polyline(const LocalProblem& p, std::span<const Vec3> detour) {
  std::vector<Vec3> out;
  out.reserve(detour.size() + 2);
  out.push_back(p.approach_from);
  out.insert(out.end(), detour.begin(), detour.end());
  out.push_back(p.depart_to);
  return out;
}

namespace {

ValidationReport judge_joined(const LocalProblem& p, std::span<const Vec3> detour, bool screening) {
  const std::vector<Vec3> all = joined_polyline(p, detour);
  const double fixed_legs = (p.local_start - p.approach_from).norm() + (p.depart_to - p.local_goal).norm();
  // The approach leg is what is left of the leg being flown: l_min was the reference's
  // business (a normal start keeps it, a late start cannot); its fillet must still fit.
  const double range = p.max_length_m + fixed_legs;
  return screening ? p.validator.screen(all, ValidationScope::detour(range))
                   : p.validator.validate(all, ValidationScope::detour(range));
}

}  // namespace

ValidationReport judge_detour(const LocalProblem& p, std::span<const Vec3> detour) {
  return judge_joined(p, detour, false);
}

ValidationReport screen_detour(const LocalProblem& p, std::span<const Vec3> detour) {
  return judge_joined(p, detour, true);
}

std::string describe_violations(const LocalProblem& p, const ValidationReport& verdict, std::size_t detour_points) {
  std::string text;
  const TrajectoryValidator& v = p.validator;
  if (!v.point_ok(p.local_start)) {
    text +=
        "local_start itself breaks a constraint (inside terrain, a threat or a no-fly "
        "zone), so no detour from it can be feasible; ";
  }
  if (!v.point_ok(p.local_goal)) {
    text += "local_goal itself breaks a constraint, so no detour to it can be feasible; ";
  }
  const std::size_t last_segment = detour_points;  // segment index of local_goal -> depart_to
  std::map<std::string, std::pair<int, double>> by_kind;
  bool fixed_only = !verdict.violations.empty();
  for (const Violation& vi : verdict.violations) {
    auto& [count, worst] = by_kind[std::string(to_string(vi.kind))];
    ++count;
    worst = std::max(worst, vi.amount);
    const bool on_fixed_leg = vi.segment == 0 || vi.segment == last_segment;
    if (!on_fixed_leg || vi.kind == ViolationKind::MaxRange || vi.kind == ViolationKind::Turn) { fixed_only = false; }
  }
  if (by_kind.empty()) return text.empty() ? "feasible" : text;
  text += "violations:";
  for (const auto& [kind, cw] : by_kind) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s x%d (worst %.3g)", kind.c_str(), cw.first, cw.second);
    text += buf;
  }
  if (fixed_only) text += " (only on the fixed legs from approach_from and to depart_to)";
  return text;
}

}  // namespace uavplan::local_detail
