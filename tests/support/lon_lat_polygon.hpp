#pragma once
// The tests' own point-in-polygon over GeoJSON-style [lon, lat] rings (even-odd rule), so
// that a zone check does not go through the code under test.
#include <nlohmann/json.hpp>

namespace uavplan::test_support {

inline bool inside_lon_lat_ring(const nlohmann::json& ring, double lat, double lon) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const double xi = ring[i][0], yi = ring[i][1], xj = ring[j][0], yj = ring[j][1];
    if ((yi > lat) != (yj > lat) && lon < (xj - xi) * (lat - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

}  // namespace uavplan::test_support
