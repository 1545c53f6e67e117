#pragma once
// Seeded random start/goal pairs over one map, for comparisons that must not hinge on the
// one pair a scenario names (issue 10: our planner against its peers on 100 pairs).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan {

struct EndpointPair {
  Vec3 start;
  Vec3 goal;
};

struct RandomEndpointOptions {
  std::size_t count = 100;
  std::uint64_t seed = 1;
  /// The horizontal start-goal distance is at least this fraction of the map's shorter
  /// side, so that every pair is a planning problem rather than one straight leg.
  double min_distance_fraction = 0.4;
  /// Each endpoint is this far above the lowest altitude the vehicle may hold there
  /// (configuration-space floor + h_min + tracking tolerance), drawn uniformly.
  double min_height_m = 20.0;
  double max_height_m = 200.0;
  /// How many draws per pair before giving up (a map almost all no-fly zone or ceiling).
  std::size_t attempts_per_pair = 2000;
};

/// count pairs, each endpoint accepted by validator.point_ok and inside the map by the
/// validator's flyable bounds. The draws use only the top 53 bits of std::mt19937_64, so
/// the same seed gives the same pairs with every standard library. Throws InputError
/// (field "count") when the map leaves too little room to place them.
std::vector<EndpointPair> random_endpoint_pairs(const EquivalentDigitalMap& map, const TrajectoryValidator& validator,
                                                const VehicleLimits& vehicle, const RandomEndpointOptions& options);

}  // namespace uavplan
