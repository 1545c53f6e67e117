#pragma once
#include <string>

#include "uavplan/core/vec.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

/// Why the validator's point check (TrajectoryValidator::point_ok) refuses p, in words
/// that name the limit and the scenario field behind it, or an empty string when it
/// accepts p. The one explanation of a refused point: the scenario loader's start and
/// goal, the planners' StartInfeasible / GoalInfeasible and the Python package's checks
/// over a user's terrain all say it this way. Over an EquivalentDigitalMap it also names
/// what the point is too close to (a building by name, the threat field, the terrain).
std::string explain_point_infeasible(const TrajectoryValidator& validator, const Vec3& p);

}  // namespace uavplan
