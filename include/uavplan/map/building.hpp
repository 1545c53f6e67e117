#pragma once
#include <string>
#include <vector>

#include "uavplan/core/vec.hpp"

namespace uavplan {

/// An urban building: a vertical prism over a footprint polygon (local metres), top at
/// height_m above the datum. It enters the fused height exactly (sharp walls, no
/// bilinear smearing).
struct Building {
  std::string name;
  std::vector<Vec2> footprint;
  double height_m = 0.0;

  friend bool operator==(const Building&, const Building&) = default;
};

}  // namespace uavplan
