#pragma once
#include <chrono>
#include <cstddef>
#include <vector>

#include "uavplan/core/stop_token.hpp"
#include "uavplan/core/vec.hpp"

namespace uavplan {

struct PlanningProblem;

/// Tuning of the continuous post-optimisation of a waypoint path.
struct PathRelaxationOptions {
  /// First move of a waypoint, as a fraction of l_min; halved after every pass that
  /// improves nothing, down to min_step_fraction. (On the paper scenes 1/256 and a second
  /// refinement gain under 0.15 % of J for about 1.5x the time: docs/performance.md.)
  double initial_step_fraction = 0.25;
  double min_step_fraction = 1.0 / 64.0;
  /// Passes over the whole path at most (each pass tries every inner waypoint).
  int max_passes = 60;
  /// Rounds after the first in which every leg of 2 l_min or more is split at its middle
  /// and the search runs again (followed, like the first, by shortcut_path).
  int refinements = 1;
  /// Whether a pass skips the moves whose refusal still stands (the points the refusing
  /// check read have not moved) and the points none of whose moves can have changed. It
  /// gives the same path as trying everything again, only faster; off is for checking that.
  bool remember_refusals = true;
  /// Checked before every pass and round: past the deadline, or once a stop is requested,
  /// the search ends with the path as it stands (every move made kept its constraints).
  /// A replan in flight has a budget; the global planners' own use keeps the default.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  StopToken stop{};
};

/// Shortcutting: joins points[i] directly to the farthest points[j] it can (every point in
/// between dropped) when the new leg keeps every constraint it touches and lowers J.
/// Unlike stage (b)'s one-at-a-time removal it skips over points whose single removal
/// would not pay. Start and goal stay. Returns the number of points removed.
std::size_t shortcut_path(const PlanningProblem& problem, std::vector<Vec3>& points);
/// The same, ending at `bounds`' deadline or stop request (checked before each point it
/// shortcuts from) with the path as it stands; its other fields are not read.
std::size_t shortcut_path(const PlanningProblem& problem, std::vector<Vec3>& points,
                          const PathRelaxationOptions& bounds);

/// Waypoint relaxation: a pattern search that moves each inner waypoint in 26 directions
/// (steps shrinking from initial_step_fraction to min_step_fraction of l_min) while that
/// lowers the J of its two legs and keeps every constraint the move touches: clearance,
/// no-fly zones, ceiling and bounds of both legs (segment_ok), the climb limit, the
/// corners at the point and at both neighbours (corner_ok, with approach_from and
/// depart_to at the ends), l_min on both legs (the last may be shorter) and l_max. So the
/// path is no longer tied to the fan's headings and step. Then shortcut_path, and
/// `refinements` more rounds on the path with its long legs split. Start and goal never
/// move. Returns the drop in J (the sum of segment costs).
double relax_waypoints(const PlanningProblem& problem, std::vector<Vec3>& points,
                       const PathRelaxationOptions& options = {});

}  // namespace uavplan
