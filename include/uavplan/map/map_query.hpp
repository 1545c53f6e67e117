#pragma once

#include "uavplan/core/vec.hpp"
#include "uavplan/map/map_bounds.hpp"

namespace uavplan {

struct NoFlyZone;

/// The one view of a flight area that planners, the validator and the cost use. It hides
/// where the heights come from (analytic layers, a DEM, a voxel map). Queries are const
/// and thread-safe for concurrent readers.
class MapQuery {
 public:
  virtual ~MapQuery() = default;

  virtual const MapBounds& bounds() const = 0;
  /// Grid spacing of the underlying height data, metres; validators sample finer.
  virtual double resolution_m() const = 0;
  /// Natural ground alone (terrain and peaks), metres above the datum.
  virtual double ground_height_m(double x_m, double y_m) const = 0;
  /// Equivalent height of eq. 12: max(terrain, peaks, threat field, buildings). The
  /// clearance constraint is measured from this.
  virtual double obstacle_height_m(double x_m, double y_m) const = 0;
  /// Combined threat probability 1 - prod(1 - p_k) at a point, in [0, 1].
  virtual double threat_probability(const Vec3& p) const = 0;
  /// The first no-fly zone containing the point, or nullptr.
  virtual const NoFlyZone* no_fly_zone_at(const Vec3& p) const = 0;
};

}  // namespace uavplan
