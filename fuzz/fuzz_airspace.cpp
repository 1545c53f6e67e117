// libFuzzer target: the airspace reader (read_airspace_text), GeoJSON and KML. Each input
// is read in both formats: the wrong one fails at the first character, so one corpus
// serves both. The reader caps its input at 64 MiB itself.
// Oracles, for every accepted feature (docs/airspace-files.md): at least 3 vertices, no
// vertex repeated right after itself, latitude in [-90, 90] and longitude in [-180, 180]
// (finite); limits finite, |value| <= 100 km, an AGL value not negative, and a lower limit
// strictly below an upper one of the same reference.
#include <cmath>

#include "oracles.hpp"
#include "uavplan/geo/airspace_file.hpp"

namespace {

void check_limit(const std::optional<uavplan::AirspaceLimit>& limit) {
  if (!limit) return;
  UAVPLAN_ORACLE("airspace: limit",
                 uavplan::fuzz::finite_in(limit->value_m, -1e5, 1e5) &&
                     (limit->reference != uavplan::AirspaceLimit::Reference::Agl || limit->value_m >= 0.0));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavplan::fuzz;
  using uavplan::AirspaceFormat;
  for (const AirspaceFormat format : {AirspaceFormat::GeoJson, AirspaceFormat::Kml}) {
    const auto features = accepted(data, size, [format](std::string_view text) {
      return uavplan::read_airspace_text(text, format, "fuzz.airspace");
    });
    if (!features) continue;
    for (const auto& f : *features) {
      const auto& ring = f.ring_lat_lon_deg;
      UAVPLAN_ORACLE("airspace: ring size", ring.size() >= 3);
      for (std::size_t i = 0; i < ring.size(); ++i) {
        UAVPLAN_ORACLE("airspace: vertex", finite_in(ring[i][0], -90.0, 90.0) && finite_in(ring[i][1], -180.0, 180.0));
        UAVPLAN_ORACLE("airspace: repeated vertex", ring[i] != ring[(i + 1) % ring.size()]);
      }
      check_limit(f.lower);
      check_limit(f.upper);
      if (f.lower && f.upper && f.lower->reference == f.upper->reference)
        UAVPLAN_ORACLE("airspace: limits in order", f.lower->value_m < f.upper->value_m);
    }
  }
  return 0;
}
