#include "uavplan/scenario/random_endpoints.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "uavplan/core/input_error.hpp"

namespace uavplan {

namespace {

class PairDraws {
 public:
  explicit PairDraws(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * (double(engine_() >> 11) * 0x1.0p-53); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace

std::vector<EndpointPair> random_endpoint_pairs(const EquivalentDigitalMap& map, const TrajectoryValidator& validator,
                                                const VehicleLimits& vehicle, const RandomEndpointOptions& options) {
  const MapBounds& b = map.bounds();
  // Inside the edge by the tracking tolerance, as the validator requires of a plan.
  const double inset = vehicle.tracking_tolerance_m + 1.0;
  const double lowest_above_floor = vehicle.min_clearance_m + vehicle.tracking_tolerance_m;
  const double min_distance = options.min_distance_fraction * std::min(b.width_m(), b.depth_m());
  PairDraws draw(options.seed);
  auto endpoint = [&](Vec3& p) {
    const double x = draw.uniform(b.x_min_m + inset, b.x_max_m - inset);
    const double y = draw.uniform(b.y_min_m + inset, b.y_max_m - inset);
    const double z =
        map.clearance_floor_m(x, y) + lowest_above_floor + draw.uniform(options.min_height_m, options.max_height_m);
    p = Vec3(x, y, z);
    return validator.point_ok(p);
  };

  std::vector<EndpointPair> pairs;
  pairs.reserve(options.count);
  const std::size_t attempts = options.count * options.attempts_per_pair;
  for (std::size_t i = 0; i < attempts && pairs.size() < options.count; ++i) {
    EndpointPair pair;
    if (!endpoint(pair.start) || !endpoint(pair.goal)) continue;
    if (std::hypot(pair.goal.x() - pair.start.x(), pair.goal.y() - pair.start.y()) < min_distance) continue;
    pairs.push_back(pair);
  }
  if (pairs.size() < options.count) {
    throw InputError("", "count",
                     "could place only " + std::to_string(pairs.size()) + " of " + std::to_string(options.count) +
                         " start/goal pairs clear of the ground, the no-fly zones and the ceiling in " +
                         std::to_string(attempts) + " draws");
  }
  return pairs;
}

}  // namespace uavplan
