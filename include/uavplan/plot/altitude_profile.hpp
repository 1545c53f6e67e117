#pragma once
#include <span>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/map/map_query.hpp"

namespace uavplan::plot {

/// A path sampled along its horizontal length, with what lies below each sample.
struct AltitudeProfile {
  std::vector<double> distance_m;    ///< horizontal distance from the first point
  std::vector<double> altitude_m;    ///< path altitude
  std::vector<double> ground_m;      ///< natural ground below (the planning ground)
  std::vector<double> low_ground_m;  ///< its low envelope, which an above-ground ceiling follows
  std::vector<double> equivalent_m;  ///< eq. 12 height below (threats, buildings fused)
  /// Horizontal distance of each input point (the waypoints' positions on the x axis).
  std::vector<double> vertex_distance_m;

  std::size_t size() const noexcept { return distance_m.size(); }
};

/// Samples every segment at no more than step_m horizontally (and always at every
/// vertex); vertical segments contribute no distance.
AltitudeProfile sample_altitude_profile(const MapQuery& map, std::span<const Vec3> path, double step_m);

/// Horizontal distance along `path` of the point of the path nearest to `p` (horizontal).
double distance_along_path_m(std::span<const Vec3> path, const Vec2& p);

}  // namespace uavplan::plot
