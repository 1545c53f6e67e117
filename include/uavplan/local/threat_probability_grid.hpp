#pragma once
// The DE objective's threat probability: the map's field (a product over every threat, one
// pow() each) sampled once per node of a grid over the search window and interpolated
// bilinearly. Nodes are filled on first use, so a replan pays only for the nodes its
// candidates reach, and the value at a point never depends on the order of the queries.
#include <cstddef>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/map/map_query.hpp"

namespace uavplan {

class ThreatProbabilityGrid {
 public:
  /// The window [x0, x1] x [y0, y1] (metres) at `spacing_m`; outside it the map is asked
  /// directly. The map is borrowed and must outlive the grid.
  ThreatProbabilityGrid(const MapQuery& map, double x0, double x1, double y0, double y1, double spacing_m);

  /// The interpolated probability at p (threat fields do not depend on altitude).
  double operator()(const Vec3& p);

 private:
  double node(std::size_t i, std::size_t j);

  const MapQuery& map_;
  double x0_, y0_, spacing_;
  std::size_t nx_ = 0, ny_ = 0;  ///< nodes per axis
  std::vector<double> nodes_;    ///< row-major (j * nx + i); negative: not yet sampled
};

}  // namespace uavplan
