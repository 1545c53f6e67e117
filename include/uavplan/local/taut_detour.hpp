#pragma once
// A certified detour pulled taut after the search that found it (docs/local-replanning.md,
// "Pulled taut"): a detour built on a lattice's headings zig-zags, and the global planners'
// continuous post-optimisation straightens it at a fraction of a replan's cost.
#include <chrono>
#include <span>
#include <vector>

#include "uavplan/local/local_replanner.hpp"

namespace uavplan {

/// The detour pulled taut: the global planners' shortcut (shortcut_path) and waypoint
/// relaxation (relax_waypoints) run on it, with approach_from and depart_to as the corners
/// beyond its ends and max_length_m as its range, until `deadline` or the problem's stop.
/// local_start and local_goal stay. Not yet certified: adopt_if_certified_and_cheaper is
/// the step that judges it.
std::vector<Vec3> taut_candidate(const LocalProblem& problem, std::span<const Vec3> detour,
                                 std::chrono::steady_clock::time_point deadline);

/// Replaces the successful result's detour by `candidate` only when the validator
/// certifies the joined candidate (approach_from + candidate + depart_to, judged as every
/// detour is) and its J is lower; the result's verdict and cost are then the candidate's.
/// Otherwise (and for a result that is no success) the result is left as it was. Returns
/// whether it replaced the detour.
bool adopt_if_certified_and_cheaper(const LocalProblem& problem, std::vector<Vec3> candidate, LocalResult& result);

/// taut_candidate, then adopt_if_certified_and_cheaper: a successful result's detour pulled
/// taut when that is certified and cheaper. Returns whether it changed. Nothing is tried
/// past the deadline, on a stop request, or on a detour without an inner waypoint.
bool pull_detour_taut(const LocalProblem& problem, LocalResult& result, std::chrono::steady_clock::time_point deadline);

}  // namespace uavplan
