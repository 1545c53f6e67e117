#pragma once
// Shared by the local replanners (private to src/local): how a detour is judged and how
// a verdict is summarised, so both replanners report in the same way.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "uavplan/local/local_replanner.hpp"

namespace uavplan::local_detail {

/// A reason why the problem itself cannot be worked on, or nullopt.
std::optional<std::string> invalid_problem_reason(const LocalProblem& problem);

/// approach_from, the detour (local_start .. local_goal), depart_to.
std::vector<Vec3> joined_polyline(const LocalProblem& problem, std::span<const Vec3> detour);

/// The validator's verdict on approach_from + detour + depart_to; the range checked is
/// max_length_m for the detour plus the two fixed legs. The leg to depart_to is a piece
/// of the reference that goes on past it, so it is not held to l_min.
ValidationReport judge_detour(const LocalProblem& problem, std::span<const Vec3> detour);

/// judge_detour's verdict from TrajectoryValidator::screen: the same verdict, and the
/// same report when feasible; for choosing among candidates.
ValidationReport screen_detour(const LocalProblem& problem, std::span<const Vec3> detour);

/// A short text naming the violations of a verdict on joined_polyline (the first and
/// last segments are the fixed legs to and from the reference), and the start or goal
/// themselves when they break a constraint.
std::string describe_violations(const LocalProblem& problem, const ValidationReport& verdict,
                                std::size_t detour_points);

}  // namespace uavplan::local_detail
