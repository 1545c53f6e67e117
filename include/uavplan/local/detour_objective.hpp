#pragma once
// The DE local replanner's encoding and objective, public so that other optimisers (the
// pagmo2 peers in src/peers) can be run on exactly the same problem. DeLocalReplanner is
// built from these; nothing here changes what it does.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/local_replanner.hpp"
#include "uavplan/local/threat_probability_grid.hpp"

namespace uavplan {

/// The detour encoding: waypoint k (1..K) sits at station t_k = k / (K + 1) of the
/// start-goal chord (in 3D, so the altitude is interpolated too), moved by x[2k-2] along
/// the chord's horizontal left normal and by x[2k-1] vertically. A lattice frame
/// (DetourSearchSpace with a lattice detour) moves another planner's waypoints instead:
/// waypoint k is base_points[k] moved by x[2k-2] along normals[k] and x[2k-1] vertically.
struct DetourEncoding {
  Vec3 start;
  Vec3 goal;
  Vec3 normal;  ///< horizontal, left of the chord
  std::size_t waypoints = 0;
  std::vector<Vec3> base_points;  ///< a lattice frame's waypoints; empty for the chord's
  std::vector<Vec3> normals;      ///< a lattice frame's horizontal normals, one per waypoint

  DetourEncoding(const Vec3& s, const Vec3& g, std::size_t k) : start(s), goal(g), waypoints(k) {
    const Vec2 d = (horizontal(g) - horizontal(s)).normalized();
    normal = Vec3(-d.y(), d.x(), 0.0);
  }
  /// A lattice frame: the waypoints to move and, for each, its horizontal unit normal.
  DetourEncoding(const Vec3& s, const Vec3& g, std::vector<Vec3> base, std::vector<Vec3> base_normals)
      : DetourEncoding(s, g, base.size()) {
    base_points = std::move(base);
    normals = std::move(base_normals);
  }

  std::size_t dimension() const noexcept { return 2 * waypoints; }
  Vec3 waypoint(std::span<const double> x, std::size_t k) const {
    if (!base_points.empty()) return base_points[k] + x[2 * k] * normals[k] + x[2 * k + 1] * Vec3::UnitZ();
    const double t = double(k + 1) / double(waypoints + 1);
    return start + t * (goal - start) + x[2 * k] * normal + x[2 * k + 1] * Vec3::UnitZ();
  }
  /// Writes local_start, the K waypoints and local_goal into out (size K + 2).
  void decode(std::span<const double> x, std::span<Vec3> out) const {
    out[0] = start;
    for (std::size_t k = 0; k < waypoints; ++k) out[k + 1] = waypoint(x, k);
    out[waypoints + 1] = goal;
  }
  std::vector<Vec3> decode(std::span<const double> x) const {
    std::vector<Vec3> out(waypoints + 2);
    decode(x, out);
    return out;
  }
  /// The inverse of decode for a detour whose waypoints sit at the encoding's stations
  /// (any detour decode produced): each waypoint's offsets from its chord point.
  std::vector<double> encode(std::span<const Vec3> detour) const {
    std::vector<double> x(dimension());
    for (std::size_t k = 0; k < waypoints; ++k) {
      const double t = double(k + 1) / double(waypoints + 1);
      const Vec3 d = detour[k + 1] - (base_points.empty() ? start + t * (goal - start) : base_points[k]);
      x[2 * k] = d.dot(base_points.empty() ? normal : normals[k]);
      x[2 * k + 1] = d.z();
    }
    return x;
  }
  /// Any path from start to goal (another planner's detour) in this encoding: at each
  /// station, the offsets of the first point where the path's projection on the chord
  /// reaches the station's distance (the path's last point if it never does). A path that
  /// turns back along the chord is not representable; this is its first crossing.
  /// Chord frames only.
  std::vector<double> sample(std::span<const Vec3> path) const {
    std::vector<double> x(dimension());
    if (path.empty()) return x;
    const Vec2 a = horizontal(start);
    const Vec2 chord = horizontal(goal) - a;
    const double length = chord.norm();
    const Vec2 along = length > 0.0 ? Vec2(chord / length) : Vec2(1.0, 0.0);
    auto station_of = [&](const Vec3& p) { return (horizontal(p) - a).dot(along); };
    std::size_t i = 0;
    for (std::size_t k = 0; k < waypoints; ++k) {
      const double t = double(k + 1) / double(waypoints + 1);
      const double target = t * length;
      Vec3 q = path.back();
      for (; i + 1 < path.size(); ++i) {
        const double s0 = station_of(path[i]), s1 = station_of(path[i + 1]);
        if (s1 >= target && s0 <= target) {
          const double f = s1 > s0 ? (target - s0) / (s1 - s0) : 0.0;
          q = path[i] + f * (path[i + 1] - path[i]);
          break;
        }
      }
      const Vec3 d = q - (start + t * (goal - start));
      x[2 * k] = d.dot(normal);
      x[2 * k + 1] = d.z();
    }
    return x;
  }
};

/// The search space of one local problem under the replanner's options: the encoding
/// (K reduced so every leg can be l_min long), the box of offsets, and the structured
/// starting members the replanner seeds its population with.
class DetourSearchSpace {
 public:
  /// The problem must be valid (DeLocalReplanner checks it first).
  DetourSearchSpace(const LocalProblem& problem, const DeLocalReplannerOptions& options);
  /// A lattice frame round `lattice_detour` (local_start ... local_goal, another
  /// planner's feasible detour): its waypoints where it turns, each free to move by up to
  /// half its shorter leg along the bisector's normal, and vertically as the chord frame.
  DetourSearchSpace(const LocalProblem& problem, const DeLocalReplannerOptions& options,
                    std::span<const Vec3> lattice_detour);

  const DetourEncoding& encoding() const noexcept { return encoding_; }
  const std::vector<double>& lower() const noexcept { return lower_; }
  const std::vector<double>& upper() const noexcept { return upper_; }
  /// `members` starting vectors: the chord; plateaus left, right and over the blocked
  /// stretch; whole-chord bumps; random smooth shapes from `seed`. In a lattice frame:
  /// the lattice detour itself, then random smooth shapes round it at several sizes.
  std::vector<std::vector<double>> initial_members(std::size_t members, std::uint64_t seed) const;

 private:
  const LocalProblem& problem_;
  DetourEncoding encoding_;
  double lateral_ = 0.0;
  double up_ = 0.0;
  double down_ = 0.0;
  std::vector<double> lower_;
  std::vector<double> upper_;
};

/// The fitness of a candidate during evolution: J of the detour plus weighted penalties
/// for every SPEC §4 violation, by amount so the search has a slope to follow. Cheap exact
/// terms come first (length, legs, turns, climbs, range, ceiling above datum, bounds),
/// then the sampled ones (clearance, no-fly zones, ceiling above ground, exposure) at a
/// coarse step, giving up as soon as the partial sum proves the trial loses (cutoff; pass
/// +infinity for the full value). Keeps a working buffer: one instance per thread.
/// The problem and the encoding are borrowed and must outlive it.
class DetourObjective {
 public:
  DetourObjective(const LocalProblem& p, const DetourEncoding& frame, const DeLocalReplannerOptions& o);

  double operator()(std::span<const double> x, double cutoff);
  /// Candidates evaluated in full with no violation (by this coarse fitness) so far; one
  /// cut off at its parent's cost is not known to be feasible and is not counted.
  std::size_t feasible_evaluations() const noexcept { return feasible_; }
  /// The least fitness returned so far (+infinity before the first).
  double best_fitness() const noexcept { return best_; }

 private:
  double evaluate(std::span<const double> x, double cutoff);
  double penalty(double violation) const noexcept { return violation > 0.0 ? offset_ + weight_ * violation : 0.0; }
  void sample_leg(const Vec3& a, const Vec3& b, bool include_end, double& exposure, double& violation);
  std::optional<Vec3> fillet_middle(const Vec3& a, const Vec3& b, const Vec3& c, const CornerExtent& e) const;
  double leg_exposure(const Vec3& a, const Vec3& b, double len);

  const LocalProblem& p_;
  const DetourEncoding& frame_;
  const VehicleLimits& limits_;
  const MapQuery& map_;
  TurnRadii radii_;
  double clearance_m_;
  double allowance_m_;
  std::vector<Vec3> points_;        ///< approach_from, detour, depart_to
  std::vector<Vec3> floor_points_;  ///< a leg's samples or the fillets' middles, for one map query
  std::vector<double> shortfalls_;  ///< their clearance shortfalls
  static constexpr std::size_t no_floor = std::size_t(-1);
  struct CornerTerms {
    double turn = 0.0;                   ///< weighted turn excess
    double fit = 0.0;                    ///< fillet or transition longer than its share of the legs
    std::size_t floor_index = no_floor;  ///< the fillet middle's place in floor_points_
  };
  std::vector<CornerTerms> corners_;
  bool skip_climb_ = false;       ///< whether legs under climb_grade_ may skip their atan2
  double climb_grade_ = 0.0;      ///< a grade surely under the climb limit
  ThreatProbabilityGrid threat_;  ///< over the search window, at the map's resolution
  double step_m_ = 100.0;
  double exposure_step_m_ = 400.0;
  double weight_ = 10.0;
  double angle_m_ = 1000.0;
  double margin_m_ = 5.0;
  double offset_ = 0.0;
  std::size_t feasible_ = 0;
  double best_ = std::numeric_limits<double>::infinity();
};

/// The validator's verdict on approach_from + detour + depart_to, exactly as the local
/// replanners judge their own detours (range: max_length_m plus the two fixed legs).
ValidationReport judge_local_detour(const LocalProblem& problem, std::span<const Vec3> detour);

}  // namespace uavplan
