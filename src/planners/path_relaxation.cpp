#include "uavplan/planners/path_relaxation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/planners/global_planner.hpp"

namespace uavplan {

namespace {

// A move must lower J by more than rounding noise, or the search could cycle on ties.
constexpr double min_gain = 1e-9;

/// Whether the options' deadline has passed or a stop was requested.
bool out_of_time(const PathRelaxationOptions& o) {
  return o.stop.stop_requested() ||
         (o.deadline != std::chrono::steady_clock::time_point::max() && std::chrono::steady_clock::now() >= o.deadline);
}

/// The bit that names the point `offset` places from a moved point (-2 to 2) among those a
/// check read.
constexpr unsigned reads_bit(int offset) { return 1u << unsigned(offset + 2); }

/// The validator's checks for everything a local change of the path touches: l_min, climb,
/// the legs, and the corners at their ends (with the neighbours beyond, or the approach and
/// the departure at the path's ends). refusal() judges a moved point, direct_ok() a leg
/// that replaces the points between its ends.
class LocalCheck {
 public:
  LocalCheck(const PlanningProblem& pb, const std::vector<Vec3>& q) : pb_(pb), q_(q) {}

  /// Which points a refused move of q[i] to b read, as reads_bit(offset from i) of each,
  /// or 0 when the legs q[i-1] -> b -> q[i+1] keep every constraint. Only the first
  /// refusing check is named: it stays a refusal while those points stay where they are.
  unsigned refusal(std::size_t i, const Vec3& b) const {
    const TrajectoryValidator& v = pb_.validator;
    const Vec3& a = q_[i - 1];
    const Vec3& c = q_[i + 1];
    constexpr unsigned in_leg = reads_bit(-1) | reads_bit(0), out_leg = reads_bit(0) | reads_bit(1);
    if (!long_enough(a, b, i) || !v.climb_ok(a, b)) return in_leg;
    if (!long_enough(b, c, i + 1) || !v.climb_ok(b, c)) return out_leg;
    // The verdict is the conjunction, so the order is only the cost: the corners, with
    // their fillet and pitch pieces, are the dearest checks and go last, the corner at b
    // (which refuses three in five of a city relaxation's candidates) before its
    // neighbours' (one in twenty). Measured in docs/performance.md.
    if (!v.point_ok(b)) return reads_bit(0);
    if (!v.segment_ok(a, b)) return in_leg;
    if (!v.segment_ok(b, c)) return out_leg;
    if (!v.corner_ok(a, b, c)) return in_leg | out_leg;
    if (!corner_before(i - 1, b)) return in_leg | reads_bit(-2);
    if (!corner_after(b, i + 1)) return out_leg | reads_bit(2);
    return 0;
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

  const PlanningProblem& pb_;
  const std::vector<Vec3>& q_;
};

}  // namespace

std::size_t shortcut_path(const PlanningProblem& pb, std::vector<Vec3>& q) {
  return shortcut_path(pb, q, PathRelaxationOptions{});
}

std::size_t shortcut_path(const PlanningProblem& pb, std::vector<Vec3>& q, const PathRelaxationOptions& bounds) {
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
  for (std::size_t i = 0; i + 2 < q.size() && !out_of_time(bounds); ++i) {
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

/// What the pattern search already knows at the current step. A move refused by a check
/// stays refused while the points that check read stay where they are: then it is not
/// checked again. A point none of whose moves was accepted is not tried at all until one
/// of the points its checks read (two on either side) moves. Both reset when the step
/// shrinks. The range alone is never remembered: it depends on the whole path's length.
class PatternMemory {
 public:
  PatternMemory(std::size_t points, std::size_t directions)
      : directions_(directions), refused_(points * directions), moved_at_(points, 0), stuck_(points, false) {}

  bool is_stuck(std::size_t i) const { return stuck_[i]; }
  void mark_stuck(std::size_t i) { stuck_[i] = true; }

  /// Whether the move of q[i] in direction k was refused since the step was set, by a
  /// check whose points have not moved since.
  bool still_refused(std::size_t i, std::size_t k) const {
    const Refusal& r = refused_[i * directions_ + k];
    if (r.reads == 0 || r.at < step_set_at_) return false;
    for (int offset = -2; offset <= 2; ++offset) {
      if (!(r.reads & reads_bit(offset))) continue;
      const auto j = std::ptrdiff_t(i) + offset;
      // Outside the path a check reads the approach or the departure, which never move.
      if (j >= 0 && j < std::ptrdiff_t(moved_at_.size()) && moved_at_[std::size_t(j)] > r.at) return false;
    }
    return true;
  }
  void refuse(std::size_t i, std::size_t k, unsigned reads) { refused_[i * directions_ + k] = {reads, clock_}; }

  void moved(std::size_t i) {
    moved_at_[i] = ++clock_;
    const std::size_t first = i >= 2 ? i - 2 : 0, last = std::min(i + 2, stuck_.size() - 1);
    for (std::size_t k = first; k <= last; ++k) stuck_[k] = false;
  }
  void step_shrunk() {
    step_set_at_ = ++clock_;
    std::fill(stuck_.begin(), stuck_.end(), false);
  }

 private:
  struct Refusal {
    unsigned reads = 0;    ///< reads_bit of each point the refusing check read
    std::uint64_t at = 0;  ///< the clock when it was refused
  };
  std::size_t directions_;
  std::vector<Refusal> refused_;
  std::vector<std::uint64_t> moved_at_;  ///< the clock at each point's last move
  std::vector<bool> stuck_;
  std::uint64_t clock_ = 1, step_set_at_ = 1;  // ticks once per move and per step
};

/// One pattern search over the inner points at the given starting step.
double relax_once(const PlanningProblem& pb, std::vector<Vec3>& q, const PathRelaxationOptions& o,
                  const std::vector<Vec3>& directions) {
  const double lmin = pb.vehicle.min_leg_length_m > 0.0 ? pb.vehicle.min_leg_length_m : 1.0;
  double total_length = polyline_length_m(q);
  double gained = 0.0;
  std::vector<double> leg_cost(q.size() - 1);
  for (std::size_t k = 0; k + 1 < q.size(); ++k) leg_cost[k] = pb.cost.segment_cost(q[k], q[k + 1]);
  PatternMemory memory(q.size(), directions.size());
  constexpr unsigned cost_reads = reads_bit(-1) | reads_bit(0) | reads_bit(1);
  double step = o.initial_step_fraction * lmin;
  for (int pass = 0; pass < o.max_passes && step >= o.min_step_fraction * lmin; ++pass) {
    if (out_of_time(o)) break;
    bool improved = false;
    for (std::size_t i = 1; i + 1 < q.size(); ++i) {
      if (o.remember_refusals && memory.is_stuck(i)) continue;
      bool range_decided = false;
      bool moved = false;
      for (std::size_t k = 0; k < directions.size(); ++k) {
        const Vec3 b = q[i] + step * directions[k];
        const double length = total_length - (q[i] - q[i - 1]).norm() - (q[i + 1] - q[i]).norm() +
                              (b - q[i - 1]).norm() + (q[i + 1] - b).norm();
        if (length > pb.max_range_m + length_tolerance_m) {
          range_decided = true;
          continue;
        }
        if (o.remember_refusals && memory.still_refused(i, k)) continue;
        // Exposure is never negative, so a move whose new legs' length alone costs what
        // the old legs did cannot pay: it ends here, before the two exposure integrals
        // (a small saving, measured in docs/performance.md: the corner checks cost more).
        const double old_cost = leg_cost[i - 1] + leg_cost[i];
        const double out_bound = pb.cost.lower_bound(b, q[i + 1]);
        double in = 0.0, out = 0.0, gain = 0.0;
        bool pays = old_cost - pb.cost.lower_bound(q[i - 1], b) - out_bound > min_gain;
        if (pays) {
          in = pb.cost.segment_cost(q[i - 1], b);
          pays = old_cost - in - out_bound > min_gain;
        }
        if (pays) {
          out = pb.cost.segment_cost(b, q[i + 1]);
          gain = old_cost - in - out;
          pays = gain > min_gain;
        }
        if (!pays) {
          memory.refuse(i, k, cost_reads);
          continue;
        }
        if (const unsigned reads = LocalCheck(pb, q).refusal(i, b); reads != 0) {
          memory.refuse(i, k, reads);
          continue;
        }
        q[i] = b;
        leg_cost[i - 1] = in;
        leg_cost[i] = out;
        total_length = length;
        gained += gain;
        improved = moved = true;
        memory.moved(i);
        break;  // the next point; this one is tried again in the next pass
      }
      if (!moved && !range_decided) memory.mark_stuck(i);
    }
    if (!improved) {
      step *= 0.5;
      memory.step_shrunk();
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
    if (out_of_time(o)) break;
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
    shortcut_path(pb, q, o);
  }
  return before - pb.cost.evaluate(q).total;
}

}  // namespace uavplan
