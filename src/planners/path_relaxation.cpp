#include "uavplan/planners/path_relaxation.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/planners/global_planner.hpp"

namespace uavplan {

namespace {

// A move must lower J by more than rounding noise, or the search could cycle on ties.
constexpr double min_gain = 1e-9;

/// The validator's checks for everything that changes when the legs around points[i] are
/// replaced by a -> b -> c (a = points[i-1] or the new neighbour, c the next point):
/// l_min, climb, the corners at a, b and c (with the neighbours beyond) and both legs.
class LocalCheck {
 public:
  LocalCheck(const PlanningProblem& pb, const std::vector<Vec3>& q) : pb_(pb), q_(q) {}

  /// Whether the leg q[first] -> b -> q[last] (b replacing everything strictly between
  /// first and last; b absent when first + 1 == last) keeps every constraint.
  bool leg_ok(std::size_t first, const Vec3& b, std::size_t last) const {
    const Vec3& a = q_[first];
    const Vec3& c = q_[last];
    return legs_ok(first, {a, b, c}, last);
  }
  bool direct_ok(std::size_t first, std::size_t last) const {
    const TrajectoryValidator& v = pb_.validator;
    const Vec3& a = q_[first];
    const Vec3& c = q_[last];
    if (!long_enough(a, c, last)) return false;
    if (!v.climb_ok(a, c)) return false;
    if (!corner_before(first, c)) return false;
    if (!corner_after(a, last)) return false;
    return v.segment_ok(a, c);
  }

 private:
  bool long_enough(const Vec3& a, const Vec3& c, std::size_t last) const {
    const bool is_last_leg = last + 1 == q_.size();
    return is_last_leg || (c - a).norm() + length_tolerance_m >= pb_.vehicle.min_leg_length_m;
  }
  /// The corner at q[first] when its next point becomes `next`.
  bool corner_before(std::size_t first, const Vec3& next) const {
    const TrajectoryValidator& v = pb_.validator;
    if (first >= 1) return v.corner_ok(q_[first - 1], q_[first], next);
    return !pb_.approach_from || v.corner_ok(*pb_.approach_from, q_[first], next);
  }
  /// The corner at q[last] when its previous point becomes `prev`.
  bool corner_after(const Vec3& prev, std::size_t last) const {
    const TrajectoryValidator& v = pb_.validator;
    if (last + 1 < q_.size()) return v.corner_ok(prev, q_[last], q_[last + 1]);
    return !pb_.depart_to || v.corner_ok(prev, q_[last], *pb_.depart_to);
  }
  bool legs_ok(std::size_t first, const std::array<Vec3, 3>& abc, std::size_t last) const {
    const TrajectoryValidator& v = pb_.validator;
    const auto& [a, b, c] = abc;
    if (!long_enough(a, b, first + 1) || !long_enough(b, c, last)) return false;
    if (!v.climb_ok(a, b) || !v.climb_ok(b, c)) return false;
    // The verdict is the conjunction, so the order is only the cost: the corners, with
    // their fillet and pitch pieces, are the dearest checks and go last, the corner at b
    // (which refuses three in five of a city relaxation's candidates) before its
    // neighbours' (one in twenty). Measured in docs/performance.md.
    if (!v.point_ok(b) || !v.segment_ok(a, b) || !v.segment_ok(b, c) || !v.corner_ok(a, b, c)) return false;
    return corner_before(first, b) && corner_after(b, last);
  }

  const PlanningProblem& pb_;
  const std::vector<Vec3>& q_;
};

}  // namespace

std::size_t shortcut_path(const PlanningProblem& pb, std::vector<Vec3>& q) {
  std::size_t removed = 0;
  // Prefix sums of the legs' cost and length, so a candidate shortcut costs one new
  // segment cost instead of the sum of all the legs it replaces.
  std::vector<double> cost_before, length_before;
  auto prefix = [&] {
    cost_before.assign(q.size(), 0.0);
    length_before.assign(q.size(), 0.0);
    for (std::size_t k = 1; k < q.size(); ++k) {
      cost_before[k] = cost_before[k - 1] + pb.cost.segment_cost(q[k - 1], q[k]);
      length_before[k] = length_before[k - 1] + (q[k] - q[k - 1]).norm();
    }
  };
  prefix();
  for (std::size_t i = 0; i + 2 < q.size(); ++i) {
    // The farthest j first: the longest shortcut that pays removes the most.
    for (std::size_t j = q.size() - 1; j > i + 1; --j) {
      const double old_cost = cost_before[j] - cost_before[i];
      const double old_length = length_before[j] - length_before[i];
      const double new_length = length_before.back() - old_length + (q[j] - q[i]).norm();
      if (new_length > pb.max_range_m + length_tolerance_m) continue;
      if (!(pb.cost.segment_cost(q[i], q[j]) < old_cost - min_gain)) continue;
      if (!LocalCheck(pb, q).direct_ok(i, j)) continue;
      q.erase(q.begin() + static_cast<std::ptrdiff_t>(i + 1), q.begin() + static_cast<std::ptrdiff_t>(j));
      removed += j - i - 1;
      prefix();
      break;
    }
  }
  return removed;
}

namespace {

/// The 26 directions of a 3x3x3 neighbourhood, unit length: along a constraint's boundary
/// (a slope, a wall at an angle) a single axis step is often blocked where a diagonal
/// one is free.
std::vector<Vec3> pattern_directions() {
  std::vector<Vec3> d;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        if (x != 0 || y != 0 || z != 0) d.push_back(Vec3(x, y, z).normalized());
      }
    }
  }
  return d;
}

/// Which points a pass at the current step need not try again. A point that found no
/// move is tried again only once a point its checks read (two on either side) has moved
/// or the step has shrunk: until then it would meet the same candidates with the same
/// costs and the same verdicts. A point some candidate of which was skipped on the range
/// alone is not marked, since that depends on the whole path's length.
class StuckPoints {
 public:
  explicit StuckPoints(std::size_t count) : stuck_(count, false) {}
  bool is_stuck(std::size_t i) const { return stuck_[i]; }
  void mark(std::size_t i) { stuck_[i] = true; }
  void moved(std::size_t i) {
    const std::size_t first = i >= 2 ? i - 2 : 0, last = std::min(i + 2, stuck_.size() - 1);
    for (std::size_t k = first; k <= last; ++k) stuck_[k] = false;
  }
  void clear() { std::fill(stuck_.begin(), stuck_.end(), false); }

 private:
  std::vector<bool> stuck_;
};

/// One pattern search over the inner points at the given starting step.
double relax_once(const PlanningProblem& pb, std::vector<Vec3>& q, const PathRelaxationOptions& o,
                  const std::vector<Vec3>& directions) {
  const double lmin = pb.vehicle.min_leg_length_m > 0.0 ? pb.vehicle.min_leg_length_m : 1.0;
  double total_length = polyline_length_m(q);
  double gained = 0.0;
  std::vector<double> leg_cost(q.size() - 1);
  for (std::size_t k = 0; k + 1 < q.size(); ++k) leg_cost[k] = pb.cost.segment_cost(q[k], q[k + 1]);
  StuckPoints stuck(q.size());
  double step = o.initial_step_fraction * lmin;
  for (int pass = 0; pass < o.max_passes && step >= o.min_step_fraction * lmin; ++pass) {
    bool improved = false;
    for (std::size_t i = 1; i + 1 < q.size(); ++i) {
      if (stuck.is_stuck(i)) continue;
      bool range_decided = false;
      bool moved = false;
      for (const Vec3& d : directions) {
        const Vec3 b = q[i] + step * d;
        const double length = total_length - (q[i] - q[i - 1]).norm() - (q[i + 1] - q[i]).norm() +
                              (b - q[i - 1]).norm() + (q[i + 1] - b).norm();
        if (length > pb.max_range_m + length_tolerance_m) {
          range_decided = true;
          continue;
        }
        // Exposure is never negative, so a move whose new legs' length alone costs what
        // the old legs did cannot pay: it ends here, before the two exposure integrals
        // (a small saving, measured in docs/performance.md: the corner checks cost more).
        const double old_cost = leg_cost[i - 1] + leg_cost[i];
        const double out_bound = pb.cost.lower_bound(b, q[i + 1]);
        if (!(old_cost - pb.cost.lower_bound(q[i - 1], b) - out_bound > min_gain)) continue;
        const double in = pb.cost.segment_cost(q[i - 1], b);
        if (!(old_cost - in - out_bound > min_gain)) continue;
        const double out = pb.cost.segment_cost(b, q[i + 1]);
        const double gain = old_cost - in - out;
        if (!(gain > min_gain)) continue;
        if (!LocalCheck(pb, q).leg_ok(i - 1, b, i + 1)) continue;
        q[i] = b;
        leg_cost[i - 1] = in;
        leg_cost[i] = out;
        total_length = length;
        gained += gain;
        improved = moved = true;
        stuck.moved(i);
        break;  // the next point; this one is tried again in the next pass
      }
      if (!moved && !range_decided) stuck.mark(i);
    }
    if (!improved) {
      step *= 0.5;
      stuck.clear();
    }
  }
  return gained;
}

/// Splits every leg of at least 2 l_min at its middle: more points let the path bend
/// around a rounded obstacle instead of cutting a chord that the fan happened to leave.
void split_long_legs(const PlanningProblem& pb, std::vector<Vec3>& q) {
  const double lmin = pb.vehicle.min_leg_length_m;
  std::vector<Vec3> out;
  out.reserve(2 * q.size());
  out.push_back(q.front());
  for (std::size_t k = 1; k < q.size(); ++k) {
    if (lmin > 0.0 && (q[k] - q[k - 1]).norm() >= 2.0 * lmin + length_tolerance_m) {
      out.push_back(0.5 * (q[k - 1] + q[k]));
    }
    out.push_back(q[k]);
  }
  q = std::move(out);
}

}  // namespace

double relax_waypoints(const PlanningProblem& pb, std::vector<Vec3>& q, const PathRelaxationOptions& o) {
  if (q.size() < 2) return 0.0;
  const std::vector<Vec3> directions = pattern_directions();
  const double before = pb.cost.evaluate(q).total;
  for (int round = 0; round <= o.refinements; ++round) {
    if (round > 0) {
      // A midpoint adds a straight-through corner and leaves J as it was, but the fillets
      // at the leg's ends must now fit in half of a half leg: keep the split only where
      // the validator finds nothing new.
      std::vector<Vec3> split = q;
      split_long_legs(pb, split);
      if (split.size() == q.size()) break;
      if (pb.validator.validate(split, pb.max_range_m).violations.size() >
          pb.validator.validate(q, pb.max_range_m).violations.size()) {
        break;
      }
      q = std::move(split);
    }
    if (q.size() >= 3) relax_once(pb, q, o, directions);
    shortcut_path(pb, q);
  }
  return before - pb.cost.evaluate(q).total;
}

}  // namespace uavplan
